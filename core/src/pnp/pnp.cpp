#include "lineloc/core/pnp/pnp.h"

#include "pnp_internal.h"
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>

namespace lineloc::core {

void PnpOptions::VisitFields(FieldVisitor* v) {
  v->Field("min_pairs", &min_pairs,
           "fewest pairs (points + lines); points alone need 4, 3 line pairs suffice");
  v->Field("refine", &refine, "joint Levenberg-Marquardt refinement after the start");
  v->Field("max_rms_px", &max_rms_px, "largest accepted RMS reprojection error, pixels");
  v->Field("max_map_distance_m", &max_map_distance_m,
           "a labelled 3D point farther than this from every map line is rejected, metres");
  v->Field("max_cloud_outside_m", &max_cloud_outside_m,
           "a labelled cloud point farther than this outside the map's bounding box is rejected, "
           "metres");
  v->Field("ransac_min_pairs", &ransac_min_pairs, "from this many pairs on, RANSAC flags outliers");
  v->Field("inlier_threshold_px", &inlier_threshold_px,
           "a pair whose error exceeds this is an outlier, pixels");
  v->Field("multi_start_rotations", &multi_start_rotations,
           "rotation samples of the multi-start solver (line pairs, fewer than 4 points)");
  v->Field("verify_sample_spacing_px", &verify_sample_spacing_px,
           "verification: sample spacing along projected map lines, px");
  v->Field("verify_max_distance_px", &verify_max_distance_px,
           "verification: a sample this near a detected line supports its map line, px");
  v->Field("verify_max_angle_deg", &verify_max_angle_deg,
           "verification: largest angle between a map line and a supporting detection, degrees");
  v->Field("verify_min_line_px", &verify_min_line_px,
           "verification: shorter projected map lines are not counted, px");
  v->Field("verify_min_supported_ratio", &verify_min_supported_ratio,
           "verification: fraction of visible map lines that must be supported");
  v->Field("verify_min_supported_lines", &verify_min_supported_lines,
           "verification: fewest supported map lines for a verified pose");
  v->Field("polish", &polish,
           "polish the labelled pose against all detected lines of the frame (GUI labelling)");
  v->Field("polish_chamfer", &polish_chamfer,
           "polish: start with registration's chamfer alignment (no rotation search)");
  v->Field("polish_rounds", &polish_rounds, "polish: rounds of matching and solving");
  v->Field("polish_max_distance_px", &polish_max_distance_px,
           "polish: first round's matching distance gate (d_s + d_e), px");
  v->Field("polish_max_angle_deg", &polish_max_angle_deg,
           "polish: first round's matching angle gate, degrees");
  v->Field("polish_gate_shrink", &polish_gate_shrink, "polish: gates multiplied by this per round");
  v->Field("polish_min_matches", &polish_min_matches, "polish: fewest matched detected lines");
  v->Field("polish_max_matches", &polish_max_matches, "polish: matched lines kept per round");
  v->Field("polish_huber_px", &polish_huber_px, "polish: Huber width of every residual, px");
  v->Field("polish_max_rotation_deg", &polish_max_rotation_deg,
           "polish: a polish turning the pose farther than this is refused, degrees");
  v->Field("polish_max_translation_m", &polish_max_translation_m,
           "polish: a polish moving the camera farther than this is refused, metres");
}

bool PnpOptions::IsValid(std::string* error) const {
  if (min_pairs < 3 || min_pairs > 100000) {
    return *error = "pnp.min_pairs must be in [3, 100000]", false;
  }
  if (!(max_rms_px > 0)) return *error = "pnp.max_rms_px must be positive", false;
  if (!(max_map_distance_m > 0)) return *error = "pnp.max_map_distance_m must be positive", false;
  if (!(max_cloud_outside_m >= 0)) {
    return *error = "pnp.max_cloud_outside_m must be zero or positive", false;
  }
  if (ransac_min_pairs < 5) return *error = "pnp.ransac_min_pairs must be >= 5", false;
  if (!(inlier_threshold_px > 0)) return *error = "pnp.inlier_threshold_px must be positive", false;
  if (multi_start_rotations < 1) return *error = "pnp.multi_start_rotations must be >= 1", false;
  if (!(verify_sample_spacing_px > 0) || !(verify_max_distance_px > 0) ||
      !(verify_max_angle_deg > 0) || !(verify_min_line_px >= 0)) {
    return *error = "pnp.verify_* spacings, distances and angles must be positive", false;
  }
  if (!(verify_min_supported_ratio >= 0 && verify_min_supported_ratio <= 1)) {
    return *error = "pnp.verify_min_supported_ratio must lie in [0, 1]", false;
  }
  if (polish_rounds < 1 || polish_rounds > 100 || !(polish_gate_shrink > 0) ||
      !(polish_gate_shrink <= 1) || polish_min_matches < 3 ||
      polish_max_matches < polish_min_matches || !(polish_max_distance_px > 0) ||
      !(polish_max_angle_deg > 0) || !(polish_huber_px > 0) || !(polish_max_rotation_deg > 0) ||
      !(polish_max_translation_m > 0)) {
    return *error =
               "pnp.polish_rounds must be in [1, 100], polish_gate_shrink in (0, 1], "
               "polish_min_matches >= 3 and <= polish_max_matches, the other polish_* positive",
           false;
  }
  return true;
}

const char* PnpStartName(PnpStart start) {
  switch (start) {
    case PnpStart::kEpnp:
      return "epnp";
    case PnpStart::kRansac:
      return "ransac";
    case PnpStart::kMultiStart:
      return "multi-start";
  }
  return "unknown";
}

const char* PnpDegeneracyName(PnpDegeneracy degeneracy) {
  switch (degeneracy) {
    case PnpDegeneracy::kNone:
      return "none";
    case PnpDegeneracy::kCollinear:
      return "collinear";
    case PnpDegeneracy::kPlanarFrontal:
      return "planar-frontal";
    case PnpDegeneracy::kIllConditioned:
      return "ill-conditioned";
    case PnpDegeneracy::kAmbiguous:
      return "ambiguous";
  }
  return "unknown";
}

const char* PnpTerminationName(PnpTermination termination) {
  switch (termination) {
    case PnpTermination::kConverged:
      return "converged";
    case PnpTermination::kTooFewPairs:
      return "too-few-pairs";
    case PnpTermination::kNoSolution:
      return "no-solution";
    case PnpTermination::kTooLargeError:
      return "too-large-error";
    case PnpTermination::kTooFewInliers:
      return "too-few-inliers";
  }
  return "unknown";
}

std::string PnpSummary::BriefReport() const {
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer),
                "PnP (%s): %d point + %d line pairs, %d inliers, RMS %.2f px (start) -> %.2f px "
                "(inliers), camera at (%.3f, %.3f, %.3f)%s%s: %s",
                PnpStartName(start), num_point_pairs, num_line_pairs, num_inliers, rms_px_start,
                rms_px_refined, camera_center_in_map.x(), camera_center_in_map.y(),
                camera_center_in_map.z(), degeneracy == PnpDegeneracy::kNone ? "" : "; WARNING ",
                degeneracy == PnpDegeneracy::kNone ? "" : degeneracy_detail.c_str(),
                message.c_str());
  return buffer;
}

