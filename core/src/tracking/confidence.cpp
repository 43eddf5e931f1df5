// Per-frame confidence from evidence (docs/tracking.md, "Confidence").
#include "lineloc/core/options.h"
#include "lineloc/core/tracking/tracker.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace lineloc::core {
namespace {

// The second singular value of the pairs' unit 3D directions (rows) over sqrt(rows): near 0 when
// all of them are near parallel (one direction), about 0.5-0.7 with two or three directions. The
// smallest one would also be 0 for lines on one wall, which constrain a pose well.
double DirectionSpread(const std::vector<LineMatch>& pairs) {
  if (pairs.size() < 2) return 0.0;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const LineMatch& m : pairs) {
    const Eigen::Vector3d d = m.map_segment.p2 - m.map_segment.p1;
    if (d.norm() > 0) scatter += d.normalized() * d.normalized().transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  return std::sqrt(std::max(0.0, eigen.eigenvalues()(1)) / pairs.size());
}

}  // namespace

const char* ConfidenceName(Confidence confidence) {
  switch (confidence) {
    case Confidence::kTracked:
      return "tracked";
    case Confidence::kWeak:
      return "weak";
    case Confidence::kLost:
      return "lost";
  }
  return "?";
}

bool ConfidenceOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = std::string("confidence: ") + what;
    return false;
  };
  if (!(inlier_px > 0)) return fail("inlier_px must be > 0");
  if (!(0 <= lost_match_ratio && lost_match_ratio <= tracked_match_ratio &&
        tracked_match_ratio <= 1)) {
    return fail("need 0 <= lost_match_ratio <= tracked_match_ratio <= 1");
  }
  if (!(0 <= lost_inlier_ratio && lost_inlier_ratio <= tracked_inlier_ratio &&
        tracked_inlier_ratio <= 1)) {
    return fail("need 0 <= lost_inlier_ratio <= tracked_inlier_ratio <= 1");
  }
  if (!(min_direction_spread >= 0)) return fail("min_direction_spread must be >= 0");
  if (lost_after_weak_frames < 1) return fail("lost_after_weak_frames must be >= 1");
  return true;
}

void ConfidenceOptions::VisitFields(FieldVisitor* v) {
  v->Field("inlier_px", &inlier_px, "a pair fits when its endpoint residual RMS is below this, px");
  v->Field("tracked_match_ratio", &tracked_match_ratio,
           "tracked: fitting pairs / expected pairs (min of 2D lines, visible lines, max_pairs) >= "
           "this");
  v->Field("lost_match_ratio", &lost_match_ratio,
           "lost: fitting / expected pairs below this (when min_pairs are expected)");
  v->Field("tracked_inlier_ratio", &tracked_inlier_ratio, "tracked: fitting / matched >= this");
  v->Field("lost_inlier_ratio", &lost_inlier_ratio, "lost: fitting / matched below this");
  v->Field("min_direction_spread", &min_direction_spread,
           "weak below this spread of the matched line directions (all near parallel)");
  v->Field("lost_after_weak_frames", &lost_after_weak_frames,
           "this many non-tracked frames in a row: lost");
}

// The evidence is the current frame's own pairs at its result (the window aside): how many of the
// pairs one would expect matched, whether they fit (endpoint residual RMS), how well their
// directions constrain the pose. A fallback frame is judged on its first round, at the prediction.
void Tracker::Evaluate(const FrameInput& frame, FrameResult* result) const {
  FrameTrace& trace = result->trace;
  ConfidenceEvidence& e = trace.evidence;
  const ConfidenceOptions& o = options_.confidence;
  const bool fallback = result->is_fallback();
  const std::vector<LineMatch>* pairs = &trace.final_matches;
  if (fallback && !trace.rounds.empty()) pairs = &trace.rounds.front().matches;
  PoseProblem problem;
  problem.SetIntrinsics(camera_);
  problem.cam_from_current_body.assign(1, cam_from_body_);
  for (const LineMatch& m : *pairs) {
    problem.observations.push_back(
        {0, m.observed.Coefficients(), m.map_segment.p1, m.map_segment.p2});
  }
  e.pairs = static_cast<int>(pairs->size());
  e.expected_pairs =
      std::min({static_cast<int>(frame.lines.size()),
                trace.visibility.kept + trace.visibility.clipped, options_.matcher.max_pairs});
  e.match_ratio = e.expected_pairs > 0 ? static_cast<double>(e.pairs) / e.expected_pairs : 0.0;
  const Rigid3d body_from_map = result->map_from_body.Inverse();
  double sum = 0.0;
  e.inliers = 0;
  for (const PoseObservation& observation : problem.observations) {
    const double s = PoseResiduals(problem, observation, body_from_map).squaredNorm() / 2.0;
    sum += std::isfinite(s) ? s : 1e12;
    e.inliers += std::isfinite(s) && std::sqrt(s) < o.inlier_px;
  }
  e.inlier_ratio = e.pairs > 0 ? static_cast<double>(e.inliers) / e.pairs : 0.0;
  e.residual_rms_px = e.pairs > 0 ? std::sqrt(sum / e.pairs) : 0.0;
  e.direction_spread = DirectionSpread(*pairs);
  // The share of the expected pairs that matched AND fit: a wrong pose gathers few pairs, and
  // chance pairs do not fit one pose.
  const int min_pairs = options_.min_pairs;
  const double fitting_share =
      e.expected_pairs > 0 ? static_cast<double>(e.inliers) / e.expected_pairs : 0.0;
  e.contradicted = (e.expected_pairs >= min_pairs && fitting_share < o.lost_match_ratio) ||
                   (e.pairs >= min_pairs && e.inlier_ratio < o.lost_inlier_ratio);
  const bool supported =
      !fallback && e.pairs >= min_pairs && fitting_share >= o.tracked_match_ratio &&
      e.inlier_ratio >= o.tracked_inlier_ratio && e.direction_spread >= o.min_direction_spread;
  trace.confidence = e.contradicted ? Confidence::kLost
                     : supported    ? Confidence::kTracked
                                    : Confidence::kWeak;
  e.weak_run = trace.confidence == Confidence::kTracked ? 0 : state_.weak_run + 1;
  if (e.weak_run >= o.lost_after_weak_frames) trace.confidence = Confidence::kLost;
  const int recent = std::clamp(options_.recovery.recent_frames, 1, 64);
  std::uint64_t mask =
      (state_.recent_weak << 1) | std::uint64_t{trace.confidence != Confidence::kTracked};
  if (recent < 64) mask &= (std::uint64_t{1} << recent) - 1;
  e.recent_weak = std::popcount(mask);
}

}  // namespace lineloc::core
