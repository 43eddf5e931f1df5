#include "lineloc/core/tracking/pose_optimizer.h"

#include "lineloc/core/options.h"

#include "pose_optimizer_internal.h"
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <limits>

namespace lineloc::core {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// body_from_map <- (Exp(d_theta), d_t) * body_from_map.
Rigid3d Retract(const Rigid3d& body_from_map, const Vector6d& delta) {
  return Rigid3d(QuaternionFromAxisAngle(delta.head<3>()), delta.tail<3>()) * body_from_map;
}

// The fixed parts of every residual, as matrices, for one evaluation of the whole problem.
struct Linearization {
  Eigen::Matrix3d body_from_map_rotation;
  Eigen::Vector3d body_from_map_translation;
  std::vector<Eigen::Matrix3d> cam_rotations;
  std::vector<Eigen::Vector3d> cam_translations;

  Linearization(const PoseProblem& problem, const Rigid3d& body_from_map)
      : body_from_map_rotation(body_from_map.RotationMatrix()),
        body_from_map_translation(body_from_map.translation) {
    for (const Rigid3d& cam_from_body : problem.cam_from_current_body) {
      cam_rotations.push_back(cam_from_body.RotationMatrix());
      cam_translations.push_back(cam_from_body.translation);
    }
  }
};

// r_k = l . pi(K p_k), p_k = A_n (R P_k + t) for k = start, end, where (R, t) = body_from_map,
// A_n = cam_from_current_body[n], l = (a, b, c) with a^2 + b^2 = 1 and pi the pinhole of
// undistorted pixels: each r_k is the signed distance, px, of a projected map endpoint to the
// observed line. Jacobian in [d_theta, d_t] (left perturbation of body_from_map, p_b = R P + t):
//   dr/dp_cam = [a fx / z, b fy / z, -(a fx x + b fy y) / z^2],  dp_cam/dxi = A_R [-[p_b]x | I].
Eigen::Vector2d Residuals(const PoseProblem& problem, const Linearization& at,
                          const PoseObservation& observation,
                          Eigen::Matrix<double, 2, 6>* jacobian) {
  const Eigen::Matrix3d& cam_rotation = at.cam_rotations[observation.frame];
  const Eigen::Vector3d& cam_translation = at.cam_translations[observation.frame];
  const Eigen::Vector3d& l = observation.line;
  Eigen::Vector2d residuals;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d& p_in_map = k == 0 ? observation.p1_in_map : observation.p2_in_map;
    const Eigen::Vector3d p_in_body =
        at.body_from_map_rotation * p_in_map + at.body_from_map_translation;
    const Eigen::Vector3d p = cam_rotation * p_in_body + cam_translation;
    if (!(p.z() >= internal::kMinDepthM)) {  // behind or on the camera plane: never mirrored
      residuals.setConstant(std::numeric_limits<double>::infinity());
      if (jacobian) jacobian->setZero();
      return residuals;
    }
    const double inv_z = 1.0 / p.z();
    const double u = problem.fx * p.x() * inv_z + problem.cx;
    const double v = problem.fy * p.y() * inv_z + problem.cy;
    residuals[k] = l.x() * u + l.y() * v + l.z();
    if (!jacobian) continue;
    const Eigen::RowVector3d dr_dp(
        l.x() * problem.fx * inv_z, l.y() * problem.fy * inv_z,
        -(l.x() * problem.fx * p.x() + l.y() * problem.fy * p.y()) * inv_z * inv_z);
    const Eigen::RowVector3d dr_dpb = dr_dp * cam_rotation;
    // -dr_dpb * [p_b]x = (p_b x dr_dpb^T)^T
    jacobian->block<1, 3>(k, 0) = p_in_body.cross(dr_dpb.transpose()).transpose();
    jacobian->block<1, 3>(k, 3) = dr_dpb;
  }
  return residuals;
}

bool AllFinite(const PoseProblem& problem) {
  for (const PoseObservation& o : problem.observations) {
    if (!o.line.allFinite() || !o.p1_in_map.allFinite() || !o.p2_in_map.allFinite()) return false;
    if (o.frame < 0 || o.frame >= static_cast<int>(problem.cam_from_current_body.size())) {
      return false;
    }
  }
  return true;
}