namespace {

using internal::JointFit;
using internal::PnpProblem;

constexpr int kIterations = 50;

double Rms(const std::vector<double>& errors, const std::vector<bool>& use) {
  double s = 0;
  int n = 0;
  for (size_t i = 0; i < errors.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    s += errors[i] * errors[i];
    ++n;
  }
  return n == 0 ? 0.0 : std::sqrt(s / n);
}

std::vector<double> Errors(const PnpProblem& problem, const Rigid3d& cam_from_map) {
  std::vector<double> errors(problem.size());
  for (int i = 0; i < problem.size(); ++i)
    errors[i] = internal::PairError(problem, i, cam_from_map);
  return errors;
}

bool AllPlausible(const PnpProblem& problem, const std::vector<bool>& use, const Rigid3d& pose) {
  for (int i = 0; i < problem.size(); ++i) {
    if ((use.empty() || use[i]) && !internal::PairPlausible(problem, i, pose)) return false;
  }
  return true;
}

// EPnP (OpenCV) on the point pairs `subset` in undistorted pixels.
bool Epnp(const PnpProblem& problem, const std::vector<int>& subset, Rigid3d* cam_from_map) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (int i : subset) {
    const Eigen::Vector3d& x = problem.points_in_map[i];
    object.emplace_back(x.x(), x.y(), x.z());
    image.emplace_back(problem.pixels[i].x(), problem.pixels[i].y());
  }
  const Camera& c = problem.camera;
  const cv::Mat k = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  cv::Mat rvec, tvec, r;
  try {
    if (!cv::solvePnP(object, image, k, cv::Mat(), rvec, tvec, false, cv::SOLVEPNP_EPNP)) {
      return false;
    }
    cv::Rodrigues(rvec, r);
  } catch (const cv::Exception&) {
    return false;  // degenerate subsets make OpenCV throw; the caller tries others
  }
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  cv::cv2eigen(r, rotation);
  cv::cv2eigen(tvec, translation);
  *cam_from_map = Rigid3d(rotation, translation);
  return rotation.allFinite() && translation.allFinite();
}

