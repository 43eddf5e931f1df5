// The joint window solve: the window's poses tied by VIO relative-motion factors with their
// covariance (docs/tracking.md, "VIO as a measurement").
#include "lineloc/core/tracking/window_optimizer.h"

#include "lineloc/core/options.h"

#include "pose_optimizer_internal.h"
#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace lineloc::core {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Ad_A for the tangent [a; b] of the left perturbation (Exp(a), b) * X:
// A (Exp(a), b) A^-1 = (Exp(R a), R b + [t]x R a) to first order.
Matrix6d Adjoint(const Rigid3d& a) {
  const Eigen::Matrix3d r = a.RotationMatrix();
  Matrix6d ad = Matrix6d::Zero();
  ad.topLeftCorner<3, 3>() = r;
  ad.bottomRightCorner<3, 3>() = r;
  ad.bottomLeftCorner<3, 3>() = Skew(a.translation) * r;
  return ad;
}

Rigid3d Retract(const Rigid3d& body_from_map, const Vector6d& delta) {
  return Rigid3d(QuaternionFromAxisAngle(delta.head<3>()), delta.tail<3>()) * body_from_map;
}

// H, g and the cost of the whole window at body_from_map (one per frame).
double BuildJointSystem(const WindowProblem& problem, double huber_px,
                        const std::vector<Rigid3d>& body_from_map, Eigen::MatrixXd* hessian,
                        Eigen::VectorXd* gradient) {
  const int n = static_cast<int>(problem.frames.size());
  hessian->setZero(6 * n, 6 * n);
  gradient->setZero(6 * n);
  double cost = 0.0;
  Matrix6d h;
  Vector6d g;
  for (int f = 0; f < n; ++f) {
    if (problem.frames[f].observations.empty()) continue;
    cost += internal::BuildSystem(problem.frames[f], huber_px, body_from_map[f], &h, &g);
    hessian->block<6, 6>(6 * f, 6 * f) += h;
    gradient->segment<6>(6 * f) += g;
  }
  Matrix6d ji, jj;
  for (const RelativeMotionFactor& m : problem.motions) {
    const Vector6d e = RelativeMotionResidual(m, body_from_map[m.i], body_from_map[m.j], &ji, &jj);
    const Vector6d w = m.sigma.cwiseInverse().cwiseAbs2();  // information, diagonal
    cost += 0.5 * e.dot(w.cwiseProduct(e));
    const Eigen::Matrix<double, 6, 6> wji = w.asDiagonal() * ji, wjj = w.asDiagonal() * jj;
    hessian->block<6, 6>(6 * m.i, 6 * m.i) += ji.transpose() * wji;
    hessian->block<6, 6>(6 * m.j, 6 * m.j) += jj.transpose() * wjj;
    hessian->block<6, 6>(6 * m.i, 6 * m.j) += ji.transpose() * wjj;
    hessian->block<6, 6>(6 * m.j, 6 * m.i) += jj.transpose() * wji;
    gradient->segment<6>(6 * m.i) += wji.transpose() * e;
    gradient->segment<6>(6 * m.j) += wjj.transpose() * e;
  }
  return cost;
}

// Every pair of the window seen from frame 0 through the solved relative poses: the degeneracy
// of the current pose as the window constrains it (VIO factors aside).
PoseDegeneracy WindowDegeneracy(const WindowProblem& problem, double huber_px,
                                const std::vector<Rigid3d>& body_from_map) {
  PoseProblem all = problem.frames[0];
  const Rigid3d cam_from_body = all.cam_from_current_body.front();
  const Rigid3d map_from_body_0 = body_from_map[0].Inverse();
  for (size_t f = 1; f < problem.frames.size(); ++f) {
    const int index = static_cast<int>(all.cam_from_current_body.size());
    all.cam_from_current_body.push_back(cam_from_body * body_from_map[f] * map_from_body_0);
    for (PoseObservation o : problem.frames[f].observations) {
      o.frame = index;
      all.observations.push_back(o);
    }
  }
  return ComputePoseDegeneracy(all, huber_px, map_from_body_0);
}

// True when every VIO factor ties consecutive frames (the tracker's chain): the Hessian is then
// block tridiagonal in 6x6 blocks.
bool IsChain(const WindowProblem& problem) {
  for (const RelativeMotionFactor& m : problem.motions) {
    if (std::abs(m.i - m.j) != 1) return false;
  }
  return true;
}

bool Consistent(const WindowProblem& problem, size_t poses) {
  if (problem.frames.empty() || problem.frames.size() != poses) return false;
  for (const PoseProblem& frame : problem.frames) {
    if (frame.cam_from_current_body.size() != 1 || !(frame.fx > 0 && frame.fy > 0)) return false;
  }
  for (const RelativeMotionFactor& m : problem.motions) {
    const int n = static_cast<int>(poses);
    if (m.i < 0 || m.j < 0 || m.i >= n || m.j >= n || m.i == m.j || !(m.sigma.minCoeff() > 0))
      return false;
  }
  return true;
}

}  // namespace

