// Robust tracking (issue 11): the joint window's VIO factor, confidence from evidence (a start 70
// degrees off is lost), the geometry guards (an endpoint behind the camera) and a recovery after a
// forced loss; the simulator's correlated VIO error.
#include "lineloc/core/simulation/simulation.h"
#include "lineloc/core/tracking/synthetic_scene.h"
#include "lineloc/core/tracking/tracker.h"
#include "lineloc/core/tracking/window_optimizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace lineloc::core {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

Rigid3d Perturb(const Rigid3d& pose, const Vector6d& delta) {
  return Rigid3d(QuaternionFromAxisAngle(delta.head<3>()), delta.tail<3>()) * pose;
}

TEST(RelativeMotionFactor, AnalyticJacobiansMatchNumeric) {
  RelativeMotionFactor factor;
  factor.body_i_from_body_j = Rigid3d(QuaternionFromAxisAngle({0.05, -0.02, 0.3}), {0.2, 0.1, 0});
  const Rigid3d ti(QuaternionFromAxisAngle({0.1, 0.2, -0.3}), {1.0, -0.5, 0.3});
  // T_j near D^-1 T_i (E near the identity, where the factor's linearisation holds).
  Rigid3d tj = factor.body_i_from_body_j.Inverse() * ti;
  tj = Perturb(tj, (Vector6d() << 0.01, -0.02, 0.005, 0.03, -0.01, 0.02).finished());
  Eigen::Matrix<double, 6, 6> ji, jj;
  const Vector6d e = RelativeMotionResidual(factor, ti, tj, &ji, &jj);
  const double h = 1e-7;
  for (int k = 0; k < 6; ++k) {
    Vector6d d = Vector6d::Zero();
    d[k] = h;
    const Vector6d ni = (RelativeMotionResidual(factor, Perturb(ti, d), tj, nullptr, nullptr) -
                         RelativeMotionResidual(factor, Perturb(ti, -d), tj, nullptr, nullptr)) /
                        (2 * h);
    const Vector6d nj = (RelativeMotionResidual(factor, ti, Perturb(tj, d), nullptr, nullptr) -
                         RelativeMotionResidual(factor, ti, Perturb(tj, -d), nullptr, nullptr)) /
                        (2 * h);
    // The rotation log's Jacobian is taken as I: exact at E = I, first order in |e| elsewhere.
    EXPECT_LT((ni - ji.col(k)).norm(), 0.5 * e.norm()) << k;
    EXPECT_LT((nj - jj.col(k)).norm(), 0.5 * e.norm()) << k;
  }
}

struct Sequence {
  LineMap map = MakeSyntheticRoomMap(11);
  Camera camera = MakeSyntheticCamera();
  Rigid3d body_from_cam = MakeSyntheticBodyFromCam();
  Trajectory groundtruth;
  std::vector<FrameInput> frames;
  explicit Sequence(int count, double drift_m = 0.0) {
    groundtruth = MakeSyntheticTrajectory(count, Eigen::Vector3d(0, 0, 1.5), 0.6, 100.0);
    SyntheticSequenceOptions options;
    options.noise_px = 0.5;
    options.drift_m = drift_m;
    frames = MakeSyntheticFrames(map, camera, body_from_cam, groundtruth, options);
  }
  Tracker Start(const Rigid3d& map_from_body, const TrackerOptions& options = {}) const {
    Tracker tracker(map, camera, body_from_cam, options);
    tracker.Initialize(frames[0].time_s, map_from_body, frames[0].prior_map_from_body);
    return tracker;
  }
};

// The joint window (the default) follows a drifting VIO as the paper's window does on
// consistent inputs, and every frame is tracked.
TEST(RobustTracker, JointWindowTracksAndSaysTracked) {
  const Sequence sequence(30, 0.004);
  Tracker tracker = sequence.Start(sequence.groundtruth.poses[0].pose);
  for (size_t k = 1; k < sequence.frames.size(); ++k) {
    const FrameResult result = tracker.Track(sequence.frames[k]);
    ASSERT_FALSE(result.is_fallback()) << k << ": " << result.fallback_detail;
    EXPECT_LT(TranslationDistance(result.map_from_body, sequence.groundtruth.poses[k].pose), 0.01)
        << k;
    const ConfidenceEvidence& e = result.trace.evidence;
    EXPECT_EQ(result.trace.confidence, Confidence::kTracked)
        << k << ": pairs " << e.pairs << " / " << e.expected_pairs << ", inliers " << e.inlier_ratio
        << ", rms " << e.residual_rms_px << " px, spread " << e.direction_spread;
    EXPECT_GT(result.trace.evidence.inlier_ratio, 0.8) << k;
  }
}

// A start 70 degrees off (the GUI's false "registered"): the frame must say lost, not tracked.
TEST(RobustTracker, StartSeventyDegreesOffIsLost) {
  const Sequence sequence(4);
  TrackerOptions options;
  options.recovery.enabled = false;  // the verdict of the tracking alone
  const Rigid3d truth = sequence.groundtruth.poses[0].pose;
  const Rigid3d off(truth.rotation * QuaternionFromAxisAngle({0, 0, 70 * kDegToRad}),
                    truth.translation);
  Tracker tracker = sequence.Start(off, options);
  const FrameResult result = tracker.Track(sequence.frames[1]);
  EXPECT_EQ(result.trace.confidence, Confidence::kLost)
      << "pairs " << result.trace.evidence.pairs << " / " << result.trace.evidence.expected_pairs
      << ", inliers " << result.trace.evidence.inlier_ratio;
  EXPECT_GT(RotationDistanceDeg(result.map_from_body, sequence.groundtruth.poses[1].pose), 30.0);
}