// Inlier flags and a score (inliers first, then the truncated error sum) at a pose.
double Score(const std::vector<double>& errors, double threshold, std::vector<bool>* inliers) {
  inliers->assign(errors.size(), false);
  double score = 0.0;
  for (size_t i = 0; i < errors.size(); ++i) {
    (*inliers)[i] = errors[i] <= threshold;
    score += (*inliers)[i] ? 1.0 + 0.5 * (1.0 - errors[i] / threshold) / errors.size() : 0.0;
  }
  return score;
}

// RANSAC over 4-point subsets (all of them up to 300, else 300 seeded random ones).
bool RansacStart(const PnpProblem& problem, const PnpOptions& options, Rigid3d* best) {
  const int n = problem.num_points();
  std::vector<std::vector<int>> subsets;
  std::vector<int> idx(4);
  for (idx[0] = 0; idx[0] < n && subsets.size() < 300; ++idx[0])
    for (idx[1] = idx[0] + 1; idx[1] < n && subsets.size() < 300; ++idx[1])
      for (idx[2] = idx[1] + 1; idx[2] < n && subsets.size() < 300; ++idx[2])
        for (idx[3] = idx[2] + 1; idx[3] < n && subsets.size() < 300; ++idx[3])
          subsets.push_back(idx);
  if (n > 12) {  // the enumeration above would favour the first points
    subsets.clear();
    std::mt19937 rng(7);
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    for (int s = 0; s < 300; ++s) {
      std::shuffle(all.begin(), all.end(), rng);
      subsets.emplace_back(all.begin(), all.begin() + 4);
    }
  }
  double best_score = -1.0;
  std::vector<bool> inliers;
  for (const std::vector<int>& subset : subsets) {
    Rigid3d pose;
    if (!Epnp(problem, subset, &pose)) continue;
    const double score = Score(Errors(problem, pose), options.inlier_threshold_px, &inliers);
    if (score > best_score) best_score = score, *best = pose;
  }
  return best_score >= 0;
}