bool VioNoiseOptions::IsValid(std::string* error) const {
  if (rotation_rad_sqrt_s > 0 && translation_m_sqrt_s > 0 && velocity_m_s >= 0 && min_dt_s > 0) {
    return true;
  }
  if (error) {
    *error =
        "vio: rotation_rad_sqrt_s, translation_m_sqrt_s and min_dt_s must be > 0, velocity_m_s "
        ">= 0";
  }
  return false;
}

void VioNoiseOptions::VisitFields(FieldVisitor* v) {
  v->Field("in_window", &in_window,
           "fast mode: estimate the window poses jointly, tied by VIO factors with this noise; "
           "false: the VIO relative motion is exact (the paper)");
  v->Field("rotation_rad_sqrt_s", &rotation_rad_sqrt_s,
           "VIO relative rotation error, rad/sqrt(s) (random walk)");
  v->Field("translation_m_sqrt_s", &translation_m_sqrt_s,
           "VIO relative translation error, m/sqrt(s) (random walk)");
  v->Field("velocity_m_s", &velocity_m_s,
           "VIO velocity error, m/s: adds (velocity dt)^2 to the translation variance");
  v->Field("min_dt_s", &min_dt_s, "shorter VIO steps count as this long, seconds");
}

Vector6d VioNoiseOptions::Sigma(double dt_s) const {
  const double dt = std::max(min_dt_s, std::abs(dt_s));
  const double rotation = rotation_rad_sqrt_s * std::sqrt(dt);
  const double translation = std::sqrt(translation_m_sqrt_s * translation_m_sqrt_s * dt +
                                       velocity_m_s * velocity_m_s * dt * dt);
  Vector6d sigma;
  sigma << rotation, rotation, rotation, translation, translation, translation;
  return sigma;
}

// Solves H x = b for a symmetric block-tridiagonal H (diagonal blocks A_f, sub-diagonal blocks
// B_f = H(f, f-1)) by block LDL^T, the block Thomas algorithm: S_0 = A_0, z_0 = b_0;
// C_f = B_f S_{f-1}^-1, S_f = A_f - C_f B_f^T, z_f = b_f - C_f z_{f-1}; then backwards
// x_f = S_f^-1 (z_f - B_{f+1}^T x_{f+1}). O(F 6^3) against the dense LDLT's O((6F)^3 / 3): for
// the default window (F = 11) ~20x fewer flops. False when a pivot S_f is not positive definite.
bool SolveBlockTridiagonal(const Eigen::MatrixXd& h, const Eigen::VectorXd& b, Eigen::VectorXd* x) {
  const int n = static_cast<int>(h.rows() / 6);
  std::vector<Eigen::LDLT<Matrix6d>> pivots(n);
  std::vector<Vector6d> z(n);
  pivots[0].compute(h.block<6, 6>(0, 0));
  z[0] = b.segment<6>(0);
  for (int f = 0; f < n; ++f) {
    if (f > 0) {
      const Matrix6d below = h.block<6, 6>(6 * f, 6 * f - 6);  // B_f
      const Matrix6d c = pivots[f - 1].solve(below.transpose()).transpose();
      pivots[f].compute(h.block<6, 6>(6 * f, 6 * f) - c * below.transpose());
      z[f] = b.segment<6>(6 * f) - c * z[f - 1];
    }
    if (pivots[f].info() != Eigen::Success || !pivots[f].isPositive() ||
        !(pivots[f].vectorD().minCoeff() > 0)) {
      return false;
    }
  }
  x->resize(6 * n);
  x->segment<6>(6 * (n - 1)) = pivots[n - 1].solve(z[n - 1]);
  for (int f = n - 2; f >= 0; --f) {
    const Matrix6d below = h.block<6, 6>(6 * f + 6, 6 * f);  // B_{f+1}
    x->segment<6>(6 * f) = pivots[f].solve(z[f] - below.transpose() * x->segment<6>(6 * f + 6));
  }
  return x->allFinite();
}

