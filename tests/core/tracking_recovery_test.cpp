// The joint window's banded solve, its motion prior, and the recovery's rate limit (issue 11).
#include "lineloc/core/tracking/synthetic_scene.h"
#include "lineloc/core/tracking/tracker.h"
#include "lineloc/core/tracking/window_optimizer.h"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace lineloc::core {
namespace {

// H = J^T J + I for a random J whose rows each reach `reach` consecutive frames (6 columns each)
// of a window of 11 frames, and a random right-hand side: a symmetric positive definite matrix
// with 6x6 blocks up to reach - 1 off the diagonal (2: the VIO chain; 3: with the motion prior).
struct BandedSystem {
  Eigen::MatrixXd h;
  Eigen::VectorXd b;
};
BandedSystem RandomBandedSystem(int reach, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  const int frames = 11, n = 6 * frames, width = 6 * reach;
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(reach * n, n);
  for (int r = 0; r < reach * n; ++r) {
    const int f = std::min(frames - reach, r / width);
    for (int c = 6 * f; c < 6 * f + width; ++c) j(r, c) = normal(random);
  }
  BandedSystem s{j.transpose() * j + Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd(n)};
  for (int k = 0; k < n; ++k) s.b[k] = normal(random);
  return s;
}

// A random symmetric positive definite matrix with 6x6 blocks on the diagonal and next to it
// (the window's chain of VIO factors): the block solve must give the dense solution.
TEST(WindowSolver, BlockTridiagonalSolveMatchesDense) {
  const auto [h, b] = RandomBandedSystem(2, 7);
  const int n = static_cast<int>(h.rows());
  ASSERT_TRUE(h.block(0, 12, 6, n - 12).isZero());  // block tridiagonal
  Eigen::VectorXd x;
  ASSERT_TRUE(SolveBanded(h, b, 11, &x));
  const Eigen::VectorXd dense = h.ldlt().solve(b);
  EXPECT_LT((x - dense).norm(), 1e-9 * dense.norm());
  EXPECT_LT((h * x - b).norm(), 1e-9 * b.norm());
  // Not positive definite: refused (the caller then solves densely).
  Eigen::MatrixXd indefinite = h;
  indefinite.block<6, 6>(30, 30) = -Eigen::Matrix<double, 6, 6>::Identity();
  EXPECT_FALSE(SolveBanded(indefinite, b, 11, &x));
}

// The motion prior ties frames two apart: a Hessian with 6x6 blocks up to two off the diagonal
// (half bandwidth 17) must give the dense solution; with the band taken one block narrower the
// solve no longer matches (so the bandwidth is really used).
TEST(WindowSolver, BandedSolveOfTheMotionPriorsBandMatchesDense) {
  const auto [h, b] = RandomBandedSystem(3, 11);
  const int n = static_cast<int>(h.rows());
  ASSERT_TRUE(h.block(0, 18, 6, n - 18).isZero());
  ASSERT_FALSE(h.block(0, 12, 6, 6).isZero());
  Eigen::VectorXd x;
  ASSERT_TRUE(SolveBanded(h, b, 17, &x));
  const Eigen::VectorXd dense = h.ldlt().solve(b);
  EXPECT_LT((x - dense).norm(), 1e-9 * dense.norm());
  Eigen::VectorXd narrow;
  if (SolveBanded(h, b, 11, &narrow)) EXPECT_GT((narrow - dense).norm(), 1e-3 * dense.norm());
}

// The camera's line through the projections of a map segment: an exact observation.
PoseObservation ObserveSegment(const Camera& camera, const Rigid3d& cam_from_map,
                               const Segment3d& segment) {
  const Eigen::Vector2d a = camera.UndistortedPixelFromCam(cam_from_map * segment.p1);
  const Eigen::Vector2d b = camera.UndistortedPixelFromCam(cam_from_map * segment.p2);
  Eigen::Vector3d line =
      Eigen::Vector3d(a.x(), a.y(), 1.0).cross(Eigen::Vector3d(b.x(), b.y(), 1.0));
  line /= line.head<2>().norm();
  return {0, line, segment.p1, segment.p2};
}

// Three frames 0.05 s apart moving at a constant 1 m/s: frames 1 and 2 fixed by exact pairs,
// frame 0 with no pairs and a loose VIO factor that puts it 19 cm off. The motion prior must put
// frame 0 where the velocity of frames 1 and 2 leads (within 1 mm; the residual is zero there);
// without the prior it follows the VIO.
TEST(WindowSolver, TheMotionPriorExtrapolatesTheVelocity) {
  const LineMap map = MakeSyntheticRoomMap(5);
  const Camera camera = MakeSyntheticCamera();
  const Rigid3d body_from_cam = MakeSyntheticBodyFromCam();
  const Rigid3d cam_from_body = body_from_cam.Inverse();
  const Trajectory truth = MakeSyntheticTrajectory(3, Eigen::Vector3d(0, 0, 1.5), 0.6, 100.0);
  std::vector<Rigid3d> map_from_body;
  const Eigen::Vector3d velocity(1.0, 0.0, 0.0);
  for (int f = 0; f < 3; ++f) {  // f = 0 newest
    Rigid3d pose = truth.poses[0].pose;
    pose.translation += velocity * (0.05 * (2 - f));
    map_from_body.push_back(pose);
  }
  WindowProblem problem;
  for (int f = 0; f < 3; ++f) {
    PoseProblem frame;
    frame.SetIntrinsics(camera);
    frame.cam_from_current_body.assign(1, cam_from_body);
    const Rigid3d cam_from_map = cam_from_body * map_from_body[f].Inverse();
    for (const Segment3d& segment : map.segments) {
      if (f == 0) break;
      const Eigen::Vector3d c1 = cam_from_map * segment.p1, c2 = cam_from_map * segment.p2;
      if (c1.z() < 0.5 || c2.z() < 0.5) continue;
      frame.observations.push_back(ObserveSegment(camera, cam_from_map, segment));
    }
    if (f > 0) ASSERT_GE(frame.observations.size(), 20u) << f;
    problem.frames.push_back(frame);
  }
  std::vector<Rigid3d> start = map_from_body;
  start[0].translation += Eigen::Vector3d(0.1, -0.15, 0.05);
  problem.motions.push_back(
      {1, 0, map_from_body[1].Inverse() * start[0], Eigen::Matrix<double, 6, 1>::Constant(1.0)});
  problem.motions.push_back({2, 1, map_from_body[2].Inverse() * map_from_body[1],
                             Eigen::Matrix<double, 6, 1>::Constant(1.0)});
  EXPECT_LT(SmoothnessResidual({0, 1, 2, 0.05, 0.05, 1.0},
                               {map_from_body[0].Inverse(), map_from_body[1].Inverse(),
                                map_from_body[2].Inverse()})
                .norm(),
            1e-9);
  PoseOptimizerOptions options;
  options.max_iterations = 50;
  std::vector<Rigid3d> without = start;
  ASSERT_TRUE(OptimizeWindow(problem, options, &without).IsSolutionUsable());
  EXPECT_GT((without[0].translation - map_from_body[0].translation).norm(), 0.1);
  problem.smoothness.push_back({0, 1, 2, 0.05, 0.05, 0.7 * 0.05});
  std::vector<Rigid3d> with = start;
  ASSERT_TRUE(OptimizeWindow(problem, options, &with).IsSolutionUsable());
  EXPECT_LT((with[0].translation - map_from_body[0].translation).norm(), 1e-3);
  EXPECT_LT((with[1].translation - map_from_body[1].translation).norm(), 1e-3);
}

// The frames after the fifth have no lines: every recovery attempt is refused, and the interval
// between attempts doubles after each, from min_interval_frames up to max_interval_frames, instead
// of paying a registration every min_interval_frames for as long as the loss lasts.
TEST(RobustTracker, RecoveryBacksOffAfterRefusedAttempts) {
  const LineMap map = MakeSyntheticRoomMap(11);
  const Camera camera = MakeSyntheticCamera();
  const Rigid3d body_from_cam = MakeSyntheticBodyFromCam();
  const Trajectory truth = MakeSyntheticTrajectory(200, Eigen::Vector3d(0, 0, 1.5), 0.6, 100.0);
  SyntheticSequenceOptions scene;
  scene.noise_px = 0.5;
  std::vector<FrameInput> frames = MakeSyntheticFrames(map, camera, body_from_cam, truth, scene);
  for (size_t k = 6; k < frames.size(); ++k) frames[k].lines.clear();
  const auto attempts_at = [&](const TrackerOptions& options) {
    Tracker tracker(map, camera, body_from_cam, options);
    tracker.Initialize(frames[0].time_s, truth.poses[0].pose, frames[0].prior_map_from_body);
    std::vector<int> attempts;
    for (size_t k = 1; k < frames.size(); ++k) {
      const FrameResult result = tracker.Track(frames[k]);
      EXPECT_FALSE(result.trace.recovery.accepted) << k;
      if (result.trace.recovery.attempted) attempts.push_back(static_cast<int>(k));
    }
    return attempts;
  };
  TrackerOptions options;
  options.recovery.min_interval_frames = 10;
  options.recovery.max_interval_frames = 40;
  const std::vector<int> backoff = attempts_at(options);
  ASSERT_GE(backoff.size(), 4u);
  // An attempt follows once more than the interval has passed: 2 x 10 after the first refusal,
  // then the cap.
  EXPECT_EQ(backoff[1] - backoff[0], 21);
  for (size_t k = 2; k < backoff.size(); ++k) EXPECT_EQ(backoff[k] - backoff[k - 1], 41) << k;
  options.recovery.max_interval_frames = 10;  // no back-off: every 11 frames
  EXPECT_GT(attempts_at(options).size(), backoff.size() + 8);
}

}  // namespace
}  // namespace lineloc::core
