// The reference solver: the original code's configuration, for speed and accuracy comparisons on
// identical inputs (Ceres autodiff, a quaternion manifold, Huber 3.0, SPARSE_SCHUR, 30 iterations,
// 2 threads). The caller builds a new problem per refinement round, as the original did.
#include "pose_optimizer_internal.h"
#include <ceres/ceres.h>

#include <memory>

namespace lineloc::core::internal {
namespace {

// r_k = l . pi(K p_k), p_k = A_n (R_mb^T (P_k - t_mb)) for the two map endpoints P_k, where
// (R_mb, t_mb) = map_from_body is the unknown (quaternion x y z w, translation, metres), A_n =
// cam_n_from_body_t is fixed and l = (a, b, c), a^2 + b^2 = 1: signed point-to-line distances in
// undistorted pixels. Parameter order: quaternion[4], translation[3]; 2 residuals.
struct LineReprojectionCost {
  LineReprojectionCost(const PoseProblem& problem, const PoseObservation& observation)
      : fx(problem.fx),
        fy(problem.fy),
        cx(problem.cx),
        cy(problem.cy),
        line(observation.line),
        p1(observation.p1_in_map),
        p2(observation.p2_in_map),
        cam_from_body_rotation(problem.cam_from_current_body[observation.frame].RotationMatrix()),
        cam_from_body_translation(problem.cam_from_current_body[observation.frame].translation) {}

  template <typename T>
  bool operator()(const T* quaternion, const T* translation, T* residuals) const {
    const Eigen::Map<const Eigen::Quaternion<T>> map_from_body_rotation(quaternion);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> map_from_body_translation(translation);
    for (int k = 0; k < 2; ++k) {
      const Eigen::Matrix<T, 3, 1> p_in_map = (k == 0 ? p1 : p2).cast<T>();
      const Eigen::Matrix<T, 3, 1> p_in_body =
          map_from_body_rotation.conjugate() * (p_in_map - map_from_body_translation);
      const Eigen::Matrix<T, 3, 1> p =
          cam_from_body_rotation.cast<T>() * p_in_body + cam_from_body_translation.cast<T>();
      const T u = T(fx) * p.x() / p.z() + T(cx);
      const T v = T(fy) * p.y() / p.z() + T(cy);
      residuals[k] = T(line.x()) * u + T(line.y()) * v + T(line.z());
    }
    return true;
  }

  double fx, fy, cx, cy;
  Eigen::Vector3d line, p1, p2;
  Eigen::Matrix3d cam_from_body_rotation;
  Eigen::Vector3d cam_from_body_translation;
};

// Records the pose after each Ceres iteration (the parameter blocks are updated every iteration).
class IterateRecorder final : public ceres::IterationCallback {
 public:
  IterateRecorder(const double* quaternion, const double* translation,
                  std::vector<PoseIterate>* iterates)
      : quaternion_(quaternion), translation_(translation), iterates_(iterates) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (summary.iteration > 0 && summary.step_is_successful) {
      const Eigen::Quaterniond q(quaternion_[3], quaternion_[0], quaternion_[1], quaternion_[2]);
      iterates_->push_back(
          {Rigid3d(q, Eigen::Vector3d(translation_[0], translation_[1], translation_[2])),
           summary.cost});
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const double* quaternion_;
  const double* translation_;
  std::vector<PoseIterate>* iterates_;
};

}  // namespace

PoseOptimizerSummary OptimizePoseReference(const PoseProblem& problem,
                                           const PoseOptimizerOptions& options,
                                           Rigid3d* map_from_body) {
  PoseOptimizerSummary summary;
  summary.mode = SolverMode::kReference;
  double quaternion[4] = {map_from_body->rotation.x(), map_from_body->rotation.y(),
                          map_from_body->rotation.z(), map_from_body->rotation.w()};
  double translation[3] = {map_from_body->translation.x(), map_from_body->translation.y(),
                           map_from_body->translation.z()};
  ceres::Problem ceres_problem;
  // One loss object shared by every residual block, as the original; the problem owns it.
  ceres::LossFunction* loss = new ceres::HuberLoss(options.huber_px);
  for (const PoseObservation& observation : problem.observations) {
    ceres_problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LineReprojectionCost, 2, 4, 3>(
                                       new LineReprojectionCost(problem, observation)),
                                   loss, quaternion, translation);
  }
  ceres_problem.SetManifold(quaternion, new ceres::EigenQuaternionManifold);

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::SPARSE_SCHUR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = options.num_threads;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.logging_type = ceres::SILENT;
  solver_options.update_state_every_iteration = true;
  summary.iterates.push_back({*map_from_body, 0.0});
  IterateRecorder recorder(quaternion, translation, &summary.iterates);
  solver_options.callbacks.push_back(&recorder);

  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, &ceres_problem, &ceres_summary);
  summary.initial_cost = ceres_summary.initial_cost;
  summary.iterates.front().cost = ceres_summary.initial_cost;
  summary.final_cost = ceres_summary.final_cost;
  summary.num_iterations = static_cast<int>(summary.iterates.size()) - 1;  // accepted steps
  summary.message = ceres_summary.message;
  switch (ceres_summary.termination_type) {
    case ceres::CONVERGENCE:
      summary.termination = PoseOptimizerSummary::Termination::kConverged;
      break;
    case ceres::NO_CONVERGENCE:
      summary.termination = PoseOptimizerSummary::Termination::kMaxIterations;
      break;
    default:
      summary.termination = PoseOptimizerSummary::Termination::kFailure;
      return summary;
  }
  *map_from_body = Rigid3d(
      Eigen::Quaterniond(quaternion[3], quaternion[0], quaternion[1], quaternion[2]).normalized(),
      Eigen::Vector3d(translation[0], translation[1], translation[2]));
  return summary;
}

}  // namespace lineloc::core::internal
