// The polish of a labelled pose against all of the frame's detected lines, and its verification.
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/registration/registration.h"
#include "lineloc/core/tracking/matcher.h"
#include "lineloc/core/tracking/visibility.h"

#include "pnp_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace lineloc::core {
namespace {

using internal::PnpProblem;

constexpr int kIterations = 30;

// RMS distance (undistorted px) of the two projected ends of `line_in_map` to the detected
// line `observed` at the pose; infinity when an end lies behind the camera.
double LineResidual(const Camera& camera, const Segment2d& observed, const Segment3d& line_in_map,
                    const Rigid3d& cam_from_map) {
  const Eigen::Vector3d l = observed.Coefficients();
  double sum = 0.0;
  for (const Eigen::Vector3d& x : {line_in_map.p1, line_in_map.p2}) {
    const Eigen::Vector3d c = cam_from_map * x;
    if (c.z() <= 1e-6) return std::numeric_limits<double>::infinity();
    const double r = l.dot(camera.UndistortedPixelFromCam(c).homogeneous());
    sum += r * r;
  }
  return std::sqrt(0.5 * sum);
}

double Rms(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return values.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(values.size()));
}

// The labelled inlier pairs, then `matches` as further line pairs (the tracker's residual).
PnpProblem WithMatches(const PnpProblem& labelled, const std::vector<bool>& inliers,
                       const std::vector<LineMatch>& matches) {
  PnpProblem problem = labelled;
  problem.points_in_map.clear();
  problem.pixels.clear();
  problem.raw_pixels.clear();
  problem.lines.observations.clear();
  problem.segments.clear();
  for (int i = 0; i < labelled.size(); ++i) {
    if (!inliers.empty() && !inliers[i]) continue;
    if (i < labelled.num_points()) {
      problem.points_in_map.push_back(labelled.points_in_map[i]);
      problem.pixels.push_back(labelled.pixels[i]);
      problem.raw_pixels.push_back(labelled.raw_pixels[i]);
    } else {
      problem.lines.observations.push_back(labelled.lines.observations[i - labelled.num_points()]);
      problem.segments.push_back(labelled.segments[i - labelled.num_points()]);
    }
  }
  for (const LineMatch& m : matches) {
    problem.lines.observations.push_back(
        {0, m.observed.Coefficients(), m.map_segment.p1, m.map_segment.p2});
    problem.segments.push_back(m.observed);
  }
  return problem;
}

// The matcher's gates of round `round`.
MatcherOptions Gates(const PnpOptions& options, int round) {
  MatcherOptions gates;
  gates.max_distance_px = options.polish_max_distance_px;
  gates.max_angle_deg = options.polish_max_angle_deg;
  gates.max_pairs = options.polish_max_matches;
  return gates.Shrunk(std::pow(options.polish_gate_shrink, round));
}

// Why the polished pose is refused ("" when it is accepted).
std::string Refusal(const PnpPolish& p, const std::vector<bool>& inliers,
                    const PnpOptions& options) {
  char text[256];
  if (p.matches < options.polish_min_matches) {
    std::snprintf(text, sizeof(text), "only %d detected lines matched (need %d)", p.matches,
                  options.polish_min_matches);
  } else if (!p.after.verified || p.after.supported_lines < p.before.supported_lines) {
    std::snprintf(text, sizeof(text), "not supported: %d map lines supported after, %d before%s",
                  p.after.supported_lines, p.before.supported_lines,
                  p.after.verified ? "" : ", not verified");
  } else if (p.rotation_deg > options.polish_max_rotation_deg ||
             p.translation_m > options.polish_max_translation_m) {
    std::snprintf(text, sizeof(text), "it moved the pose %.2f deg / %.3f m (at most %.1f / %.2f)",
                  p.rotation_deg, p.translation_m, options.polish_max_rotation_deg,
                  options.polish_max_translation_m);
  } else {
    for (size_t i = 0; i < p.pair_errors_px.size(); ++i) {
      if (inliers[i] && p.pair_errors_px[i] > options.inlier_threshold_px) {
        std::snprintf(text, sizeof(text), "pair %zu would be off by %.1f px (at most %.1f)", i + 1,
                      p.pair_errors_px[i], options.inlier_threshold_px);
        return text;
      }
    }
    return "";
  }
  return text;
}

}  // namespace