// Levenberg-Marquardt on the 6x6 normal equations with Marquardt's diagonal damping.
PoseOptimizerSummary OptimizePoseFast(const PoseProblem& problem,
                                      const PoseOptimizerOptions& options, Rigid3d* map_from_body) {
  PoseOptimizerSummary summary;
  summary.mode = SolverMode::kFast;
  Rigid3d body_from_map = map_from_body->Inverse();
  Matrix6d hessian;
  Vector6d gradient;
  double cost =
      internal::BuildSystem(problem, options.huber_px, body_from_map, &hessian, &gradient);
  summary.initial_cost = cost;
  summary.iterates.push_back({*map_from_body, cost});
  double lambda = 1e-4;
  summary.termination = PoseOptimizerSummary::Termination::kMaxIterations;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    bool accepted = false;
    while (!accepted && lambda < 1e12) {
      Matrix6d damped = hessian;
      damped.diagonal() += lambda * hessian.diagonal().cwiseMax(1e-9);
      const Vector6d delta = damped.ldlt().solve(-gradient);
      if (!delta.allFinite()) break;
      const Rigid3d candidate = Retract(body_from_map, delta);
      Matrix6d candidate_hessian;
      Vector6d candidate_gradient;
      const double candidate_cost = internal::BuildSystem(problem, options.huber_px, candidate,
                                                          &candidate_hessian, &candidate_gradient);
      if (candidate_cost <= cost) {  // false for NaN: rejected like an uphill step
        accepted = true;
        const double decrease = cost - candidate_cost;
        body_from_map = candidate;
        hessian = candidate_hessian;
        gradient = candidate_gradient;
        lambda = std::max(1e-12, lambda * 0.1);
        const bool small_step = delta.norm() < options.step_tolerance;
        const bool small_decrease = decrease <= options.function_tolerance * cost;
        cost = candidate_cost;
        summary.iterates.push_back({body_from_map.Inverse(), cost});
        ++summary.num_iterations;
        if (small_step || small_decrease || cost == 0.0) {
          summary.termination = PoseOptimizerSummary::Termination::kConverged;
        }
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted) {  // no downhill step exists at any damping: a minimum to machine precision
      summary.termination = PoseOptimizerSummary::Termination::kConverged;
      break;
    }
    if (summary.termination == PoseOptimizerSummary::Termination::kConverged) break;
  }
  summary.final_cost = cost;
  summary.message = summary.termination == PoseOptimizerSummary::Termination::kConverged
                        ? "converged"
                        : "reached max_iterations";
  *map_from_body = body_from_map.Inverse();
  return summary;
}

}  // namespace

namespace internal {

// Robust Gauss-Newton system H = sum w J^T J, g = sum w J^T r at body_from_map; returns the cost.
double BuildSystem(const PoseProblem& problem, double huber_px, const Rigid3d& body_from_map,
                   Matrix6d* hessian, Vector6d* gradient) {
  const Linearization at(problem, body_from_map);
  hessian->setZero();
  gradient->setZero();
  double cost = 0.0;
  Eigen::Matrix<double, 2, 6> jacobian;
  for (const PoseObservation& observation : problem.observations) {
    const Eigen::Vector2d r = Residuals(problem, at, observation, &jacobian);
    const double s = r.squaredNorm();
    if (!std::isfinite(s)) return std::numeric_limits<double>::infinity();
    const double w = internal::HuberWeight(s, huber_px);
    cost += 0.5 * internal::HuberRho(s, huber_px);
    // Fixed-size outer products (lazyProduct keeps Eigen off its general GEMM path).
    for (int k = 0; k < 2; ++k) {
      const Vector6d row = jacobian.row(k).transpose();
      hessian->noalias() += (w * row).lazyProduct(row.transpose());
      *gradient += (w * r[k]) * row;
    }
  }
  return cost;
}

int DropPairsBehindCamera(const Rigid3d& body_from_map, PoseProblem* problem) {
  std::vector<PoseObservation> kept;
  for (const PoseObservation& o : problem->observations) {
    const Rigid3d cam_from_map = problem->cam_from_current_body[o.frame] * body_from_map;
    if ((cam_from_map * o.p1_in_map).z() >= kMinDepthM &&
        (cam_from_map * o.p2_in_map).z() >= kMinDepthM) {
      kept.push_back(o);
    }
  }
  const int dropped = static_cast<int>(problem->observations.size() - kept.size());
  problem->observations.swap(kept);
  return dropped;
}

}  // namespace internal

void PoseProblem::SetIntrinsics(const Camera& camera) {
  fx = camera.fx;
  fy = camera.fy;
  cx = camera.cx;
  cy = camera.cy;
}

bool PoseOptimizerOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = std::string("optimizer: ") + what;
    return false;
  };
  if (!(huber_px > 0)) return fail("huber_px must be positive");
  if (max_iterations < 1 || max_iterations > 1000) {
    return fail("max_iterations must be in [1, 1000]");
  }
  if (num_threads < 1 || num_threads > 256) return fail("num_threads must be in [1, 256]");
  if (!(step_tolerance >= 0) || !(function_tolerance >= 0)) {
    return fail("tolerances must be >= 0");
  }
  return true;
}

void PoseOptimizerOptions::VisitFields(FieldVisitor* v) {
  v->Field("huber_px", &huber_px, "Huber width on each pair's residual norm, px");
  v->Field("max_iterations", &max_iterations, "solver iterations per refinement round");
  v->Field("num_threads", &num_threads, "threads of the reference (Ceres) solver");
  v->Field("step_tolerance", &step_tolerance, "fast solver: stop when the step is below this");
  v->Field("function_tolerance", &function_tolerance,
           "fast solver: stop when the relative cost decrease is below this");
}

