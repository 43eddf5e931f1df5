// Window hypotheses (RecoveryOptions::window_hypotheses; docs/tracking.md, ninth pass): the
// whole joint window moved along the camera's optical axis, re-matched and solved, scored by its
// frames' fitting pairs without the max_pairs budget.
#include "lineloc/core/tracking/tracker.h"

#include "tracker_internal.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace lineloc::core {

// The frames' fitting pairs of matches at map_from_body (residual RMS below inlier_px).
int Tracker::FittingPairs(const std::vector<LineMatch>& matches,
                          const Rigid3d& map_from_body) const {
  PoseProblem problem;
  problem.SetIntrinsics(camera_);
  problem.cam_from_current_body.assign(1, cam_from_body_);
  const Rigid3d body_from_map = map_from_body.Inverse();
  int fitting = 0;
  for (const LineMatch& m : matches) {
    const PoseObservation o{0, m.observed.Coefficients(), m.map_segment.p1, m.map_segment.p2};
    const double s = PoseResiduals(problem, o, body_from_map).squaredNorm() / 2.0;
    fitting += std::isfinite(s) && std::sqrt(s) < options_.confidence.inlier_px;
  }
  return fitting;
}

// The joint window at `shift` (map frame): the window's frames and the current one (at
// `current`) moved by it, every frame re-matched at its pose and the window solved, rounds like
// Solve's; then each frame is re-matched with the last gates (its pairs) and scored with the
// normal gates and no max_pairs budget (the frames' fitting pairs, summed). Frames are in the
// joint window's order: 0 the current one, then the window's newest first.
struct Tracker::Reassociation {
  bool ok = false;
  int score = 0;
  std::vector<Rigid3d> poses;
  std::vector<std::vector<LineMatch>> matches;
};

void Tracker::Reassociate(const FrameInput& frame, const Rigid3d& current,
                          const Rigid3d& moved_from_map, Reassociation* out) const {
  Window window;
  BuildWindowProblem(frame, &window);
  const int frames = static_cast<int>(window.joint.frames.size());
  const int count = static_cast<int>(state_.window.size());
  std::vector<const std::vector<Segment2d>*> lines(frames);
  lines[0] = &frame.lines;
  for (int f = 1; f < frames; ++f) lines[f] = &state_.window[count - f].lines;
  std::vector<Rigid3d> poses = window.starts;
  poses[0] = current;
  for (Rigid3d& pose : poses) pose = moved_from_map * pose;
  out->matches.assign(frames, {});
  PoseOptimizerOptions optimizer = options_.optimizer;
  optimizer.mode = options_.solver;
  std::vector<VisibleLine> visible;
  const auto match = [&](int f, const MatcherOptions& gates, std::vector<LineMatch>* matches) {
    ComputeVisibleLines(map_, camera_, CamFromMap(poses[f]), options_.visibility, &visible);
    MatchLines(*lines[f], visible, camera_, CamFromMap(poses[f]), gates, matches, nullptr);
  };
  double shrink = 1.0;
  for (int round = 0; round < options_.refinement_iterations; ++round) {
    WindowProblem problem = window.joint;
    int pairs = 0;
    for (int f = 0; f < frames; ++f) {
      match(f, options_.matcher.Shrunk(shrink), &out->matches[f]);
      problem.frames[f].observations.clear();
      internal::AppendPairs(out->matches[f], 0, &problem.frames[f]);
      pairs += static_cast<int>(out->matches[f].size());
    }
    if (out->matches[0].empty() || pairs < options_.min_pairs) return;
    if (!OptimizeWindow(problem, optimizer, &poses).IsSolutionUsable()) return;
    shrink *= options_.refinement_shrink;
  }
  MatcherOptions unbudgeted = options_.matcher;
  unbudgeted.max_pairs = std::numeric_limits<int>::max();
  std::vector<LineMatch> all;
  out->score = 0;
  for (int f = 0; f < frames; ++f) {
    match(f, options_.matcher.Shrunk(shrink), &out->matches[f]);
    MatchLines(*lines[f], visible, camera_, CamFromMap(poses[f]), unbudgeted, &all, nullptr);
    out->score += FittingPairs(all, poses[f]);
  }
  out->poses = std::move(poses);
  out->ok = true;
}