// A pair whose map endpoint is behind the camera is dropped, never mirrored or NaN: the solve
// stays finite and reaches the true pose.
TEST(RobustTracker, EndpointBehindTheCameraIsDroppedAndTheSolveIsCorrect) {
  const Sequence sequence(2);
  const Rigid3d truth = sequence.groundtruth.poses[1].pose;
  const Rigid3d cam_from_body = sequence.body_from_cam.Inverse();
  const Rigid3d cam_from_map = cam_from_body * truth.Inverse();
  PoseProblem problem;
  problem.SetIntrinsics(sequence.camera);
  problem.cam_from_current_body.assign(1, cam_from_body);
  std::vector<VisibleLine> visible;
  ComputeVisibleLines(sequence.map, sequence.camera, cam_from_map, {}, &visible);
  for (const VisibleLine& line : visible) {
    if (line.state == VisibleLine::kCulled || line.projected.Length() < 20) continue;
    problem.observations.push_back(
        {0, line.projected.Coefficients(), line.clipped_in_map.p1, line.clipped_in_map.p2});
  }
  ASSERT_GE(problem.observations.size(), 10u);
  // One more pair: an observed line with a map segment from in front to 1 m behind the camera.
  const Rigid3d map_from_cam = cam_from_map.Inverse();
  problem.observations.push_back({0, Eigen::Vector3d(1, 0, -376),
                                  map_from_cam * Eigen::Vector3d(0, 0, 2),
                                  map_from_cam * Eigen::Vector3d(0.1, 0, -1)});
  Rigid3d estimate(truth.rotation * QuaternionFromAxisAngle({0, 0.01, 0.01}),
                   truth.translation + Eigen::Vector3d(0.03, -0.02, 0.01));
  PoseOptimizerOptions options;
  const PoseOptimizerSummary summary = OptimizePose(problem, options, &estimate);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  EXPECT_EQ(summary.dropped_behind, 1);
  EXPECT_TRUE(std::isfinite(summary.final_cost));
  EXPECT_LT(TranslationDistance(estimate, truth), 1e-3);
  // The joint window solver drops it too.
  WindowProblem window;
  window.frames.push_back(problem);
  std::vector<Rigid3d> poses = {
      Rigid3d(truth.rotation, truth.translation + Eigen::Vector3d(0.02, 0, 0))};
  const PoseOptimizerSummary joint = OptimizeWindow(window, options, &poses);
  ASSERT_TRUE(joint.IsSolutionUsable()) << joint.BriefReport();
  EXPECT_EQ(joint.dropped_behind, 1);
  EXPECT_LT(TranslationDistance(poses[0], truth), 1e-3);
}

// A frame with fewer than min_pairs pairs of its own: the joint window solves it (the window's
// pairs and the VIO factor constrain it) and keeps its pairs for later windows; the paper's
// window (VIO exact, the current frame alone counts) takes the prediction; a frame without any
// pair is a fallback either way.
TEST(RobustTracker, JointWindowSolvesAFrameWithFewPairs) {
  const Sequence sequence(14, 0.004);
  const auto track_sparse = [&](const TrackerOptions& options, size_t lines) {
    Tracker tracker = sequence.Start(sequence.groundtruth.poses[0].pose, options);
    for (int k = 1; k < 12; ++k) tracker.Track(sequence.frames[k]);
    FrameInput sparse = sequence.frames[12];
    sparse.lines.resize(std::min(lines, sparse.lines.size()));
    return tracker.Track(sparse);
  };
  TrackerOptions joint;
  const FrameResult solved = track_sparse(joint, 5);
  ASSERT_GE(solved.trace.pairs_before_refinement, 1);
  ASSERT_LT(solved.trace.pairs_before_refinement, joint.min_pairs);
  EXPECT_FALSE(solved.is_fallback()) << solved.fallback_detail;
  EXPECT_GT(solved.trace.window_frames, 0);
  EXPECT_FALSE(solved.trace.final_matches.empty());
  EXPECT_LT(TranslationDistance(solved.map_from_body, sequence.groundtruth.poses[12].pose), 0.01);
  EXPECT_NE(solved.trace.confidence, Confidence::kTracked);  // thin evidence: weak at best
  EXPECT_EQ(track_sparse(joint, 0).fallback, Fallback::kTooFewPairs);
  TrackerOptions paper;
  paper.vio.in_window = false;
  EXPECT_EQ(track_sparse(paper, 5).fallback, Fallback::kTooFewPairs);
}

// Forced loss: the tracker's state is moved 3 degrees / 10 cm off mid-sequence, beyond what its
// tight gates (d0 6 px) capture, and its window's pairs are dropped (with them the joint window
// pulls its poses back by itself); the frames after it are not tracked, once lost the recovery
// registers a frame (wide basin), verifies it and tracking resumes on the true pose.
TEST(RobustTracker, RecoversAfterAForcedLoss) {
  const Sequence sequence(40);
  TrackerOptions options;
  options.matcher.max_distance_px = 6.0;
  options.recovery.min_interval_frames = 5;
  Tracker tracker = sequence.Start(sequence.groundtruth.poses[0].pose, options);
  for (int k = 1; k < 10; ++k) {
    ASSERT_EQ(tracker.Track(sequence.frames[k]).trace.confidence, Confidence::kTracked) << k;
  }
  TrackerState state = tracker.SaveState();
  for (WindowFrame& f : state.window) {
    f.map_from_body =
        Rigid3d(QuaternionFromAxisAngle({0, 0, 3 * kDegToRad}) * f.map_from_body.rotation,
                f.map_from_body.translation + Eigen::Vector3d(0.08, -0.05, 0.03));
    f.matches.clear();
  }
  tracker.RestoreState(state);
  int recovered_at = -1, not_tracked = 0;
  FrameResult result;
  for (int k = 10; k < 40; ++k) {
    result = tracker.Track(sequence.frames[k]);
    not_tracked += result.trace.confidence != Confidence::kTracked;
    if (result.trace.recovery.accepted && recovered_at < 0) recovered_at = k;
  }
  EXPECT_GT(not_tracked, 0) << "the forced loss must be seen";
  ASSERT_GE(recovered_at, 0) << "no recovery";
  EXPECT_EQ(result.trace.confidence, Confidence::kTracked);
  EXPECT_LT(TranslationDistance(result.map_from_body, sequence.groundtruth.poses[39].pose), 0.01);
}

// A slow false lock alternates tracked and weak frames and never makes a run of
// after_weak_frames: here every other frame has no lines (weak: the prediction is taken), so the
// weak run never passes 1. recent_weak_frames of the last recent_frames frames trigger the attempt.
TEST(RobustTracker, AlternatingWeakFramesTriggerARecovery) {
  Sequence sequence(30);
  for (size_t k = 1; k < sequence.frames.size(); k += 2) sequence.frames[k].lines.clear();
  const auto first_attempt = [&](const TrackerOptions& options) {
    Tracker tracker = sequence.Start(sequence.groundtruth.poses[0].pose, options);
    for (size_t k = 1; k < sequence.frames.size(); ++k) {
      const FrameResult result = tracker.Track(sequence.frames[k]);
      EXPECT_LE(result.trace.evidence.weak_run, 1) << k;
      if (result.trace.recovery.attempted) return static_cast<int>(k);
    }
    return -1;
  };
  TrackerOptions options;
  options.recovery.recent_frames = 10;
  options.recovery.recent_weak_frames = 4;
  // Frames 1, 3, 5, 7 are weak: the fourth of the last ten is frame 7.
  EXPECT_EQ(first_attempt(options), 7);
  options.recovery.recent_weak_frames = 0;  // off: the run of 3 alone never comes
  EXPECT_EQ(first_attempt(options), -1);
}