const char* TerminationName(PoseOptimizerSummary::Termination termination) {
  switch (termination) {
    case PoseOptimizerSummary::Termination::kConverged:
      return "converged";
    case PoseOptimizerSummary::Termination::kMaxIterations:
      return "max-iterations";
    case PoseOptimizerSummary::Termination::kNoObservations:
      return "no-observations";
    case PoseOptimizerSummary::Termination::kFailure:
      return "failure";
  }
  return "unknown";
}

std::string PoseOptimizerSummary::BriefReport() const {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%s solver: %s (%s), %d pairs, %d iterations, cost %.4g -> %.4g px^2, "
                "min Hessian eigenvalue %.3g",
                SolverModeName(mode), TerminationName(termination), message.c_str(),
                num_observations, num_iterations, initial_cost, final_cost,
                degeneracy.min_eigenvalue);
  return buffer;
}

Eigen::Vector2d PoseResiduals(const PoseProblem& problem, const PoseObservation& observation,
                              const Rigid3d& body_from_map, Eigen::Matrix<double, 2, 6>* jacobian) {
  return Residuals(problem, Linearization(problem, body_from_map), observation, jacobian);
}

double PoseCost(const PoseProblem& problem, double huber_px, const Rigid3d& map_from_body) {
  const Linearization at(problem, map_from_body.Inverse());
  double cost = 0.0;
  for (const PoseObservation& observation : problem.observations) {
    const double s = Residuals(problem, at, observation, nullptr).squaredNorm();
    cost += 0.5 * internal::HuberRho(s, huber_px);
  }
  return cost;
}

PoseDegeneracy ComputePoseDegeneracy(const PoseProblem& problem, double huber_px,
                                     const Rigid3d& map_from_body) {
  PoseDegeneracy degeneracy;
  if (problem.observations.empty()) return degeneracy;
  Matrix6d hessian;
  Vector6d gradient;
  internal::BuildSystem(problem, huber_px, map_from_body.Inverse(), &hessian, &gradient);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(hessian);
  degeneracy.min_eigenvalue = eigen.eigenvalues()(0);
  degeneracy.max_eigenvalue = eigen.eigenvalues()(5);
  degeneracy.condition = degeneracy.min_eigenvalue > 0
                             ? degeneracy.max_eigenvalue / degeneracy.min_eigenvalue
                             : std::numeric_limits<double>::infinity();
  degeneracy.weakest_direction = eigen.eigenvectors().col(0);
  // Smallest singular value of the N x 3 matrix D of unit directions = sqrt(min eig(D^T D)).
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const PoseObservation& observation : problem.observations) {
    const Eigen::Vector3d d = observation.p2_in_map - observation.p1_in_map;
    if (d.norm() > 0) scatter += d.normalized() * d.normalized().transpose();
  }
  const double rows = static_cast<double>(problem.observations.size());
  if (rows >= 3) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> scatter_eigen(scatter);
    degeneracy.direction_spread = std::sqrt(std::max(0.0, scatter_eigen.eigenvalues()(0)) / rows);
  }
  return degeneracy;
}

PoseOptimizerSummary OptimizePose(const PoseProblem& problem, const PoseOptimizerOptions& options,
                                  Rigid3d* map_from_body) {
  PoseOptimizerSummary summary;
  summary.mode = options.mode;
  summary.num_observations = static_cast<int>(problem.observations.size());
  if (problem.observations.empty()) {
    summary.termination = PoseOptimizerSummary::Termination::kNoObservations;
    summary.message = "no 2D-3D pairs";
    summary.iterates.push_back({*map_from_body, 0.0});
    return summary;
  }
  std::string error;
  if (!AllFinite(problem) || !options.IsValid(&error) || !(problem.fx > 0 && problem.fy > 0)) {
    summary.termination = PoseOptimizerSummary::Termination::kFailure;
    summary.message = error.empty() ? "non-finite or inconsistent input" : error;
    return summary;
  }
  const Rigid3d start = *map_from_body;
  PoseProblem in_front = problem;
  const int dropped = internal::DropPairsBehindCamera(start.Inverse(), &in_front);
  if (in_front.observations.empty()) {
    summary.termination = PoseOptimizerSummary::Termination::kNoObservations;
    summary.message = "every pair has an endpoint behind the camera";
    summary.dropped_behind = dropped;
    summary.iterates.push_back({*map_from_body, 0.0});
    return summary;
  }
  summary = options.mode == SolverMode::kFast
                ? OptimizePoseFast(in_front, options, map_from_body)
                : internal::OptimizePoseReference(in_front, options, map_from_body);
  summary.dropped_behind = dropped;
  summary.num_observations = static_cast<int>(in_front.observations.size());
  if (!map_from_body->translation.allFinite() || !map_from_body->rotation.coeffs().allFinite()) {
    *map_from_body = start;
    summary.termination = PoseOptimizerSummary::Termination::kFailure;
    summary.message = "the solution is not finite";
  }
  summary.degeneracy = ComputePoseDegeneracy(in_front, options.huber_px, *map_from_body);
  return summary;
}

}  // namespace lineloc::core
