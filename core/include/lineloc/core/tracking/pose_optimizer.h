#pragma once

#include "lineloc/core/camera.h"
#include "lineloc/core/options.h"
#include "lineloc/core/rigid3.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace lineloc::core {

class FieldVisitor;

enum class SolverMode {
  kFast,       // hand-written Levenberg-Marquardt, analytic Jacobians on SO(3) x R^3
  kReference,  // the original configuration: Ceres autodiff, quaternion manifold, SPARSE_SCHUR
};
inline constexpr EnumName<SolverMode> kSolverModeNames[] = {{SolverMode::kFast, "fast"},
                                                            {SolverMode::kReference, "reference"}};
inline const char* SolverModeName(SolverMode mode) { return NameOf(kSolverModeNames, mode); }
// "fast" or "reference"; false for anything else.
inline bool ParseSolverMode(const std::string& text, SolverMode* mode) {
  return ParseEnum(kSolverModeNames, text, mode);
}

// One 2D-3D line pair of a window frame: the observed infinite line and the map segment.
struct PoseObservation {
  int frame = 0;         // index into PoseProblem::cam_from_current_body
  Eigen::Vector3d line;  // a u + b v + c = 0 in undistorted px, a^2 + b^2 = 1
  Eigen::Vector3d p1_in_map, p2_in_map;
};

// The window problem: the unknown is map_from_body of the current frame t. Window frame n sees
// the map through cam_n_from_map = cam_from_current_body[n] * body_from_map, where
// cam_from_current_body[n] = cam_from_body * body_n_from_body_t (VIO relative motion); n = 0 is
// usually the current frame itself.
struct PoseProblem {
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pinhole of undistorted pixels
  std::vector<Rigid3d> cam_from_current_body;
  std::vector<PoseObservation> observations;

  void SetIntrinsics(const Camera& camera);
};

struct PoseOptimizerOptions {
  SolverMode mode = SolverMode::kFast;
  double huber_px = 3.0;  // Huber width on the pair's residual norm, px (Ceres HuberLoss(3))
  int max_iterations = 30;
  int num_threads = 2;  // reference mode only
  // Fast mode stops when the step is below this (radians / metres) or the relative cost
  // decrease is below function_tolerance.
  double step_tolerance = 1e-10;
  double function_tolerance = 1e-12;

  bool IsValid(std::string* error) const;
  void VisitFields(FieldVisitor* v);
};

// How well the pose is constrained: the 6x6 Gauss-Newton Hessian J^T W J of the robust cost at the
// solution, in the tangent [rotation (rad), translation (m)] of body_from_map.
struct PoseDegeneracy {
  double min_eigenvalue = 0.0;
  double max_eigenvalue = 0.0;
  double condition = 0.0;  // max / min eigenvalue (infinity when singular)
  Eigen::Matrix<double, 6, 1> weakest_direction = Eigen::Matrix<double, 6, 1>::Zero();
  // Smallest singular value of the matched 3D directions (rows, unit), divided by sqrt(rows):
  // near 0 when all matched lines are parallel (the original code's `computedistribution`).
  double direction_spread = 0.0;
};

struct PoseIterate {
  Rigid3d map_from_body;
  double cost = 0.0;  // 1/2 sum of Huber(|r|^2), px^2
};

struct PoseOptimizerSummary {
  enum class Termination { kConverged, kMaxIterations, kNoObservations, kFailure };
  SolverMode mode = SolverMode::kFast;
  Termination termination = Termination::kFailure;
  std::string message;
  int num_observations = 0;
  int num_iterations = 0;  // accepted steps: iterates.size() - 1
  int dropped_behind = 0;  // pairs left out: an endpoint behind the camera at the start
  double initial_cost = 0.0;
  double final_cost = 0.0;
  std::vector<PoseIterate> iterates;  // the start, then the pose after each iteration
  PoseDegeneracy degeneracy;

  bool IsSolutionUsable() const {
    return termination == Termination::kConverged || termination == Termination::kMaxIterations;
  }
  std::string BriefReport() const;
};
const char* TerminationName(PoseOptimizerSummary::Termination termination);

// Minimises over map_from_body (in: start, out: solution) the robust cost of both endpoint
// residuals of every observation. Never aborts on bad data: a failure is reported in the summary
// and leaves map_from_body at the start. A pair with an endpoint behind (or on) the camera plane
// at the start is dropped (summary.dropped_behind); a step that takes one there is rejected; a
// non-finite cost is a failure, never "converged".
PoseOptimizerSummary OptimizePose(const PoseProblem& problem, const PoseOptimizerOptions& options,
                                  Rigid3d* map_from_body);

// The residuals of one observation at body_from_map, and (optional) their 2x6 Jacobian in the
// tangent [d_theta, d_t] of the left perturbation body_from_map <- (Exp(d_theta), d_t) *
// body_from_map. Exposed for tests and the GUI.
Eigen::Vector2d PoseResiduals(const PoseProblem& problem, const PoseObservation& observation,
                              const Rigid3d& body_from_map,
                              Eigen::Matrix<double, 2, 6>* jacobian = nullptr);
// The robust cost and the degeneracy measure at map_from_body.
double PoseCost(const PoseProblem& problem, double huber_px, const Rigid3d& map_from_body);
PoseDegeneracy ComputePoseDegeneracy(const PoseProblem& problem, double huber_px,
                                     const Rigid3d& map_from_body);

}  // namespace lineloc::core
