// The joint window's block-tridiagonal solve and the recovery's rate limit (issue 11).
#include "lineloc/core/tracking/synthetic_scene.h"
#include "lineloc/core/tracking/tracker.h"
#include "lineloc/core/tracking/window_optimizer.h"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace lineloc::core {
namespace {

// A random symmetric positive definite matrix with 6x6 blocks on the diagonal and next to it
// (the window's chain of VIO factors): the block solve must give the dense solution.
TEST(WindowSolver, BlockTridiagonalSolveMatchesDense) {
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  const int frames = 11, n = 6 * frames;
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(2 * n, n);  // H = J^T J + I, J banded
  for (int r = 0; r < 2 * n; ++r) {
    const int f = std::min(frames - 2, r / 12);
    for (int c = 6 * f; c < 6 * f + 12; ++c) j(r, c) = normal(random);
  }
  const Eigen::MatrixXd h = j.transpose() * j + Eigen::MatrixXd::Identity(n, n);
  ASSERT_TRUE(h.block(0, 12, 6, n - 12).isZero());  // block tridiagonal
  Eigen::VectorXd b(n);
  for (int k = 0; k < n; ++k) b[k] = normal(random);
  Eigen::VectorXd x;
  ASSERT_TRUE(SolveBlockTridiagonal(h, b, &x));
  const Eigen::VectorXd dense = h.ldlt().solve(b);
  EXPECT_LT((x - dense).norm(), 1e-9 * dense.norm());
  EXPECT_LT((h * x - b).norm(), 1e-9 * b.norm());
  // Not positive definite: refused (the caller then solves densely).
  Eigen::MatrixXd indefinite = h;
  indefinite.block<6, 6>(30, 30) = -Eigen::Matrix<double, 6, 6>::Identity();
  EXPECT_FALSE(SolveBlockTridiagonal(indefinite, b, &x));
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