// E = D^-1 T_i T_j^-1 with D the VIO's body_i_from_body_j, T = body_from_map. Perturbing
// T_i <- P_i T_i, T_j <- P_j T_j: E' = (Ad_{D^-1} P_i) E P_j^-1 = Q E with, to first order,
// q = Ad_{D^-1} xi_i - Ad_E xi_j; and e(Q E) = e(E) + L q with L = [I 0; -[t_E]x I] (the
// rotation log's Jacobian taken as I: E is near the identity).
Vector6d RelativeMotionResidual(const RelativeMotionFactor& factor, const Rigid3d& body_i_from_map,
                                const Rigid3d& body_j_from_map, Matrix6d* jacobian_i,
                                Matrix6d* jacobian_j) {
  const Rigid3d d_inverse = factor.body_i_from_body_j.Inverse();
  const Rigid3d e = d_inverse * body_i_from_map * body_j_from_map.Inverse();
  Vector6d residual;
  residual << AxisAngleFromQuaternion(e.rotation), e.translation;
  if (jacobian_i || jacobian_j) {
    Matrix6d l = Matrix6d::Identity();
    l.bottomLeftCorner<3, 3>() = -Skew(e.translation);
    if (jacobian_i) *jacobian_i = l * Adjoint(d_inverse);
    if (jacobian_j) *jacobian_j = -l * Adjoint(e);
  }
  return residual;
}

PoseOptimizerSummary OptimizeWindow(const WindowProblem& input, const PoseOptimizerOptions& options,
                                    std::vector<Rigid3d>* map_from_body) {
  PoseOptimizerSummary summary;
  summary.mode = SolverMode::kFast;
  if (!Consistent(input, map_from_body->size())) {
    summary.message = "inconsistent window problem";
    return summary;
  }
  WindowProblem problem = input;
  for (size_t f = 0; f < problem.frames.size(); ++f) {
    summary.dropped_behind +=
        internal::DropPairsBehindCamera((*map_from_body)[f].Inverse(), &problem.frames[f]);
    summary.num_observations += static_cast<int>(problem.frames[f].observations.size());
  }
  summary.iterates.push_back({map_from_body->front(), 0.0});
  if (summary.num_observations == 0) {
    summary.termination = PoseOptimizerSummary::Termination::kNoObservations;
    summary.message = "no 2D-3D pairs";
    return summary;
  }
  std::vector<Rigid3d> poses;
  for (const Rigid3d& p : *map_from_body) poses.push_back(p.Inverse());
  Eigen::MatrixXd hessian, candidate_hessian;
  Eigen::VectorXd gradient, candidate_gradient;
  double cost = BuildJointSystem(problem, options.huber_px, poses, &hessian, &gradient);
  summary.initial_cost = summary.iterates[0].cost = cost;
  if (!std::isfinite(cost)) {
    summary.message = "the cost at the start is not finite";
    return summary;
  }
  double lambda = 1e-4;
  summary.termination = PoseOptimizerSummary::Termination::kMaxIterations;
  std::vector<Rigid3d> candidate(poses.size());
  const bool chain = IsChain(problem);
  Eigen::MatrixXd damped;
  Eigen::VectorXd delta;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    bool accepted = false;
    while (!accepted && lambda < 1e12) {
      damped = hessian;
      damped.diagonal() += lambda * hessian.diagonal().cwiseMax(1e-9);
      if (!chain || !SolveBlockTridiagonal(damped, -gradient, &delta)) {
        delta = damped.ldlt().solve(-gradient);
      }
      if (!delta.allFinite()) break;
      for (size_t f = 0; f < poses.size(); ++f)
        candidate[f] = Retract(poses[f], delta.segment<6>(6 * f));
      const double candidate_cost = BuildJointSystem(problem, options.huber_px, candidate,
                                                     &candidate_hessian, &candidate_gradient);
      if (!(candidate_cost <= cost)) {  // a larger or NaN cost: more damping
        lambda *= 10.0;
        continue;
      }
      accepted = true;
      const bool small_step = delta.norm() < options.step_tolerance;
      const bool small_decrease = cost - candidate_cost <= options.function_tolerance * cost;
      poses.swap(candidate);
      hessian.swap(candidate_hessian);
      gradient.swap(candidate_gradient);
      cost = candidate_cost;
      lambda = std::max(1e-12, lambda * 0.1);
      summary.iterates.push_back({poses[0].Inverse(), cost});
      ++summary.num_iterations;
      if (small_step || small_decrease || cost == 0.0) {
        summary.termination = PoseOptimizerSummary::Termination::kConverged;
      }
    }
    if (!accepted || summary.termination == PoseOptimizerSummary::Termination::kConverged) {
      summary.termination = PoseOptimizerSummary::Termination::kConverged;
      break;
    }
  }
  summary.final_cost = cost;
  summary.message = summary.termination == PoseOptimizerSummary::Termination::kConverged
                        ? "converged"
                        : "reached max_iterations";
  for (size_t f = 0; f < poses.size(); ++f) (*map_from_body)[f] = poses[f].Inverse();
  summary.degeneracy = WindowDegeneracy(problem, options.huber_px, poses);
  return summary;
}

}  // namespace lineloc::core