std::string PnpPolish::BriefReport() const {
  if (!attempted) return "polish: not run";
  char text[512];
  std::snprintf(
      text, sizeof(text),
      "polish %s: %d detected lines matched, their RMS %.2f -> %.2f px; pairs RMS %.2f -> "
      "%.2f px; supported map lines %d -> %d; moved %.2f deg / %.3f m%s%s",
      accepted ? "accepted" : "REFUSED", matches, lines_rms_px_before, lines_rms_px_after,
      pairs_rms_px_before, pairs_rms_px_after, before.supported_lines, after.supported_lines,
      rotation_deg, translation_m, message.empty() ? "" : ": ", message.c_str());
  return text;
}

PnpPolish PolishPoseWithLines(const PointPairSet& pairs, const PnpSummary& summary,
                              const LineMap& map, const Camera& camera,
                              const std::vector<Segment2d>& lines, const Rigid3d& start,
                              const PnpOptions& options) {
  PnpPolish p;
  p.cam_from_map = start;
  if (!options.polish || lines.empty()) return p;
  p.attempted = true;
  const PnpProblem labelled = internal::MakePnpProblem(pairs, camera);
  std::vector<bool> inliers = summary.inliers;
  if (static_cast<int>(inliers.size()) != labelled.size()) inliers.assign(labelled.size(), true);
  VisibilityOptions visibility;
  std::vector<VisibleLine> visible;
  std::vector<LineMatch> matches;
  Rigid3d pose = start;
  if (options.polish_chamfer) {
    ChamferAlignmentOptions chamfer;
    chamfer.rotation_search = false;
    const LineDistanceField field(camera, lines, chamfer);
    AlignToLineField(map, camera, field, chamfer, &pose);
  }
  for (int round = 0; round < options.polish_rounds; ++round) {
    ComputeVisibleLines(map, camera, pose, visibility, &visible);
    MatchLines(lines, visible, camera, pose, Gates(options, round), &matches);
    p.rounds = round + 1;
    if (static_cast<int>(matches.size()) < options.polish_min_matches) break;
    const internal::JointFit fit = internal::RefineJoint(
        WithMatches(labelled, inliers, matches), {}, pose, options.polish_huber_px, kIterations);
    if (!fit.ok) break;
    pose = fit.cam_from_map;
  }
  p.matches = static_cast<int>(matches.size());
  std::vector<double> before, after;
  for (const LineMatch& m : matches) {
    PolishedLine line{m.map_id, m.line2d_index,
                      LineResidual(camera, m.observed, m.map_segment, start),
                      LineResidual(camera, m.observed, m.map_segment, pose)};
    p.lines.push_back(line);
    before.push_back(line.before_px);
    after.push_back(line.after_px);
  }
  p.lines_rms_px_before = Rms(before);
  p.lines_rms_px_after = Rms(after);
  std::vector<double> pairs_before;
  for (int i = 0; i < labelled.size(); ++i) {
    pairs_before.push_back(internal::PairError(labelled, i, start));
    p.pair_errors_px.push_back(internal::PairError(labelled, i, pose));
  }
  p.pairs_rms_px_before = Rms(pairs_before);
  p.pairs_rms_px_after = Rms(p.pair_errors_px);
  p.before = VerifyPoseWithLines(map, camera, lines, start, options);
  p.after = VerifyPoseWithLines(map, camera, lines, pose, options);
  p.rotation_deg = RotationDistanceDeg(start, pose);
  p.translation_m = TranslationDistance(start.Inverse(), pose.Inverse());
  p.message = Refusal(p, inliers, options);
  p.accepted = p.message.empty();
  if (p.accepted) p.cam_from_map = pose;
  return p;
}

}  // namespace lineloc::core
