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

// The reference mode (Ceres), in pose_optimizer_ceres.cpp.
PoseOptimizerSummary OptimizePoseReference(const PoseProblem& problem,
                                           const PoseOptimizerOptions& options,
                                           Rigid3d* map_from_body);

}  // namespace lineloc::core::internal
