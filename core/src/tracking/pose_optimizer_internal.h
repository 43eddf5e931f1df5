#pragma once

#include "lineloc/core/tracking/pose_optimizer.h"

namespace lineloc::core::internal {

// Huber of the squared residual norm s with width delta, as ceres::HuberLoss: rho(s) = s for
// s <= delta^2, else 2 delta sqrt(s) - delta^2; and its derivative rho'(s) (the IRLS weight).
inline double HuberRho(double s, double delta) {
  return s <= delta * delta ? s : 2.0 * delta * std::sqrt(s) - delta * delta;
}
inline double HuberWeight(double s, double delta) {
  return s <= delta * delta ? 1.0 : delta / std::sqrt(s);
}

// A map endpoint closer to the camera plane than this (or behind it) has no residual: a step that
// takes one there has an infinite cost; pairs already there at the start are dropped.
constexpr double kMinDepthM = 1e-3;
// Drops the pairs with an endpoint behind (or on) the camera plane of their frame at
// body_from_map; returns how many.
int DropPairsBehindCamera(const Rigid3d& body_from_map, PoseProblem* problem);

// Robust Gauss-Newton system H = sum w J^T J, g = sum w J^T r at body_from_map (the tangent of
// PoseResiduals); returns the cost 1/2 sum Huber(|r|^2).
double BuildSystem(const PoseProblem& problem, double huber_px, const Rigid3d& body_from_map,
                   Eigen::Matrix<double, 6, 6>* hessian, Eigen::Matrix<double, 6, 1>* gradient);

// The reference mode (Ceres), in pose_optimizer_ceres.cpp.
PoseOptimizerSummary OptimizePoseReference(const PoseProblem& problem,
                                           const PoseOptimizerOptions& options,
                                           Rigid3d* map_from_body);

}  // namespace lineloc::core::internal
