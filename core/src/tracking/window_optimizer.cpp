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

// The body position of body_from_map = (R, t): -R^T t.
Eigen::Vector3d Position(const Rigid3d& body_from_map) {
  return -(body_from_map.rotation.conjugate() * body_from_map.translation);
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
  for (const SmoothnessFactor& s : problem.smoothness) {
    const Eigen::Vector3d e = SmoothnessResidual(s, body_from_map);
    const double w = 1.0 / (s.sigma_m_s * s.sigma_m_s);
    cost += 0.5 * w * e.squaredNorm();
    // d p / d b = -R^T for the left perturbation (Exp(a), b) of body_from_map = (R, t), p = -R^T t
    // (the rotation part a does not move the position).
    const int frames[3] = {s.a, s.b, s.c};
    const double scale[3] = {-1.0 / s.dt_ab, 1.0 / s.dt_ab + 1.0 / s.dt_bc, -1.0 / s.dt_bc};
    Eigen::Matrix3d j[3];
    for (int k = 0; k < 3; ++k)
      j[k] = scale[k] * body_from_map[frames[k]].RotationMatrix().transpose();
    for (int k = 0; k < 3; ++k) {
      gradient->segment<3>(6 * frames[k] + 3) += w * j[k].transpose() * e;
      for (int l = 0; l < 3; ++l) {
        hessian->block<3, 3>(6 * frames[k] + 3, 6 * frames[l] + 3) += w * j[k].transpose() * j[l];
      }
    }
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

// The half bandwidth of the window's Hessian, in entries: the farthest pair of frames one factor
// ties, in 6x6 blocks (1 for the tracker's chain of VIO factors, 2 with the motion prior).
int HalfBandwidth(const WindowProblem& problem) {
  int blocks = 0;
  for (const RelativeMotionFactor& m : problem.motions)
    blocks = std::max(blocks, std::abs(m.i - m.j));
  for (const SmoothnessFactor& s : problem.smoothness) {
    blocks = std::max(blocks, std::max({s.a, s.b, s.c}) - std::min({s.a, s.b, s.c}));
  }
  return 6 * blocks + 5;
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
  for (const SmoothnessFactor& s : problem.smoothness) {
    const int n = static_cast<int>(poses);
    for (int f : {s.a, s.b, s.c}) {
      if (f < 0 || f >= n) return false;
    }
    if (s.a == s.b || s.b == s.c || s.a == s.c || !(s.dt_ab > 0) || !(s.dt_bc > 0) ||
        !(s.sigma_m_s > 0)) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool VioNoiseOptions::IsValid(std::string* error) const {
  if (rotation_rad_sqrt_s > 0 && translation_m_sqrt_s > 0 && velocity_m_s >= 0 && min_dt_s > 0 &&
      acceleration_m_s2 >= 0 && acceleration_m_s2 <= 1e3) {
    return true;
  }
  if (error) {
    *error =
        "vio: rotation_rad_sqrt_s, translation_m_sqrt_s and min_dt_s must be > 0, velocity_m_s "
        ">= 0, acceleration_m_s2 in [0, 1000]";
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
  v->Field("acceleration_m_s2", &acceleration_m_s2,
           "motion prior: sigma of the body's acceleration in a constant-velocity factor on every "
           "three consecutive window frames, m/s^2; 0: off");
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

// Solves H x = b for a symmetric positive definite H whose entries vanish farther than
// half_bandwidth from the diagonal, by Cholesky restricted to the band: H = L L^T with L(i, k) = 0
// for i - k > w, then L y = b, L^T x = y. O(n w^2) against the dense LDLT's O(n^3 / 3): for the
// default window (n = 66) with the motion prior (w = 17) ~25x fewer flops, without it (w = 11)
// ~60x. False when a pivot is not positive (the caller then solves densely).
bool SolveBanded(const Eigen::MatrixXd& h, const Eigen::VectorXd& b, int half_bandwidth,
                 Eigen::VectorXd* x) {
  const int n = static_cast<int>(h.rows());
  const int w = std::clamp(half_bandwidth, 0, std::max(0, n - 1));
  if (h.cols() != n || b.size() != n) return false;
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    const int k0 = std::max(0, j - w);
    const double pivot = h(j, j) - l.row(j).segment(k0, j - k0).squaredNorm();
    if (!(pivot > 0) || !std::isfinite(pivot)) return false;
    l(j, j) = std::sqrt(pivot);
    for (int i = j + 1; i <= std::min(n - 1, j + w); ++i) {
      const int k1 = std::max(0, i - w);
      const double dot = l.row(i).segment(k1, j - k1).dot(l.row(j).segment(k1, j - k1));
      l(i, j) = (h(i, j) - dot) / l(j, j);
    }
  }
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    const int k0 = std::max(0, i - w);
    y(i) = (b(i) - l.row(i).segment(k0, i - k0).dot(y.segment(k0, i - k0))) / l(i, i);
  }
  x->resize(n);
  for (int i = n - 1; i >= 0; --i) {
    const int count = std::min(n - 1, i + w) - i;
    (*x)(i) = (y(i) - l.col(i).segment(i + 1, count).dot(x->segment(i + 1, count))) / l(i, i);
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

Eigen::Vector3d SmoothnessResidual(const SmoothnessFactor& factor,
                                   const std::vector<Rigid3d>& body_from_map) {
  const Eigen::Vector3d a = Position(body_from_map[factor.a]);
  const Eigen::Vector3d b = Position(body_from_map[factor.b]);
  const Eigen::Vector3d c = Position(body_from_map[factor.c]);
  return (a - b) / factor.dt_ab - (b - c) / factor.dt_bc;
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
  const int half_bandwidth = HalfBandwidth(problem);
  Eigen::MatrixXd damped;
  Eigen::VectorXd delta;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    bool accepted = false;
    while (!accepted && lambda < 1e12) {
      damped = hessian;
      damped.diagonal() += lambda * hessian.diagonal().cwiseMax(1e-9);
      if (!SolveBanded(damped, -gradient, half_bandwidth, &delta)) {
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
