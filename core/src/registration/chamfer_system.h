#pragma once

// The truncated directional chamfer cost of a pose and its Levenberg-Marquardt stage, shared by
// the chamfer alignment and the translation hypotheses.

#include "lineloc/core/registration/registration.h"

#include "map_samples.h"
#include <Eigen/Core>

#include <vector>

namespace lineloc::core::internal {

// The truncated cost of a pose and, when asked, its Gauss-Newton system in the left
// perturbation cam_from_map <- (Exp(w), v) * cam_from_map, tangent [w, v].
struct ChamferSystem {
  double cost = 0.0;  // sum of min(d, tau)^2 over the samples in view, tau^2 for the rest
  int in_view = 0, inliers = 0;
  double inlier_sq = 0.0;
  Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
};

ChamferSystem Evaluate(const std::vector<MapSample>& samples, const Camera& camera,
                       const LineDistanceField& field, const Rigid3d& cam_from_map, double tau,
                       double near, bool with_system);

// (Exp(step.head<3>()), step.tail<3>()) * cam_from_map.
Rigid3d ApplyStep(const Eigen::Matrix<double, 6, 1>& step, const Rigid3d& cam_from_map);

// Levenberg-Marquardt on the truncated cost at one truncation; returns the iterations used.
int AlignStage(const std::vector<MapSample>& samples, const Camera& camera,
               const LineDistanceField& field, double tau, const ChamferAlignmentOptions& options,
               Rigid3d* cam_from_map);

}  // namespace lineloc::core::internal
