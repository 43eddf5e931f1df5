// The pose optimiser: analytic Jacobians, recovery of a perturbed pose, fast vs reference, and a
// window that constrains what a single degenerate frame cannot.
#include "lineloc/core/tracking/pose_optimizer.h"
#include "lineloc/core/tracking/synthetic_scene.h"
#include "lineloc/core/tracking/visibility.h"

#include <gtest/gtest.h>
#include <unsupported/Eigen/AutoDiff>  // after Eigen/Core, which the headers above include

#include <random>

namespace lineloc::core {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct Scene {
  LineMap map = MakeSyntheticRoomMap(7);
  Camera camera = MakeSyntheticCamera();
  Rigid3d body_from_cam = MakeSyntheticBodyFromCam();
  Rigid3d map_from_body{QuaternionFromAxisAngle({0.02, 0.05, 0.4}),
                        Eigen::Vector3d(0.4, -0.3, 1.5)};
};

// True correspondences of the lines seen from map_from_body, as problem frame `frame` whose camera
// is cam_from_current_body; `keep` selects map lines by their 3D direction.
void AddFrame(const Scene& scene, const Rigid3d& map_from_body_n, const Rigid3d& map_from_body_t,
              double noise_px, std::uint32_t seed, bool (*keep)(const Eigen::Vector3d&),
              PoseProblem* problem) {
  const Rigid3d cam_from_body = scene.body_from_cam.Inverse();
  const Rigid3d cam_from_map = cam_from_body * map_from_body_n.Inverse();
  std::vector<VisibleLine> visible;
  ComputeVisibleLines(scene.map, scene.camera, cam_from_map, {}, &visible);
  const int frame = static_cast<int>(problem->cam_from_current_body.size());
  problem->cam_from_current_body.push_back(cam_from_body * map_from_body_n.Inverse() *
                                           map_from_body_t);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, noise_px);
  for (const VisibleLine& line : visible) {
    if (line.state == VisibleLine::kCulled || line.projected.Length() < 20) continue;
    if (keep && !keep(line.clipped_in_map.Direction())) continue;
    Segment2d observed = line.projected;
    observed.p1 += Eigen::Vector2d(noise(rng), noise(rng));
    observed.p2 += Eigen::Vector2d(noise(rng), noise(rng));
    problem->observations.push_back(
        {frame, observed.Coefficients(), line.clipped_in_map.p1, line.clipped_in_map.p2});
  }
}

Rigid3d Perturbed(const Rigid3d& pose, double metres, double degrees) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const Eigen::Vector3d direction = Eigen::Vector3d(-0.6, 0.2, 0.77).normalized();
  return Rigid3d(QuaternionFromAxisAngle(axis * degrees * kDegToRad) * pose.rotation,
                 pose.translation + metres * direction);
}

TEST(PoseOptimizer, AnalyticJacobianMatchesNumeric) {
  const Scene scene;
  PoseProblem problem;
  problem.SetIntrinsics(scene.camera);
  AddFrame(scene, scene.map_from_body, scene.map_from_body, 0.5, 1, nullptr, &problem);
  // A window frame with a different camera, so A_n != cam_from_body is covered.
  AddFrame(scene, Perturbed(scene.map_from_body, 0.2, 8), scene.map_from_body, 0.5, 2, nullptr,
           &problem);
  ASSERT_GT(problem.observations.size(), 30u);
  const Rigid3d body_from_map = Perturbed(scene.map_from_body, 0.05, 2).Inverse();
  constexpr double kStep = 1e-6;
  double worst = 0.0;
  for (const PoseObservation& observation : problem.observations) {
    Eigen::Matrix<double, 2, 6> analytic;
    PoseResiduals(problem, observation, body_from_map, &analytic);
    Eigen::Matrix<double, 2, 6> numeric;
    for (int k = 0; k < 6; ++k) {
      Vector6d delta = Vector6d::Zero();
      delta[k] = kStep;
      const auto at = [&](const Vector6d& d) {
        const Rigid3d moved =
            Rigid3d(QuaternionFromAxisAngle(d.head<3>()), d.tail<3>()) * body_from_map;
        return PoseResiduals(problem, observation, moved);
      };
      numeric.col(k) = (at(delta) - at(-delta)) / (2 * kStep);
    }
    const double scale = std::max(1.0, analytic.cwiseAbs().maxCoeff());
    worst = std::max(worst, (analytic - numeric).cwiseAbs().maxCoeff() / scale);
  }
  EXPECT_LT(worst, 1e-6);
}