// The joint window's rotation guard: a frame whose lines were seen from a pose turned 2 degrees
// away from what the VIO says (and no window pairs) is refused (the prediction is taken,
// kJumpGuard) where the paper's 10 degree limit alone let the solve follow them.
TEST(RobustTracker, TheRotationGuardRefusesATurnTheVioDoesNotSee) {
  const Sequence sequence(12);
  Trajectory turned = sequence.groundtruth;
  Rigid3d& pose = turned.poses[10].pose;
  pose.rotation = pose.rotation * QuaternionFromAxisAngle({0, 0, 2 * kDegToRad});
  SyntheticSequenceOptions scene;
  scene.noise_px = 0.5;
  const std::vector<FrameInput> seen =
      MakeSyntheticFrames(sequence.map, sequence.camera, sequence.body_from_cam, turned, scene);
  FrameInput frame = sequence.frames[10];
  frame.lines = seen[10].lines;
  const auto track = [&](const TrackerOptions& options) {
    Tracker tracker = sequence.Start(sequence.groundtruth.poses[0].pose, options);
    for (int k = 1; k < 10; ++k) {
      EXPECT_EQ(tracker.Track(sequence.frames[k]).trace.confidence, Confidence::kTracked) << k;
    }
    // Without the window's pairs (they would hold the pose by themselves) the frame's own lines
    // decide, as in a stretch of clutter.
    TrackerState state = tracker.SaveState();
    for (WindowFrame& f : state.window) f.matches.clear();
    tracker.RestoreState(state);
    return tracker.Track(frame);
  };
  TrackerOptions options;
  options.recovery.enabled = false;
  const FrameResult guarded = track(options);
  EXPECT_EQ(guarded.fallback, Fallback::kJumpGuard) << guarded.fallback_detail;
  EXPECT_LT(RotationDistanceDeg(guarded.map_from_body, sequence.groundtruth.poses[10].pose), 0.1);
  options.jump_floor_deg = 0.0;  // max_jump_deg (10) only
  const FrameResult followed = track(options);
  EXPECT_EQ(followed.fallback, Fallback::kNone);
  EXPECT_GT(RotationDistanceDeg(followed.map_from_body, sequence.groundtruth.poses[10].pose), 1.0);
}

