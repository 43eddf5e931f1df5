// The tracker over synthetic sequences with known answers: drifting VIO prior, no prior,
// fallbacks, the reference mode and deterministic re-runs.
#include "lineloc/core/tracking/synthetic_scene.h"
#include "lineloc/core/tracking/tracker.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace lineloc::core {
namespace {

struct Sequence {
  LineMap map = MakeSyntheticRoomMap(11);
  Camera camera = MakeSyntheticCamera();
  Rigid3d body_from_cam = MakeSyntheticBodyFromCam();
  Trajectory groundtruth;
  std::vector<FrameInput> frames;

  // The VIO prior drifts by a translation random walk of `drift_m` per frame and a yaw of
  // 0.03 degree per frame when drift_m > 0.
  Sequence(int count, double noise_px, double drift_m, bool with_prior) {
    groundtruth = MakeSyntheticTrajectory(count, Eigen::Vector3d(0, 0, 1.5), 0.6, 100.0);
    SyntheticSequenceOptions options;
    options.noise_px = noise_px;
    options.drift_m = drift_m;
    options.drift_yaw_rad = drift_m > 0 ? 0.0005 : 0.0;
    options.with_prior = with_prior;
    frames = MakeSyntheticFrames(map, camera, body_from_cam, groundtruth, options);
  }
  Tracker MakeTracker(const TrackerOptions& options = {}) const {
    Tracker tracker(map, camera, body_from_cam, options);
    tracker.Initialize(frames[0].time_s, groundtruth.poses[0].pose, frames[0].prior_map_from_body);
    return tracker;
  }
};

TEST(Tracker, FollowsTheGroundTruthWithNoisyLines) {
  const Sequence sequence(40, 0.5, 0.0, true);
  Tracker tracker = sequence.MakeTracker();
  for (size_t k = 1; k < sequence.frames.size(); ++k) {
    const FrameResult result = tracker.Track(sequence.frames[k]);
    const Rigid3d& truth = sequence.groundtruth.poses[k].pose;
    ASSERT_FALSE(result.is_fallback()) << k << ": " << result.fallback_detail;
    EXPECT_LT(TranslationDistance(result.map_from_body, truth), 0.008) << k;
    EXPECT_LT(RotationDistanceDeg(result.map_from_body, truth), 0.15) << k;
    const FrameTrace& trace = result.trace;
    EXPECT_EQ(trace.prediction_source, PredictionSource::kVio);
    EXPECT_EQ(trace.visible_lines.size(), sequence.map.size());
    EXPECT_GT(trace.visibility.kept + trace.visibility.clipped, 20);
    ASSERT_EQ(trace.rounds.size(), size_t(tracker.options().refinement_iterations));
    EXPECT_LT(trace.rounds[1].max_distance_px, trace.rounds[0].max_distance_px);
    EXPECT_LE(trace.pairs_before_refinement, 40);
    EXPECT_GE(trace.pairs_after_refinement, 8);
    EXPECT_EQ(trace.window_frames, std::min<int>(k - 1, 10));
    EXPECT_LE(trace.rounds[0].window_pairs, 440);
    EXPECT_GE(trace.rounds[0].summary.iterates.size(), 2u);
    EXPECT_FALSE(trace.rounds[0].candidates.empty());
    EXPECT_GT(trace.degeneracy.min_eigenvalue, 0.0);
    EXPECT_TRUE(result.cam_from_map.translation.isApprox(
        (sequence.body_from_cam.Inverse() * result.map_from_body.Inverse()).translation));
  }
}

// Observations drawn without the tracker's visibility code (ObserveMapLines uses it): a plain
// pinhole (no distortion: the synthetic camera has none), the near plane cut in 3D, then
// Liang-Barsky against the image rectangle in 2D, lines shorter than 20 px dropped. A bug in
// ComputeVisibleLines would be shared by the tracker and ObserveMapLines, never by this.
std::vector<Segment2d> IndependentObservations(const LineMap& map, const Camera& camera,
                                               const Rigid3d& cam_from_map) {
  std::vector<Segment2d> lines;
  for (const Segment3d& s : map.segments) {
    Eigen::Vector3d a = cam_from_map * s.p1, b = cam_from_map * s.p2;
    const double near = 0.1;
    if (a.z() < near && b.z() < near) continue;
    if (a.z() < near) a += (near - a.z()) / (b.z() - a.z()) * (b - a);
    if (b.z() < near) b += (near - b.z()) / (a.z() - b.z()) * (a - b);
    const Eigen::Vector2d pa(camera.fx * a.x() / a.z() + camera.cx,
                             camera.fy * a.y() / a.z() + camera.cy);
    const Eigen::Vector2d pb(camera.fx * b.x() / b.z() + camera.cx,
                             camera.fy * b.y() / b.z() + camera.cy);
    const Eigen::Vector2d d = pb - pa;
    double t0 = 0, t1 = 1;
    bool inside = true;
    // p(t) = pa + t d inside 0 <= x <= w, 0 <= y <= h: each bound q + t p >= 0.
    const double bounds[4][2] = {{d.x(), pa.x()},
                                 {-d.x(), camera.width - pa.x()},
                                 {d.y(), pa.y()},
                                 {-d.y(), camera.height - pa.y()}};
    for (const auto& [p, q] : bounds) {
      if (p == 0) {
        inside &= q >= 0;
      } else if (p > 0) {
        t0 = std::max(t0, -q / p);
      } else {
        t1 = std::min(t1, -q / p);
      }
    }
    if (!inside || t0 >= t1) continue;
    const Segment2d clipped(pa + t0 * d, pa + t1 * d);
    if (clipped.Length() >= 20.0) lines.push_back(clipped);
  }
  return lines;
}

TEST(Tracker, FollowsTheGroundTruthOnIndependentlyDrawnObservations) {
  Sequence sequence(30, 0.0, 0.001, true);
  const Rigid3d cam_from_body = sequence.body_from_cam.Inverse();
  int at_top = 0, at_bottom = 0, at_sides = 0;  // clipped endpoints on each border
  for (size_t k = 0; k < sequence.frames.size(); ++k) {
    const Rigid3d cam_from_map = cam_from_body * sequence.groundtruth.poses[k].pose.Inverse();
    const std::vector<Segment2d> independent =
        IndependentObservations(sequence.map, sequence.camera, cam_from_map);
    // The tracker's generator sees the same segments (its clipping agrees with this one).
    const std::vector<Segment2d>& own = sequence.frames[k].lines;
    ASSERT_EQ(independent.size(), own.size()) << k;
    for (const Segment2d& line : independent) {
      double best = 1e9;
      for (const Segment2d& other : own) {
        best = std::min(best, std::max((line.p1 - other.p1).norm(), (line.p2 - other.p2).norm()));
        best = std::min(best, std::max((line.p1 - other.p2).norm(), (line.p2 - other.p1).norm()));
      }
      EXPECT_LT(best, 1e-6) << k;
      for (const Eigen::Vector2d& p : {line.p1, line.p2}) {
        at_top += std::abs(p.y()) < 1e-6;
        at_bottom += std::abs(p.y() - sequence.camera.height) < 1e-6;
        at_sides += std::abs(p.x()) < 1e-6 || std::abs(p.x() - sequence.camera.width) < 1e-6;
      }
    }
    sequence.frames[k].lines = independent;
  }
  EXPECT_GT(at_top, 5);  // every border was exercised
  EXPECT_GT(at_bottom, 5);
  EXPECT_GT(at_sides, 5);
  Tracker tracker = sequence.MakeTracker();
  for (size_t k = 1; k < sequence.frames.size(); ++k) {
    const FrameResult result = tracker.Track(sequence.frames[k]);
    const Rigid3d& truth = sequence.groundtruth.poses[k].pose;
    ASSERT_FALSE(result.is_fallback()) << k << ": " << result.fallback_detail;
    // The prior's yaw drifts 0.03 degree per frame (0.87 by the end): following it fails here.
    EXPECT_LT(TranslationDistance(result.map_from_body, truth), 0.012) << k;
    EXPECT_LT(RotationDistanceDeg(result.map_from_body, truth), 0.25) << k;
  }
}

TEST(Tracker, StaysBoundedWhileThePriorDrifts) {
  // The window trusts the VIO relative motions (as the paper does), so their errors bias the
  // pose; the error stays bounded while the prior's keeps growing.
  const Sequence sequence(40, 0.5, 0.002, true);
  Tracker tracker = sequence.MakeTracker();
  double worst_m = 0.0, worst_deg = 0.0;
  for (size_t k = 1; k < sequence.frames.size(); ++k) {
    const FrameResult result = tracker.Track(sequence.frames[k]);
    ASSERT_FALSE(result.is_fallback()) << k << ": " << result.fallback_detail;
    const Rigid3d& truth = sequence.groundtruth.poses[k].pose;
    worst_m = std::max(worst_m, TranslationDistance(result.map_from_body, truth));
    worst_deg = std::max(worst_deg, RotationDistanceDeg(result.map_from_body, truth));
  }
  const Rigid3d prior_end = sequence.groundtruth.poses[0].pose *
                            sequence.frames[0].prior_map_from_body->Inverse() *
                            *sequence.frames.back().prior_map_from_body;
  const double prior_deg = RotationDistanceDeg(prior_end, sequence.groundtruth.poses.back().pose);
  EXPECT_GT(prior_deg, 1.0);
  EXPECT_LT(worst_deg, 0.4);
  EXPECT_LT(worst_m, 0.03);
}

TEST(Tracker, ConstantVelocityWithoutPrior) {
  const Sequence sequence(30, 0.5, 0.0, false);
  Tracker tracker = sequence.MakeTracker();
  for (size_t k = 1; k < sequence.frames.size(); ++k) {
    const FrameResult result = tracker.Track(sequence.frames[k]);
    ASSERT_FALSE(result.is_fallback()) << k << ": " << result.fallback_detail;
    EXPECT_EQ(result.trace.prediction_source, PredictionSource::kConstantVelocity);
    EXPECT_LT(TranslationDistance(result.map_from_body, sequence.groundtruth.poses[k].pose), 0.02);
    EXPECT_LT(RotationDistanceDeg(result.map_from_body, sequence.groundtruth.poses[k].pose), 0.3);
    EXPECT_EQ(result.trace.window_frames, 0) << "no VIO motion: the window is not used";
  }
}

// The paper's window (VIO exact): fewer than min_pairs current-frame pairs take the prediction.
// (The joint window counts the window's pairs too: tracking_robust_test.cpp.)
TEST(Tracker, TooFewPairsTakesThePrediction) {
  Sequence sequence(5, 0.0, 0.0, true);
  sequence.frames[3].lines.resize(5);
  TrackerOptions options;
  options.vio.in_window = false;
  Tracker tracker = sequence.MakeTracker(options);
  for (int k = 1; k < 3; ++k) tracker.Track(sequence.frames[k]);
  const FrameResult result = tracker.Track(sequence.frames[3]);
  EXPECT_EQ(result.fallback, Fallback::kTooFewPairs) << result.fallback_detail;
  EXPECT_TRUE(
      result.map_from_body.translation.isApprox(result.trace.predicted_map_from_body.translation));
  EXPECT_TRUE(result.trace.final_matches.empty());
}

TEST(Tracker, JumpGuardRejectsAMotionFarFromThePrediction) {
  Sequence sequence(5, 0.0, 0.0, true);
  // The VIO claims the body moved 5 cm more than it did at frame 3: the lines pull it back,
  // which a guard of 1 cm refuses.
  for (int k = 3; k < 5; ++k) sequence.frames[k].prior_map_from_body->translation.x() += 0.05;
  TrackerOptions options;
  options.max_jump_m = 0.01;
  options.window_size = 0;  // the current frame alone pulls the pose the full 5 cm back
  Tracker tracker = sequence.MakeTracker(options);
  for (int k = 1; k < 3; ++k) EXPECT_FALSE(tracker.Track(sequence.frames[k]).is_fallback());
  const FrameResult result = tracker.Track(sequence.frames[3]);
  EXPECT_EQ(result.fallback, Fallback::kJumpGuard) << result.fallback_detail;
  EXPECT_NEAR(result.trace.jump_m, 0.05, 0.01);
}

// From the same state, on the same frame. With consistent inputs (noise-free lines, exact VIO
// motion, the last estimate off by 3 cm / 0.5 degree so that both solvers have work) both reach
// the true pose; with noisy lines and a drifting prior the original's 0.1-step clipping keeps
// other endpoints of border-crossing lines, which moves the optimum slightly.
class TrackerModes : public ::testing::TestWithParam<double> {};

TEST_P(TrackerModes, ReferenceModeReachesTheSamePoseFromTheSameState) {
  const double noise_px = GetParam();
  const bool consistent = noise_px == 0.0;
  const Sequence sequence(16, noise_px, consistent ? 0.0 : 0.002, true);
  // The same problem for both solvers: the paper's window (VIO motion exact), since the fast
  // mode's joint window with VIO factors is a different problem by design.
  TrackerOptions fast_options;
  fast_options.vio.in_window = false;
  fast_options.matcher.collinear_px = 0.0;  // reference mode uses the paper's matcher
  Tracker tracker = sequence.MakeTracker(fast_options);
  TrackerOptions reference = tracker.options();
  reference.solver = SolverMode::kReference;
  for (size_t k = 1; k < sequence.frames.size(); ++k) {
    TrackerState before = tracker.SaveState();
    if (consistent) {
      Rigid3d& last = before.window.back().map_from_body;
      last = Rigid3d(QuaternionFromAxisAngle({0, 0.5 * kDegToRad, 0}) * last.rotation,
                     last.translation + Eigen::Vector3d(0.02, -0.02, 0.01));
      tracker.RestoreState(before);
    }
    const FrameResult fast = tracker.Track(sequence.frames[k]);
    const TrackerState after_fast = tracker.SaveState();
    tracker.RestoreState(before);
    tracker.set_options(reference);
    const FrameResult slow = tracker.Track(sequence.frames[k]);
    tracker.set_options(fast_options);
    tracker.RestoreState(after_fast);
    EXPECT_EQ(slow.trace.mode, SolverMode::kReference);
    ASSERT_FALSE(fast.is_fallback() || slow.is_fallback())
        << fast.fallback_detail << slow.fallback_detail;
    EXPECT_LT(TranslationDistance(fast.map_from_body, slow.map_from_body), consistent ? 1e-5 : 2e-3)
        << k;
    EXPECT_LT(RotationDistanceDeg(fast.map_from_body, slow.map_from_body), consistent ? 1e-4 : 0.03)
        << k;
    if (consistent) {
      EXPECT_LT(TranslationDistance(fast.map_from_body, sequence.groundtruth.poses[k].pose), 1e-6);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(NoiseFreeAndNoisy, TrackerModes, ::testing::Values(0.0, 0.5));

void ExpectSameResult(const FrameResult& a, const FrameResult& b) {
  EXPECT_EQ(a.map_from_body.translation, b.map_from_body.translation);
  EXPECT_EQ(a.map_from_body.rotation.coeffs(), b.map_from_body.rotation.coeffs());
  EXPECT_EQ(a.fallback, b.fallback);
  ASSERT_EQ(a.trace.rounds.size(), b.trace.rounds.size());
  for (size_t r = 0; r < a.trace.rounds.size(); ++r) {
    EXPECT_EQ(a.trace.rounds[r].matches.size(), b.trace.rounds[r].matches.size());
    EXPECT_EQ(a.trace.rounds[r].summary.final_cost, b.trace.rounds[r].summary.final_cost);
  }
  EXPECT_EQ(a.trace.final_matches.size(), b.trace.final_matches.size());
}

// Restoring the state saved before a frame and tracking it again (what the GUI does for every
// slider change) is a pure function of (state, options, input).
TEST(Tracker, RerunFromTheSavedStateIsDeterministic) {
  const Sequence sequence(12, 0.8, 0.002, true);
  Tracker tracker = sequence.MakeTracker();
  for (int k = 1; k < 8; ++k) tracker.Track(sequence.frames[k]);
  const TrackerOptions options = tracker.options();
  const TrackerState before = tracker.SaveState();
  const auto rerun = [&](const TrackerOptions& with) {
    tracker.RestoreState(before);
    tracker.set_options(with);
    return tracker.Track(sequence.frames[8]);
  };
  const FrameResult first = tracker.Track(sequence.frames[8]);
  ExpectSameResult(first, rerun(options));
  TrackerOptions tight = options;
  tight.matcher.max_distance_px = 8.0;
  tight.refinement_iterations = options.refinement_iterations == 2 ? 3 : 2;
  const FrameResult changed = rerun(tight);
  EXPECT_EQ(changed.trace.rounds.size(), size_t(tight.refinement_iterations));
  EXPECT_NE(changed.map_from_body.translation, first.map_from_body.translation);
  ExpectSameResult(first, rerun(options));
  // The state after the re-run is the state after the first run: the next frame agrees too.
  Tracker fresh = sequence.MakeTracker();
  for (int k = 1; k <= 8; ++k) fresh.Track(sequence.frames[k]);
  ExpectSameResult(fresh.Track(sequence.frames[9]), tracker.Track(sequence.frames[9]));
}

TEST(TrackerOptions, ValidateNamesTheField) {
  TrackerOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.matcher.max_pairs = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("matcher: max_pairs"), std::string::npos);
}

}  // namespace
}  // namespace lineloc::core

namespace lineloc::core {
namespace {

// When refinement stops early (a round re-matches fewer than min_pairs), the final re-match uses
// the gates of the round that stopped, not gates shrunk once more (that starved the window under
// a poor VIO prior).
TEST(Tracker, EarlyStopKeepsTheStoppedRoundsGates) {
  const Sequence sequence(3, 3.0, 0.0, true);
  TrackerOptions options;
  options.refinement_shrink = 0.15;  // round 1: d0 3.75 px against 3 px endpoint noise
  Tracker tracker = sequence.MakeTracker(options);
  const FrameResult result = tracker.Track(sequence.frames[1]);
  const FrameTrace& trace = result.trace;
  ASSERT_EQ(trace.rounds.size(), 2u);
  const size_t stopped_round_pairs = trace.rounds[1].matches.size();
  ASSERT_GT(stopped_round_pairs, 0u) << "the set-up must leave some pairs in round 1";
  ASSERT_LT(stopped_round_pairs, static_cast<size_t>(options.min_pairs)) << trace.note;
  EXPECT_FALSE(result.is_fallback());
  EXPECT_EQ(trace.final_matches.size(), stopped_round_pairs);
}

}  // namespace
}  // namespace lineloc::core