// The residual written again with forward-mode autodiff in the tangent xi = [d_theta, d_t] at 0:
// p_b = (I + [d_theta]x) (R P + t) + d_t is exact to first order, which is all a Jacobian at 0
// sees.
TEST(PoseOptimizer, AnalyticJacobianMatchesAutodiff) {
  using Jet = Eigen::AutoDiffScalar<Vector6d>;
  using Vector3j = Eigen::Matrix<Jet, 3, 1>;
  const Scene scene;
  PoseProblem problem;
  problem.SetIntrinsics(scene.camera);
  AddFrame(scene, scene.map_from_body, scene.map_from_body, 0.5, 4, nullptr, &problem);
  AddFrame(scene, Perturbed(scene.map_from_body, 0.3, 10), scene.map_from_body, 0.5, 5, nullptr,
           &problem);
  const Rigid3d body_from_map = Perturbed(scene.map_from_body, 0.08, 2.5).Inverse();
  Vector3j d_theta, d_t;
  for (int i = 0; i < 3; ++i) {
    d_theta[i] = Jet(0.0, 6, i);
    d_t[i] = Jet(0.0, 6, 3 + i);
  }
  double worst = 0.0;
  for (const PoseObservation& observation : problem.observations) {
    Eigen::Matrix<double, 2, 6> analytic;
    PoseResiduals(problem, observation, body_from_map, &analytic);
    const Rigid3d& cam_from_body = problem.cam_from_current_body[observation.frame];
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector3d p_b0 =
          body_from_map * (k == 0 ? observation.p1_in_map : observation.p2_in_map);
      const Vector3j p_b = p_b0.cast<Jet>() + d_theta.cross(p_b0.cast<Jet>()) + d_t;
      const Vector3j p =
          cam_from_body.RotationMatrix().cast<Jet>() * p_b + cam_from_body.translation.cast<Jet>();
      const Jet u = problem.fx * p.x() / p.z() + problem.cx;
      const Jet v = problem.fy * p.y() / p.z() + problem.cy;
      const Jet r = observation.line.x() * u + observation.line.y() * v + observation.line.z();
      const Vector6d autodiff = r.derivatives();
      const double scale = std::max(1.0, autodiff.cwiseAbs().maxCoeff());
      worst =
          std::max(worst, (analytic.row(k).transpose() - autodiff).cwiseAbs().maxCoeff() / scale);
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(PoseOptimizer, RecoversAPerturbedPoseWithNoiseFreeLines) {
  const Scene scene;
  PoseProblem problem;
  problem.SetIntrinsics(scene.camera);
  AddFrame(scene, scene.map_from_body, scene.map_from_body, 0.0, 1, nullptr, &problem);
  for (const SolverMode mode : {SolverMode::kFast, SolverMode::kReference}) {
    PoseOptimizerOptions options;
    options.mode = mode;
    Rigid3d map_from_body = Perturbed(scene.map_from_body, 0.10, 3.0);
    const PoseOptimizerSummary summary = OptimizePose(problem, options, &map_from_body);
    SCOPED_TRACE(summary.BriefReport());
    EXPECT_TRUE(summary.IsSolutionUsable());
    EXPECT_LT(TranslationDistance(map_from_body, scene.map_from_body), 1e-3);
    EXPECT_LT(RotationDistanceDeg(map_from_body, scene.map_from_body), 0.01);
    EXPECT_LT(summary.final_cost, summary.initial_cost);
    ASSERT_GE(summary.iterates.size(), 2u);
    EXPECT_EQ(static_cast<int>(summary.iterates.size()), summary.num_iterations + 1);
    for (size_t i = 1; i < summary.iterates.size(); ++i) {
      EXPECT_LE(summary.iterates[i].cost, summary.iterates[i - 1].cost + 1e-9);
    }
    EXPECT_GT(summary.degeneracy.min_eigenvalue, 0.0);
    EXPECT_GT(summary.degeneracy.direction_spread, 0.1);
  }
}

TEST(PoseOptimizer, FastAndReferenceReachTheSamePose) {
  const Scene scene;
  PoseProblem problem;
  problem.SetIntrinsics(scene.camera);
  AddFrame(scene, scene.map_from_body, scene.map_from_body, 1.5, 3, nullptr, &problem);
  // A few gross outliers, for the Huber loss to matter.
  for (int i = 0; i < 5; ++i) problem.observations[3 * i].line.z() += 20.0;
  Rigid3d fast = Perturbed(scene.map_from_body, 0.05, 1.0), reference = fast;
  PoseOptimizerOptions options;
  const PoseOptimizerSummary fast_summary = OptimizePose(problem, options, &fast);
  options.mode = SolverMode::kReference;
  const PoseOptimizerSummary reference_summary = OptimizePose(problem, options, &reference);
  SCOPED_TRACE(fast_summary.BriefReport() + "\n" + reference_summary.BriefReport());
  // Ceres stops at a relative cost change of 1e-6 (its default, kept in the reference mode), so
  // the two agree to that tolerance and the fast solution is at least as good.
  EXPECT_LT(TranslationDistance(fast, reference), 1e-4);
  EXPECT_LT(RotationDistanceDeg(fast, reference), 1e-3);
  EXPECT_LE(fast_summary.final_cost, reference_summary.final_cost * (1 + 1e-12));
  EXPECT_NEAR(fast_summary.final_cost, reference_summary.final_cost,
              1e-5 * reference_summary.final_cost);
  EXPECT_NEAR(PoseCost(problem, 3.0, fast), fast_summary.final_cost,
              1e-9 * fast_summary.final_cost);
}

bool IsVertical(const Eigen::Vector3d& d) { return std::abs(d.z()) > 0.99; }
bool IsHorizontal(const Eigen::Vector3d& d) { return std::abs(d.z()) < 0.01; }

TEST(PoseOptimizer, WindowConstrainsADegenerateFrame) {
  const Scene scene;
  // The current frame sees only vertical lines: its height is unobservable.
  PoseProblem single;
  single.SetIntrinsics(scene.camera);
  AddFrame(scene, scene.map_from_body, scene.map_from_body, 0.0, 1, &IsVertical, &single);
  ASSERT_GT(single.observations.size(), 8u);
  Rigid3d start = scene.map_from_body;
  start.translation.z() += 0.05;
  Rigid3d single_solution = start;
  const PoseOptimizerSummary single_summary = OptimizePose(single, {}, &single_solution);
  EXPECT_LT(single_summary.degeneracy.min_eigenvalue,
            1e-8 * single_summary.degeneracy.max_eigenvalue);
  EXPECT_LT(single_summary.degeneracy.direction_spread, 1e-6);
  // The weak direction is a translation along the map's vertical, expressed in the body frame.
  const Eigen::Vector3d map_up_in_body =
      scene.map_from_body.rotation.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_GT(std::abs(single_summary.degeneracy.weakest_direction.tail<3>().dot(map_up_in_body)),
            0.999);
  EXPECT_GT(TranslationDistance(single_solution, scene.map_from_body), 0.04);
  // Earlier keyframes, turned away, saw horizontal lines; the VIO motion brings them in.
  PoseProblem window = single;
  for (int n = 1; n <= 3; ++n) {
    const Rigid3d map_from_body_n(
        QuaternionFromAxisAngle({0, 0, -0.25 * n}) * scene.map_from_body.rotation,
        scene.map_from_body.translation + Eigen::Vector3d(0.05 * n, 0, 0));
    AddFrame(scene, map_from_body_n, scene.map_from_body, 0.0, 10 + n, &IsHorizontal, &window);
  }
  Rigid3d window_solution = start;
  const PoseOptimizerSummary window_summary = OptimizePose(window, {}, &window_solution);
  SCOPED_TRACE(window_summary.BriefReport());
  EXPECT_LT(TranslationDistance(window_solution, scene.map_from_body), 1e-4);
  EXPECT_LT(RotationDistanceDeg(window_solution, scene.map_from_body), 0.01);
  EXPECT_GT(window_summary.degeneracy.min_eigenvalue,
            1e3 * single_summary.degeneracy.min_eigenvalue);
  EXPECT_GT(window_summary.degeneracy.direction_spread, 0.1);
}

TEST(PoseOptimizer, BadInputIsReportedNotAborted) {
  const Scene scene;
  PoseProblem problem;
  problem.SetIntrinsics(scene.camera);
  Rigid3d pose = scene.map_from_body;
  EXPECT_EQ(OptimizePose(problem, {}, &pose).termination,
            PoseOptimizerSummary::Termination::kNoObservations);
  AddFrame(scene, scene.map_from_body, scene.map_from_body, 0.0, 1, nullptr, &problem);
  problem.observations[0].p1_in_map.x() = std::nan("");
  const PoseOptimizerSummary summary = OptimizePose(problem, {}, &pose);
  EXPECT_EQ(summary.termination, PoseOptimizerSummary::Termination::kFailure);
  EXPECT_FALSE(summary.IsSolutionUsable());
  EXPECT_TRUE(pose.translation.isApprox(scene.map_from_body.translation));
}

}  // namespace
}  // namespace lineloc::core