// Distinct local minima of the robust cost from sampled rotations, best (most inliers) first.
std::vector<Rigid3d> MultiStart(const PnpProblem& problem, const PnpOptions& options,
                                const std::vector<Rigid3d>& extra_starts) {
  struct Candidate {
    Rigid3d pose;
    double score;
  };
  std::vector<Candidate> found;
  std::vector<Rigid3d> starts = extra_starts;
  for (const Eigen::Quaterniond& q : internal::SampleRotations(options.multi_start_rotations)) {
    Eigen::Vector3d t;
    if (internal::TranslationForRotation(problem, {}, q, &t)) starts.emplace_back(q, t);
  }
  std::vector<bool> inliers;
  for (const Rigid3d& start : starts) {
    const JointFit fit =
        internal::RefineJoint(problem, {}, start, options.inlier_threshold_px, kIterations);
    if (!fit.ok) continue;
    const double score =
        Score(Errors(problem, fit.cam_from_map), options.inlier_threshold_px, &inliers);
    if (score < 1.0 || !AllPlausible(problem, inliers, fit.cam_from_map)) continue;
    bool duplicate = false;
    for (Candidate& c : found) {
      if (RotationDistanceDeg(c.pose, fit.cam_from_map) < 1.0 &&
          TranslationDistance(c.pose.Inverse(), fit.cam_from_map.Inverse()) < 0.02) {
        duplicate = true;
        if (score > c.score) c = {fit.cam_from_map, score};
      }
    }
    if (!duplicate) found.push_back({fit.cam_from_map, score});
  }
  std::sort(found.begin(), found.end(),
            [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  std::vector<Rigid3d> poses;
  for (const Candidate& c : found) poses.push_back(c.pose);
  return poses;
}

// The start pose(s); false when no start fits.
bool FindStart(const PnpProblem& problem, const PnpOptions& options, PnpSummary* summary,
               std::vector<Rigid3d>* starts) {
  const int n = problem.num_points();
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  Rigid3d pose;
  const bool ransac = problem.size() >= options.ransac_min_pairs;
  if (n >= 4 && problem.num_points() == problem.size()) {
    summary->start = ransac ? PnpStart::kRansac : PnpStart::kEpnp;
    if (ransac ? RansacStart(problem, options, &pose) : Epnp(problem, all, &pose)) {
      starts->push_back(pose);
    }
    return !starts->empty();
  }
  summary->start = PnpStart::kMultiStart;
  std::vector<Rigid3d> extra;
  if (n >= 4 && (ransac ? RansacStart(problem, options, &pose) : Epnp(problem, all, &pose))) {
    extra.push_back(pose);
  }
  *starts = MultiStart(problem, options, extra);
  return !starts->empty();
}

Status Fail(PnpSummary* summary, PnpTermination termination, const std::string& message) {
  summary->termination = termination;
  summary->message = message;
  return Status::InvalidArgument(message);
}

}  // namespace

Status SolvePnp(const PointPairSet& pairs, const Camera& camera, const PnpOptions& options,
                Rigid3d* cam_from_map, PnpSummary* summary) {
  *summary = PnpSummary();
  summary->num_point_pairs = static_cast<int>(pairs.pairs.size());
  summary->num_line_pairs = static_cast<int>(pairs.line_pairs.size());
  summary->num_pairs = pairs.size();
  const bool points_only = pairs.line_pairs.empty();
  const int needed = points_only ? std::max(options.min_pairs, 4) : options.min_pairs;
  if (summary->num_pairs < needed) {
    return Fail(summary, PnpTermination::kTooFewPairs,
                "PnP needs at least " + std::to_string(needed) +
                    (points_only ? " point pairs (or 3 with line pairs among them), got "
                                 : " pairs, got ") +
                    std::to_string(summary->num_pairs));
  }
  const PnpProblem problem = internal::MakePnpProblem(pairs, camera);
  if (const std::string why = internal::DegenerateImageSpread(problem); !why.empty()) {
    return Fail(summary, PnpTermination::kNoSolution, why);
  }
  std::vector<Rigid3d> starts;
  if (!FindStart(problem, options, summary, &starts)) {
    return Fail(summary, PnpTermination::kNoSolution,
                "no pose fits the pairs (points collinear, or pairs inconsistent?)");
  }
  const bool ransac = summary->num_pairs >= options.ransac_min_pairs;
  std::vector<double> errors = Errors(problem, starts[0]);
  summary->rms_px_start = Rms(errors, {});
  std::vector<bool> inliers(problem.size(), true);
  JointFit fit;
  fit.cam_from_map = starts[0];
  for (int round = 0; round < 2; ++round) {
    if (ransac) Score(errors, options.inlier_threshold_px, &inliers);
    if (options.refine) {
      const JointFit refined =
          internal::RefineJoint(problem, inliers, fit.cam_from_map, 0.0, kIterations);
      if (refined.ok) fit = refined;
    }
    errors = Errors(problem, fit.cam_from_map);
  }
  if (ransac) Score(errors, options.inlier_threshold_px, &inliers);
  if (!fit.ok) fit = internal::RefineJoint(problem, inliers, fit.cam_from_map, 0.0, 0);
  *cam_from_map = fit.cam_from_map;
  summary->errors_px = errors;
  summary->inliers = inliers;
  summary->num_inliers = static_cast<int>(std::count(inliers.begin(), inliers.end(), true));
  summary->rms_px_refined = Rms(errors, inliers);
  summary->camera_center_in_map = cam_from_map->Inverse().translation;
  auto distinct = [&](const Rigid3d& pose) {
    for (const Rigid3d& known : summary->alternatives) {
      if (RotationDistanceDeg(known, pose) < 1.0) return false;
    }
    return RotationDistanceDeg(fit.cam_from_map, pose) >= 1.0 ||
           TranslationDistance(fit.cam_from_map.Inverse(), pose.Inverse()) >= 0.02;
  };
  for (size_t s = 1; s < starts.size(); ++s) {
    std::vector<bool> alt;
    const JointFit other = internal::RefineJoint(problem, inliers, starts[s], 0.0, kIterations);
    if (other.ok && distinct(other.cam_from_map) &&
        Rms(Errors(problem, other.cam_from_map), inliers) <=
            std::max(1.5 * summary->rms_px_refined, summary->rms_px_refined + 1.0) &&
        Score(Errors(problem, other.cam_from_map), options.inlier_threshold_px, &alt) >=
            summary->num_inliers) {
      summary->alternatives.push_back(other.cam_from_map);
    }
  }
  internal::AssessDegeneracy(problem, inliers, fit, summary);
  if (const std::string why = internal::DegenerateDistance(problem, fit.cam_from_map);
      !why.empty()) {
    return Fail(summary, PnpTermination::kNoSolution, why);
  }
  const auto worst = std::max_element(errors.begin(), errors.end());
  const int worst_pair = static_cast<int>(worst - errors.begin()) + 1;
  char buffer[256];
  if (summary->rms_px_refined > options.max_rms_px) {
    std::snprintf(buffer, sizeof(buffer),
                  "PnP reprojection RMS %.1f px exceeds %.1f px; worst is pair %d (%.1f px): "
                  "check that pair",
                  summary->rms_px_refined, options.max_rms_px, worst_pair, *worst);
    return Fail(summary, PnpTermination::kTooLargeError, buffer);
  }
  if (summary->num_inliers < std::max(3, (summary->num_pairs + 1) / 2)) {
    std::snprintf(buffer, sizeof(buffer),
                  "only %d of %d pairs agree with the best pose (worst is pair %d, %.1f px): "
                  "check the outliers",
                  summary->num_inliers, summary->num_pairs, worst_pair, *worst);
    return Fail(summary, PnpTermination::kTooFewInliers, buffer);
  }
  summary->termination = PnpTermination::kConverged;
  summary->message = summary->num_inliers == summary->num_pairs
                         ? "converged"
                         : "converged; pair(s) flagged as outliers were left out";
  return Status::Ok();
}

}  // namespace lineloc::core