// From frame 10 on every frame sees 10 of its lines from a pose walking away from the truth
// (step_m along the map's x and step_deg about its z more per frame), among 40 random segments,
// as in a stretch of clutter.
std::vector<FrameInput> WalkedFrames(const Sequence& sequence, int count, double step_m,
                                     double step_deg) {
  Trajectory walked = sequence.groundtruth;
  for (int k = 10; k < count; ++k) {
    Rigid3d& pose = walked.poses[k].pose;
    pose.translation += Eigen::Vector3d(step_m * (k - 9), 0, 0);
    pose.rotation = pose.rotation * QuaternionFromAxisAngle({0, 0, step_deg * (k - 9) * kDegToRad});
  }
  SyntheticSequenceOptions scene;
  scene.noise_px = 0.5;
  const std::vector<FrameInput> seen =
      MakeSyntheticFrames(sequence.map, sequence.camera, sequence.body_from_cam, walked, scene);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<FrameInput> frames = sequence.frames;
  for (int k = 10; k < count; ++k) {
    EXPECT_GE(seen[k].lines.size(), 10u) << k;
    frames[k].lines.assign(seen[k].lines.begin(),
                           seen[k].lines.begin() + std::min<size_t>(10, seen[k].lines.size()));
    for (int c = 0; c < 40; ++c) {
      const Eigen::Vector2d a(u(random) * sequence.camera.width,
                              u(random) * sequence.camera.height);
      const double angle = u(random) * M_PI;
      frames[k].lines.emplace_back(a, a + 80.0 * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
    }
  }
  return frames;
}

// Tracks `frames` (WalkedFrames) with no window pairs from frame 10 on; every frame from there
// is not tracked; *refused counts the dead-reckoning guard's refusals. The last frame's result.
FrameResult TrackWalk(const Sequence& sequence, const std::vector<FrameInput>& frames,
                      const TrackerOptions& options, int* refused) {
  Tracker tracker = sequence.Start(sequence.groundtruth.poses[0].pose, options);
  for (int k = 1; k < 10; ++k) {
    EXPECT_EQ(tracker.Track(frames[k]).trace.confidence, Confidence::kTracked) << k;
  }
  *refused = 0;
  FrameResult result;
  for (int k = 10; k < static_cast<int>(frames.size()); ++k) {
    TrackerState state = tracker.SaveState();
    for (WindowFrame& f : state.window) f.matches.clear();
    tracker.RestoreState(state);
    result = tracker.Track(frames[k]);
    EXPECT_NE(result.trace.confidence, Confidence::kTracked) << k;
    const bool guard = result.fallback_detail.find("dead reckoning") != std::string::npos;
    EXPECT_EQ(guard, result.fallback == Fallback::kJumpGuard && options.dead_reckoning_sigma > 0)
        << k << ": " << result.fallback_detail;
    *refused += guard;
  }
  return result;
}

// Weak, not tracked: 10 fitting pairs are a third of the expected ones in this small room.
TrackerOptions WalkOptions() {
  TrackerOptions options;
  options.recovery.enabled = false;
  options.confidence.tracked_match_ratio = 0.5;
  return options;
}

// The dead-reckoning guard (TrackerOptions::dead_reckoning_sigma): the walk of 5 cm and 0.2
// degrees per frame (WalkedFrames). Each step passes the per-frame guard, whose limit grows with
// the time since the last tracked frame, and the track walks away with the lines; with the guard
// it stays within its limits of the VIO dead reckoning (exact here: the truth), the frames beyond
// them refused.
TEST(RobustTracker, TheDeadReckoningGuardStopsAWalkInAWeakStretch) {
  const int count = 30;
  const Sequence sequence(count);
  const std::vector<FrameInput> frames = WalkedFrames(sequence, count, 0.05, 0.2);
  const Rigid3d& truth = sequence.groundtruth.poses[count - 1].pose;
  TrackerOptions options = WalkOptions();
  int refused = 0;
  const FrameResult guarded = TrackWalk(sequence, frames, options, &refused);
  EXPECT_GT(refused, 0);
  // The limits at the last frame: 3 x sqrt(0.05^2 + 0.1^2 x 1 s + (0.05 m/s x 1 s)^2) = 0.37 m
  // (dead_reckoning_position_sigma), 6 x 0.33 = 2 degrees (the walk: 1 m, 4 degrees).
  EXPECT_LT(TranslationDistance(guarded.map_from_body, truth), 0.45);
  EXPECT_LT(RotationDistanceDeg(guarded.map_from_body, truth), 2.2);
  options.dead_reckoning_sigma = 0.0;
  const FrameResult followed = TrackWalk(sequence, frames, options, &refused);
  EXPECT_EQ(refused, 0);
  EXPECT_GT(TranslationDistance(followed.map_from_body, truth), 0.9);
  EXPECT_GT(RotationDistanceDeg(followed.map_from_body, truth), 3.0);
}

// The guard's position limit has its own sigma (TrackerOptions::dead_reckoning_position_sigma,
// 3): a walk in position alone (5 cm per frame, no turn, as a slow false lock along re-matched
// lines) is held within 3 sigma of the dead reckoning, where the rotation's 6 sigma would let it
// go twice as far; 0 takes dead_reckoning_sigma (6) for the position too.
TEST(RobustTracker, TheDeadReckoningGuardHoldsThePositionAtItsOwnSigma) {
  const int count = 30;
  const Sequence sequence(count);
  const std::vector<FrameInput> frames = WalkedFrames(sequence, count, 0.05, 0.0);
  const Rigid3d& truth = sequence.groundtruth.poses[count - 1].pose;
  TrackerOptions options = WalkOptions();
  ASSERT_EQ(options.dead_reckoning_position_sigma, 3.0);
  int refused = 0;
  const FrameResult held = TrackWalk(sequence, frames, options, &refused);
  EXPECT_GT(refused, 0);
  // 3 x 0.122 m = 0.37 m at the last frame (1 s after the last tracked one); the walk is 1 m.
  const double held_m = TranslationDistance(held.map_from_body, truth);
  EXPECT_LT(held_m, 0.37);
  options.dead_reckoning_position_sigma = 0.0;  // dead_reckoning_sigma, 6: 0.73 m
  int refused_wide = 0;
  const FrameResult wide = TrackWalk(sequence, frames, options, &refused_wide);
  EXPECT_LT(refused_wide, refused);
  EXPECT_GT(TranslationDistance(wide.map_from_body, truth), held_m + 0.2);
  EXPECT_LT(TranslationDistance(wide.map_from_body, truth), 0.8);
  TrackerOptions invalid;
  invalid.dead_reckoning_position_sigma = -1.0;
  std::string error;
  EXPECT_FALSE(invalid.IsValid(&error));
  EXPECT_NE(error.find("dead_reckoning_position_sigma"), std::string::npos) << error;
}

// Weak frames' solves can carry the tracker's pose farther than the VIO drift since the last
// tracked frame (hard V2_03 seed 2: a registration 7 cm from the truth refused as 0.63 m from the
// tracker's pose). Here the window's poses are moved 15 cm (pairs dropped) right after a tracked
// frame: the registration finds the true pose, 14 cm from the tracker's where 0.12 m are
// plausible. With recovery.dead_reckoning_anchor (the default) it is also measured from the VIO
// dead reckoning from the last tracked frame (the true pose here) and accepted; without it and
// without the solid anchor (RecoveryOptions::solid_anchor_run), refused.
TEST(RobustTracker, ARegistrationNearTheVioDeadReckoningIsPlausible) {
  const Sequence sequence(30);
  const auto first_attempt = [&](const TrackerOptions& options) {
    Tracker tracker = sequence.Start(sequence.groundtruth.poses[0].pose, options);
    for (int k = 1; k < 10; ++k) {
      EXPECT_EQ(tracker.Track(sequence.frames[k]).trace.confidence, Confidence::kTracked) << k;
    }
    TrackerState state = tracker.SaveState();
    for (WindowFrame& f : state.window) {
      f.map_from_body.translation += Eigen::Vector3d(0.10, -0.09, 0.06);  // 15 cm
      f.matches.clear();
    }
    tracker.RestoreState(state);
    for (int k = 10; k < 30; ++k) {
      FrameResult result = tracker.Track(sequence.frames[k]);
      if (result.trace.recovery.attempted) return result;
    }
    ADD_FAILURE() << "no recovery attempt";
    return FrameResult();
  };
  TrackerOptions options;
  options.matcher.max_distance_px = 6.0;  // the tracker alone does not capture 15 cm
  options.jump_floor_m = 0.01;
  // The registration's plausibility alone: window hypotheses (see below) would move the window
  // back, onto the registered pose too.
  options.recovery.window_hypotheses = 0;
  options.recovery.window_lateral_hypotheses = 0;
  options.recovery.window_diagonal_hypotheses = 0;
  options.recovery.window_registration = false;
  const FrameResult anchored = first_attempt(options);
  const RecoveryAttempt& a = anchored.trace.recovery;
  EXPECT_LT(a.max_jump_m, 0.13);
  EXPECT_GT(a.jump_m, a.max_jump_m) << "the registration is implausible from the tracker's pose";
  ASSERT_GE(a.dead_reckoning_jump_m, 0.0);
  EXPECT_LT(a.dead_reckoning_jump_m, 0.02);
  EXPECT_TRUE(a.accepted) << a.detail;
  EXPECT_EQ(anchored.trace.confidence, Confidence::kTracked);
  options.recovery.dead_reckoning_anchor = false;
  // The solid anchor is one more (here the start: 9 tracked frames make no run of
  // solid_anchor_run), true as well.
  const FrameResult solid = first_attempt(options);
  EXPECT_TRUE(solid.trace.recovery.accepted) << solid.trace.recovery.detail;
  ASSERT_GE(solid.trace.recovery.solid_anchor_jump_m, 0.0);
  EXPECT_LT(solid.trace.recovery.solid_anchor_jump_m, 0.02);
  options.recovery.solid_anchor_run = 0;
  const FrameResult refused = first_attempt(options);
  EXPECT_FALSE(refused.trace.recovery.accepted);
  EXPECT_LT(refused.trace.recovery.dead_reckoning_jump_m, 0.0);
  EXPECT_NE(refused.trace.recovery.detail.find("m from the tracker's"), std::string::npos)
      << refused.trace.recovery.detail;
}

// Gates the tracker alone does not capture a moved window with (6 px), no window hypotheses
// (they would move the window back, onto the registered pose too): the registrations alone.
TrackerOptions RegistrationsOnly() {
  TrackerOptions options;
  options.matcher.max_distance_px = 6.0;
  options.recovery.window_hypotheses = 0;
  options.recovery.window_lateral_hypotheses = 0;
  options.recovery.window_diagonal_hypotheses = 0;
  options.recovery.window_registration = false;
  return options;
}

// The window's poses moved by `moved` (Perturb), their pairs dropped.
void MoveWindow(const Vector6d& moved, TrackerState* state) {
  for (WindowFrame& f : state->window) {
    f.map_from_body = Perturb(f.map_from_body, moved);
    f.matches.clear();
  }
}

// Tracks frames 1 .. tracked - 1 (each must be tracked), lets `edit` change the saved state (a
// false lock the tracker did not see), restores it and tracks on: the first frame with a recovery
// attempt, with its index (0 and a failure when there is none).
template <typename Edit>
std::pair<int, FrameResult> FirstAttemptAfter(const Sequence& sequence,
                                              const TrackerOptions& options, int tracked,
                                              Edit&& edit) {
  Tracker tracker = sequence.Start(sequence.groundtruth.poses[0].pose, options);
  for (int k = 1; k < tracked; ++k) {
    EXPECT_EQ(tracker.Track(sequence.frames[k]).trace.confidence, Confidence::kTracked) << k;
  }
  TrackerState state = tracker.SaveState();
  edit(&state);
  tracker.RestoreState(state);
  for (int k = tracked; k < static_cast<int>(sequence.frames.size()); ++k) {
    FrameResult result = tracker.Track(sequence.frames[k]);
    if (result.trace.recovery.attempted) return {k, result};
  }
  ADD_FAILURE() << "no recovery attempt";
  return {0, FrameResult()};
}

// A tracker carried far off in a lost stretch lies outside the registration's basin, where the
// VIO dead reckoning since the last tracked frame may not (hard V2_01 seed 33). Here the window's
// poses are moved 0.5 m and turned 25 degrees about the map's z (pairs dropped) right after a
// tracked frame, the last tracked pose (and with it the dead reckoning) left true: the registration
// from the tracker's pose does not reach the truth and the attempt is refused; with
// recovery.dead_reckoning_start (the default) the frame is registered once more from the dead
// reckoning, that one verifies and is accepted.
TEST(RobustTracker, ASecondRegistrationStartsAtTheDeadReckoning) {
  const Sequence sequence(30);
  // (The synthetic room's basin is wide and not monotonic: from 0.5 m / 8 deg or 1 m / 20 deg the
  // first registration converges; 0.3-0.6 m at 20-30 deg it does not.)
  constexpr double kShiftM = 0.5, kTurnDeg = 25.0;
  const auto first_attempt = [&](const TrackerOptions& options) {
    return FirstAttemptAfter(sequence, options, 10, [&](TrackerState* state) {
      MoveWindow((Vector6d() << 0, 0, kTurnDeg * M_PI / 180.0, kShiftM, 0, 0).finished(), state);
    });
  };
  TrackerOptions options = RegistrationsOnly();
  const auto [k, second] = first_attempt(options);
  const RecoveryAttempt& a = second.trace.recovery;
  const Rigid3d& truth = sequence.groundtruth.poses[k].pose;
  EXPECT_EQ(a.starts, 2);
  // Both starts registered on the one distance field the attempt built (part of its time).
  EXPECT_GT(a.field_ms, 0.0);
  EXPECT_LT(a.field_ms, a.ms);
  EXPECT_TRUE(a.from_dead_reckoning);
  EXPECT_TRUE(a.accepted) << a.detail;
  EXPECT_LT(TranslationDistance(second.map_from_body, truth), 0.02);
  EXPECT_LT(RotationDistanceDeg(second.map_from_body, truth), 0.3);
  options.recovery.dead_reckoning_start = false;
  const auto [k_once, once] = first_attempt(options);
  EXPECT_EQ(k_once, k);
  EXPECT_EQ(once.trace.recovery.starts, 1);
  EXPECT_FALSE(once.trace.recovery.from_dead_reckoning);
  EXPECT_FALSE(once.trace.recovery.accepted);
  EXPECT_GT(TranslationDistance(once.map_from_body, truth), 0.3);
}

// The third start (RecoveryOptions::solid_anchor_run): after 14 tracked frames the window, the
// last tracked pose and with it the dead reckoning are moved 0.5 m and turned 25 degrees (a false
// lock that looked tracked), the solid anchor left at frame 8's true pose: neither the tracker's
// pose nor the dead reckoning reaches the truth, the dead reckoning from the solid anchor does,
// and only that anchor's limits make the registered pose plausible.
TEST(RobustTracker, AThirdRegistrationStartsAtTheSolidAnchor) {
  const Sequence sequence(30);
  const auto first_attempt = [&](const TrackerOptions& options) {
    return FirstAttemptAfter(sequence, options, 15, [&](TrackerState* state) {
      if (options.recovery.solid_anchor_run > 0) {  // a run of 14 tracked frames: the last one
        EXPECT_EQ(state->solid_anchor.time_s, state->last_tracked.time_s);
      }
      const Vector6d moved = (Vector6d() << 0, 0, 25.0 * M_PI / 180.0, 0.5, 0, 0).finished();
      MoveWindow(moved, state);
      state->last_tracked.map_from_body = Perturb(state->last_tracked.map_from_body, moved);
      state->solid_anchor.Set(sequence.frames[8].time_s, sequence.groundtruth.poses[8].pose,
                              sequence.frames[8].prior_map_from_body);
    });
  };
  TrackerOptions options = RegistrationsOnly();
  const auto [k, third] = first_attempt(options);
  const RecoveryAttempt& a = third.trace.recovery;
  const Rigid3d& truth = sequence.groundtruth.poses[k].pose;
  EXPECT_GE(a.starts, 2);
  EXPECT_TRUE(a.from_solid_anchor);
  EXPECT_FALSE(a.from_dead_reckoning);
  EXPECT_TRUE(a.accepted) << a.detail;
  EXPECT_LT(TranslationDistance(third.map_from_body, truth), 0.02);
  EXPECT_LT(RotationDistanceDeg(third.map_from_body, truth), 0.3);
  EXPECT_NEAR(a.solid_anchor_age_s, sequence.frames[k].time_s - sequence.frames[8].time_s, 1e-9);
  EXPECT_LT(a.solid_anchor_jump_m, a.solid_anchor_max_jump_m);
  EXPECT_GT(a.jump_m, a.max_jump_m);                 // far from the tracker's pose
  EXPECT_GT(a.dead_reckoning_jump_m, a.max_jump_m);  // and from the dead reckoning
  options.recovery.solid_anchor_run = 0;
  const auto [k_off, off] = first_attempt(options);
  EXPECT_EQ(k_off, k);
  EXPECT_FALSE(off.trace.recovery.from_solid_anchor);
  EXPECT_EQ(off.trace.recovery.solid_anchor_jump_m, -1.0);
  EXPECT_FALSE(off.trace.recovery.accepted);
  EXPECT_GT(TranslationDistance(off.map_from_body, truth), 0.3);
}

// The position search (RecoveryOptions::position_search_radius_m): a fast-drifting VIO (2
// m/sqrt(s), so the limits allow a metre) and, after 9 tracked frames, the window, the last
// tracked pose and with it the dead reckoning all moved 0.8 m (pairs dropped; no older solid
// anchor): every start lies outside the registration's basin and the attempt is refused; with
// the search the frame is registered from a position near the truth and accepted.
TEST(RobustTracker, APositionSearchFindsTheTruthOutsideTheBasin) {
  const Sequence sequence(30);
  const Vector6d moved = (Vector6d() << 0, 0, 0, 0.6, -0.5, 0.1).finished();
  const auto first_attempt = [&](const TrackerOptions& options) {
    return FirstAttemptAfter(sequence, options, 10, [&](TrackerState* state) {
      MoveWindow(moved, state);
      state->last_tracked.map_from_body = Perturb(state->last_tracked.map_from_body, moved);
      state->solid_anchor = state->last_tracked;
    });
  };
  TrackerOptions options = RegistrationsOnly();
  options.vio.translation_m_sqrt_s = 2.0;
  options.recovery.position_search_radius_m = 0.0;
  const auto [k, off] = first_attempt(options);
  const Rigid3d& truth = sequence.groundtruth.poses[k].pose;
  EXPECT_FALSE(off.trace.recovery.accepted);
  EXPECT_EQ(off.trace.recovery.position_search_radius_m, 0.0);
  EXPECT_GT(TranslationDistance(off.map_from_body, truth), 0.3);
  options.recovery.position_search_radius_m = 1.0;
  const auto [k_on, on] = first_attempt(options);
  const RecoveryAttempt& a = on.trace.recovery;
  EXPECT_EQ(k_on, k);
  EXPECT_GT(a.max_jump_m, 0.8);  // the search's radius: the smaller of 1 m and this limit
  EXPECT_NEAR(a.position_search_radius_m, std::min(1.0, a.max_jump_m), 1e-9);
  EXPECT_TRUE(a.from_position_search);
  EXPECT_GT(a.starts, 1);
  EXPECT_TRUE(a.accepted) << a.detail;
  EXPECT_LT(TranslationDistance(on.map_from_body, truth), 0.02);
  EXPECT_LT(RotationDistanceDeg(on.map_from_body, truth), 0.3);
  // Within the registration's basin the search does not run: limits below position_search_min_m.
  options.vio.translation_m_sqrt_s = 0.1;
  options.recovery.position_search_min_m = 10.0;
  EXPECT_EQ(first_attempt(options).second.trace.recovery.position_search_radius_m, 0.0);
}

// The recovery's rotation limit: from frame 10 on, the lines are seen from poses turned 2 degrees
// from what the VIO says (with tight gates the tracker matches none of them: the frames go weak).
// The registration follows the lines: turned 2 degrees from both the tracker's pose and the dead
// reckoning, more than the 1 degree plausible: refused. With the translation limit only
// (recovery.check_rotation false) or none (recovery.max_jump_sigma 0) it is accepted.
TEST(RobustTracker, ARegistrationTurnedMoreThanTheVioAllowsIsRefused) {
  const Sequence sequence(30);
  Trajectory turned = sequence.groundtruth;
  for (size_t k = 10; k < turned.poses.size(); ++k) {
    Rigid3d& pose = turned.poses[k].pose;
    pose.rotation = pose.rotation * QuaternionFromAxisAngle({0, 0, 2 * kDegToRad});
  }
  SyntheticSequenceOptions scene;
  scene.noise_px = 0.5;
  const std::vector<FrameInput> seen =
      MakeSyntheticFrames(sequence.map, sequence.camera, sequence.body_from_cam, turned, scene);
  std::vector<FrameInput> frames = sequence.frames;
  for (size_t k = 10; k < frames.size(); ++k) frames[k].lines = seen[k].lines;
  const auto first_attempt = [&](const TrackerOptions& options) {
    Tracker tracker = sequence.Start(sequence.groundtruth.poses[0].pose, options);
    for (size_t k = 1; k < frames.size(); ++k) {
      FrameResult result = tracker.Track(frames[k]);
      if (result.trace.recovery.attempted) return result;
    }
    ADD_FAILURE() << "no recovery attempt";
    return FrameResult();
  };
  TrackerOptions options;
  options.matcher.max_distance_px = 6.0;  // the turned lines (~16 px off) do not match: weak
  const FrameResult guarded = first_attempt(options);
  const RecoveryAttempt& a = guarded.trace.recovery;
  EXPECT_NEAR(a.max_jump_deg, 1.0, 0.1);
  EXPECT_GT(a.jump_deg, 1.5);
  EXPECT_GT(a.dead_reckoning_jump_deg, 1.5);
  EXPECT_FALSE(a.accepted);
  EXPECT_NE(a.detail.find("turned"), std::string::npos) << a.detail;
  options.recovery.check_rotation = false;  // the translation limit alone lets it through
  const FrameResult translation_only = first_attempt(options);
  EXPECT_TRUE(translation_only.trace.recovery.accepted) << translation_only.trace.recovery.detail;
  EXPECT_EQ(translation_only.trace.recovery.max_jump_deg, 0.0);
  options.recovery.check_rotation = true;
  options.recovery.max_jump_sigma = 0.0;
  const FrameResult unlimited = first_attempt(options);
  EXPECT_TRUE(unlimited.trace.recovery.accepted) << unlimited.trace.recovery.detail;
  EXPECT_GT(unlimited.trace.recovery.jump_deg, 1.5);
}

// A window slid along the camera's optical axis (a slow false lock moves the whole window
// along the depth, hard V2_01): the window's poses, the last tracked pose and with it the dead
// reckoning are moved 30 cm back, beyond the tight gates (d0 3 px) and beyond what the
// plausibility limits allow a registration. Window hypotheses move the whole window along the
// axis, re-match every frame and solve it: the shift back fits far more pairs, is accepted and
// the window is kept (moved, re-matched), not restarted. Without them the attempt is refused.
TEST(RobustTracker, WindowHypothesesMoveASlidWindowBack) {
  const Sequence sequence(30);
  // The window slid by `slide_cam` in the newest window frame's camera frame (30 cm back along
  // the optical axis by default).
  // earned false: as if the track had not yet run solid_anchor_run tracked frames in a row.
  const auto first_attempt = [&](const TrackerOptions& options, int* window_frames,
                                 const Eigen::Vector3d& slide_cam = Eigen::Vector3d(0, 0, -0.3),
                                 bool earned = true) {
    Tracker tracker = sequence.Start(sequence.groundtruth.poses[0].pose, options);
    for (int k = 1; k < 12; ++k) {
      EXPECT_EQ(tracker.Track(sequence.frames[k]).trace.confidence, Confidence::kTracked) << k;
    }
    TrackerState state = tracker.SaveState();
    const Rigid3d newest = state.window.back().map_from_body * sequence.body_from_cam;
    const Eigen::Vector3d slide = newest.RotationMatrix() * slide_cam;
    for (WindowFrame& f : state.window) f.map_from_body.translation += slide;
    state.last_tracked.map_from_body.translation += slide;
    EXPECT_TRUE(state.solid_anchor_earned);
    state.solid_anchor_earned = earned;
    tracker.RestoreState(state);
    for (int k = 12; k < 30; ++k) {
      FrameResult result = tracker.Track(sequence.frames[k]);
      if (result.trace.recovery.attempted) {
        *window_frames = static_cast<int>(tracker.SaveState().window.size());
        return std::make_pair(k, result);
      }
    }
    ADD_FAILURE() << "no recovery attempt";
    return std::make_pair(-1, FrameResult());
  };
  TrackerOptions options;
  // With tight gates (d0 3 px) neither the tracker nor the unmoved window re-matched captures
  // 30 cm; nor may the registration (which finds the true pose) jump that far.
  options.matcher.max_distance_px = 3.0;
  options.jump_floor_m = 0.01;
  ASSERT_EQ(options.recovery.window_hypotheses, 4);  // the default
  options.recovery.window_registration = false;      // the shifts alone first
  int window_frames = 0;
  const auto [k, moved] = first_attempt(options, &window_frames);
  ASSERT_GE(k, 0);
  const RecoveryAttempt& a = moved.trace.recovery;
  EXPECT_TRUE(a.accepted) << a.detail;
  EXPECT_TRUE(a.window_accepted);
  EXPECT_GE(a.window_shift_cam.z(), 0.2);  // forward again, along the optical axis
  EXPECT_LE(a.window_shift_cam.z(), 0.4);
  EXPECT_EQ(a.window_shift_cam.x(), 0.0);
  EXPECT_EQ(a.window_shift_cam.y(), 0.0);
  EXPECT_GT(a.window_score, 3 * a.window_base_score);
  EXPECT_NE(a.detail.find("window moved (+0.00, +0.00, +0."), std::string::npos) << a.detail;
  EXPECT_LT(TranslationDistance(moved.map_from_body, sequence.groundtruth.poses[k].pose), 0.01);
  EXPECT_EQ(window_frames, options.window_size) << "the window is kept, not restarted";
  EXPECT_FALSE(a.window_registered);
  // Slid 20 cm sideways (the camera's -x): the lateral hypotheses move it back along +x.
  {
    TrackerOptions lateral = options;
    lateral.recovery.window_hypotheses = 0;
    lateral.recovery.window_diagonal_hypotheses = 0;
    ASSERT_EQ(lateral.recovery.window_lateral_hypotheses, 2);  // the default
    const auto [kl, side] = first_attempt(lateral, &window_frames, Eigen::Vector3d(-0.2, 0, 0));
    ASSERT_GE(kl, 0);
    const RecoveryAttempt& l = side.trace.recovery;
    EXPECT_TRUE(l.window_accepted) << l.detail;
    EXPECT_NEAR(l.window_shift_cam.x(), 0.2, 1e-9);
    EXPECT_EQ(l.window_shift_cam.z(), 0.0);
    EXPECT_NE(l.detail.find("(+0.20, +0.00, +0.00) m"), std::string::npos) << l.detail;
    EXPECT_LT(TranslationDistance(side.map_from_body, sequence.groundtruth.poses[kl].pose), 0.01);
    lateral.recovery.window_lateral_hypotheses = 0;
    const auto [kn, stays] = first_attempt(lateral, &window_frames, Eigen::Vector3d(-0.2, 0, 0));
    ASSERT_GE(kn, 0);
    EXPECT_FALSE(stays.trace.recovery.window_accepted) << stays.trace.recovery.detail;
  }
  // Slid 20 cm down the camera's y and 20 cm back along the optical axis together: the diagonal
  // hypotheses move it back along both.
  {
    TrackerOptions diagonal = options;
    ASSERT_EQ(diagonal.recovery.window_diagonal_hypotheses, 2);  // the default
    const Eigen::Vector3d slide(0, -0.2, -0.2);
    const auto [kd, both] = first_attempt(diagonal, &window_frames, slide);
    ASSERT_GE(kd, 0);
    const RecoveryAttempt& d = both.trace.recovery;
    EXPECT_TRUE(d.window_accepted) << d.detail;
    EXPECT_LT((d.window_shift_cam + slide).norm(), 1e-9) << d.detail;
    EXPECT_LT(TranslationDistance(both.map_from_body, sequence.groundtruth.poses[kd].pose), 0.01);
    diagonal.recovery.window_diagonal_hypotheses = 0;
    const auto [kn, single] = first_attempt(diagonal, &window_frames, slide);
    ASSERT_GE(kn, 0);
    EXPECT_GT((single.trace.recovery.window_shift_cam + slide).norm(), 0.1)
        << single.trace.recovery.detail;
  }
  // The registered pose as the one hypothesis: the window moved onto it is judged on its frames.
  options.recovery.window_hypotheses = 0;
  options.recovery.window_lateral_hypotheses = 0;
  options.recovery.window_diagonal_hypotheses = 0;
  options.recovery.window_registration = true;
  const auto [kr, onto] = first_attempt(options, &window_frames);
  EXPECT_EQ(kr, k);
  const RecoveryAttempt& r = onto.trace.recovery;
  EXPECT_TRUE(r.accepted) << r.detail;
  EXPECT_TRUE(r.window_registered);
  EXPECT_EQ(r.window_shift_cam.norm(), 0.0);
  EXPECT_GT(r.window_score, 3 * r.window_base_score);
  EXPECT_NE(r.detail.find("to the registered pose"), std::string::npos) << r.detail;
  EXPECT_LT(TranslationDistance(onto.map_from_body, sequence.groundtruth.poses[k].pose), 0.01);
  EXPECT_EQ(window_frames, options.window_size);
  // A registered pose turned farther than window_registration_max_deg from every anchor (the
  // tracker's pose, the dead reckonings) is no window hypothesis (a tracker lost for a while is
  // off by a few degrees, not by 7-17). The limit is measured to the nearest anchor, and the
  // attempt records that turn and the limit it was held to (the accepted one above: 2.5 once the
  // track has earned its solid anchor).
  const double nearest_deg = r.window_registration_turn_deg;
  ASSERT_GT(nearest_deg, 0.0);
  EXPECT_EQ(r.window_registration_limit_deg, 2.5);
  options.recovery.window_registration_max_deg = 0.99 * nearest_deg;
  const auto [kt, turned] = first_attempt(options, &window_frames);
  EXPECT_EQ(kt, k);
  EXPECT_FALSE(turned.trace.recovery.accepted) << turned.trace.recovery.detail;
  EXPECT_FALSE(turned.trace.recovery.window_tried);
  EXPECT_EQ(turned.trace.recovery.window_registration_turn_deg, nearest_deg);
  EXPECT_LE(nearest_deg, turned.trace.recovery.jump_deg);  // never farther than the tracker's
  options.recovery.window_registration_max_deg = 1.01 * nearest_deg;  // just above: tried
  const auto [kj, just] = first_attempt(options, &window_frames);
  EXPECT_EQ(kj, k);
  EXPECT_TRUE(just.trace.recovery.window_registered) << just.trace.recovery.detail;
  // Before the track has earned a solid anchor (solid_anchor_run tracked frames in a row) every
  // anchor is the start and window_registration_start_max_deg is the limit.
  options.recovery.window_registration_max_deg = 0.99 * nearest_deg;
  const Eigen::Vector3d back(0, 0, -0.3);
  const auto [ks, start_limit] = first_attempt(options, &window_frames, back, false);
  EXPECT_EQ(ks, k);
  EXPECT_TRUE(start_limit.trace.recovery.window_registered) << start_limit.trace.recovery.detail;
  options.recovery.window_registration_start_max_deg = 0.99 * nearest_deg;
  const auto [kn, none] = first_attempt(options, &window_frames, back, false);
  EXPECT_EQ(kn, k);
  EXPECT_FALSE(none.trace.recovery.window_tried) << none.trace.recovery.detail;
  options.recovery.window_registration_max_deg = 2.5;
  options.recovery.window_registration_start_max_deg = 5.0;
  options.recovery.window_registration = false;
  const auto [k0, refused] = first_attempt(options, &window_frames);
  EXPECT_EQ(k0, k);
  EXPECT_FALSE(refused.trace.recovery.accepted) << refused.trace.recovery.detail;
  EXPECT_FALSE(refused.trace.recovery.window_tried);
  EXPECT_EQ(refused.trace.recovery.window_shift_cam.norm(), 0.0);
  EXPECT_GT(TranslationDistance(refused.map_from_body, sequence.groundtruth.poses[k].pose), 0.2);
}

// A hypothesis tried deep in a non-tracked run is judged on its evidence: with every frame weak
// (no spread is enough) and lost after one of them, the window moved back is still accepted
// (it was refused as "lost" by the run's length before the tenth pass).
TEST(RobustTracker, WindowHypothesesAreJudgedOnEvidenceNotOnTheRunLength) {
  const Sequence sequence(30);
  TrackerOptions options;
  options.matcher.max_distance_px = 3.0;
  options.jump_floor_m = 0.01;
  options.recovery.window_registration = false;
  options.confidence.min_direction_spread = 0.99;  // never tracked: weak at best
  options.confidence.lost_after_weak_frames = 1;   // so every frame is lost by the run
  options.recovery.after_weak_frames = 1;
  options.recovery.min_interval_frames = options.recovery.max_interval_frames = 1;  // every frame
  Tracker tracker = sequence.Start(sequence.groundtruth.poses[0].pose, options);
  for (int k = 1; k < 12; ++k) {
    const FrameResult r = tracker.Track(sequence.frames[k]);
    EXPECT_EQ(r.trace.confidence, Confidence::kLost) << k;
    EXPECT_FALSE(r.trace.evidence.contradicted) << k << ": the evidence itself fits";
  }
  TrackerState state = tracker.SaveState();
  ASSERT_EQ(static_cast<int>(state.window.size()), options.window_size);
  const Rigid3d newest = state.window.back().map_from_body * sequence.body_from_cam;
  const Eigen::Vector3d slide = -0.3 * newest.RotationMatrix().col(2);
  for (WindowFrame& f : state.window) f.map_from_body.translation += slide;
  state.last_tracked.map_from_body.translation += slide;
  tracker.RestoreState(state);
  bool moved = false;
  for (int k = 12; k < 30 && !moved; ++k) {
    const FrameResult r = tracker.Track(sequence.frames[k]);
    if (!r.trace.recovery.window_accepted) continue;
    moved = true;
    EXPECT_EQ(r.trace.confidence, Confidence::kLost) << "still by the run's length";
    EXPECT_LT(TranslationDistance(r.map_from_body, sequence.groundtruth.poses[k].pose), 0.01);
  }
  EXPECT_TRUE(moved) << "no window hypothesis accepted";
}

TEST(SimulationProfiles, StressDriftsMoreAndDefaultKeepsItsDraws) {
  SimulationOptions defaults;
  SimulationOptions same = defaults;
  ApplySimulationProfile(SimulationProfile::kDefault, &same);
  EXPECT_EQ(same.translation_walk_m_sqrt_s, defaults.translation_walk_m_sqrt_s);
  EXPECT_EQ(same.velocity_error_m_s, 0.0);
  SimulationOptions stress = defaults, hard = defaults;
  ApplySimulationProfile(SimulationProfile::kStress, &stress);
  ApplySimulationProfile(SimulationProfile::kHard, &hard);
  EXPECT_GT(stress.velocity_error_m_s, 0.0);
  EXPECT_EQ(hard.clutter_ratio, 3.0);
  const Trajectory truth = MakeSyntheticTrajectory(400, Eigen::Vector3d(0, 0, 1.5), 1.0);
  const auto final_error = [&](const SimulationOptions& o) {
    return TranslationDistance(SimulatePrior(truth, o).poses.back().pose, truth.poses.back().pose);
  };
  EXPECT_GT(final_error(stress), final_error(defaults));
  SimulationProfile parsed;
  EXPECT_TRUE(ParseSimulationProfile("hard", &parsed));
  EXPECT_EQ(parsed, SimulationProfile::kHard);
  EXPECT_FALSE(ParseSimulationProfile("extreme", &parsed));
}

}  // namespace
}  // namespace lineloc::core