// Window hypotheses (RecoveryOptions::window_*): the window moved along the camera's optical
// axis, its x and y axes and diagonally, or so that the current frame lands on the registered pose,
// re-matched and solved; the best replaces the window when its frames fit clearly more pairs than
// the unmoved window re-matched the same way (docs/tracking.md, ninth and tenth passes).
void Tracker::TryWindowHypotheses(const FrameInput& frame, const Rigid3d* registered,
                                  FrameResult* result) const {
  const RecoveryOptions& o = options_.recovery;
  if (o.window_hypotheses <= 0 && o.window_lateral_hypotheses <= 0 &&
      o.window_diagonal_hypotheses <= 0 && registered == nullptr) {
    return;
  }
  RecoveryAttempt& attempt = result->trace.recovery;
  const Rigid3d& current = result->map_from_body;
  Reassociation base;  // not ok (no pairs where the window is): its score is 0
  Reassociate(frame, current, Rigid3d(), &base);
  Reassociation best;
  Eigen::Vector3d best_shift = Eigen::Vector3d::Zero();  // in the current camera's frame
  bool best_registered = false;
  const auto consider = [&](const Rigid3d& moved_from_map, const Eigen::Vector3d& shift_cam,
                            bool from_registration) {
    Reassociation candidate;
    Reassociate(frame, current, moved_from_map, &candidate);
    if (candidate.ok && (!best.ok || candidate.score > best.score)) {
      best = std::move(candidate);
      best_shift = shift_cam;
      best_registered = from_registration;
    }
  };
  const Eigen::Matrix3d map_from_cam = (current * body_from_cam_).RotationMatrix();
  const auto shift = [&](const Eigen::Vector3d& shift_cam) {
    consider(Rigid3d(Eigen::Quaterniond::Identity(), map_from_cam * shift_cam), shift_cam, false);
  };
  const double step = o.window_hypothesis_step_m;
  // Along the optical axis first, then the camera's x and y, then diagonally (z with y, z with x).
  for (const int axis : {2, 0, 1}) {
    const int count = axis == 2 ? o.window_hypotheses : o.window_lateral_hypotheses;
    for (int k = 1; k <= count; ++k) {
      for (const double sign : {-1.0, 1.0}) shift(sign * k * step * Eigen::Vector3d::Unit(axis));
    }
  }
  for (const int other : {1, 0}) {
    for (int k = 1; k <= o.window_diagonal_hypotheses; ++k) {
      for (const double along : {-1.0, 1.0}) {
        for (const double across : {-1.0, 1.0}) {
          shift(k * step *
                (along * Eigen::Vector3d::UnitZ() + across * Eigen::Vector3d::Unit(other)));
        }
      }
    }
  }
  if (registered != nullptr) {
    consider(*registered * current.Inverse(), Eigen::Vector3d::Zero(), true);
  }
  attempt.window_tried = true;
  if (!best.ok) return;
  attempt.window_shift_cam = best_shift;
  attempt.window_registered = best_registered;
  attempt.window_score = best.score;
  attempt.window_base_score = base.score;
  const double margin = o.window_accept_sigma * std::sqrt(double(best.score + base.score));
  if (!(best.score >= o.window_accept_ratio * base.score && best.score >= base.score + margin &&
        best.score > base.score)) {
    return;
  }
  FrameResult candidate;
  Verify(frame, best.poses[0], options_.matcher, &candidate);
  // Judged on its evidence: a hypothesis tried in a long non-tracked run is lost by the run's
  // length whatever it fits (lost_after_weak_frames), and that refused every one of them there.
  if (candidate.trace.evidence.contradicted) return;
  attempt.accepted = true;
  attempt.window_accepted = true;
  attempt.registered_map_from_body = best.poses[0];
  attempt.evidence = candidate.trace.evidence;
  attempt.jump_m = TranslationDistance(best.poses[0], result->map_from_body);
  attempt.jump_deg = RotationDistanceDeg(best.poses[0], result->map_from_body);
  char detail[160];
  if (best_registered) {
    std::snprintf(detail, sizeof(detail),
                  "window moved %.2f m to the registered pose: %d fitting pairs, unmoved %d",
                  attempt.jump_m, best.score, base.score);
  } else {
    std::snprintf(detail, sizeof(detail),
                  "window moved (%+.2f, %+.2f, %+.2f) m (camera x, y, optical axis): %d fitting "
                  "pairs, unmoved %d",
                  best_shift.x(), best_shift.y(), best_shift.z(), best.score, base.score);
  }
  attempt.detail = detail;
  attempt.window_poses.assign(best.poses.begin() + 1, best.poses.end());
  attempt.window_matches.assign(best.matches.begin() + 1, best.matches.end());
  result->map_from_body = best.poses[0];
  result->fallback = Fallback::kNone;
  result->fallback_detail.clear();
  result->trace.final_matches = best.matches[0];
  result->trace.pairs_after_refinement = static_cast<int>(best.matches[0].size());
  result->trace.confidence = candidate.trace.confidence;
  result->trace.evidence = candidate.trace.evidence;
}

}  // namespace lineloc::core
