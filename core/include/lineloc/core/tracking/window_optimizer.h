#pragma once

#include "lineloc/core/rigid3.h"
#include "lineloc/core/tracking/pose_optimizer.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace lineloc::core {

class FieldVisitor;

// The VIO's relative-motion noise (config section `vio`): the error of the relative motion over
// dt seconds is taken as zero-mean with independent axes,
//   sigma_rot^2(dt) = rotation^2 dt,  sigma_trans^2(dt) = translation^2 dt + (velocity dt)^2,
// a random walk plus a velocity error that is constant over a short window. The defaults are those
// of the worse VIO of the stress/hard profiles (translation walk 0.1 m/sqrt(s), velocity error
// 0.05 m/s): over-trusting the VIO biases the window (5x tighter diverged on hard), a looser model
// costs nothing on the default profile (docs/tracking.md).
struct VioNoiseOptions {
  bool in_window = true;  // fast mode: estimate the window poses jointly with these factors;
                          // false: the VIO relative motion is exact (the paper; reference mode)
  double rotation_rad_sqrt_s = 1e-3;
  double translation_m_sqrt_s = 0.1;
  double velocity_m_s = 0.05;
  double min_dt_s = 1e-3;  // a shorter step counts as this long (no infinite weight)
  // The motion prior: sigma of the body's acceleration (m/s^2) in a constant-velocity factor on
  // every three consecutive window frames (SmoothnessFactor); 0 = off. 0.7: the per-axis RMS
  // acceleration of the EuRoC ground truths at 20 Hz is 0.35-1.13 m/s^2 (docs/tracking.md).
  double acceleration_m_s2 = 0.7;

  bool IsValid(std::string* error) const;
  void VisitFields(FieldVisitor* v);
  // Per-axis sigmas [rotation rad x3, translation m x3] of a relative motion over dt seconds.
  Eigen::Matrix<double, 6, 1> Sigma(double dt_s) const;
};

// body_i_from_body_j as the VIO measured it, with the sigma of each tangent axis.
struct RelativeMotionFactor {
  int i = 0, j = 0;  // window frames (indices into WindowProblem::frames)
  Rigid3d body_i_from_body_j;
  Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Ones();
};

// Constant velocity over three consecutive frames a (newest), b, c of the window: the body
// positions p = map_from_body.translation change velocity by
//   e = (p_a - p_b) / dt_ab - (p_b - p_c) / dt_bc   (m/s)
// with sigma = acceleration sigma x (dt_ab + dt_bc) / 2 on each axis. The VIO's relative motion
// carries white noise between frames (a position random walk) while the body moves smoothly: this
// ties the current position to the velocity of the frames before it.
struct SmoothnessFactor {
  int a = 0, b = 1, c = 2;  // window frames, a newest
  double dt_ab = 0.05, dt_bc = 0.05;
  double sigma_m_s = 1.0;
};

// The joint window problem: one unknown map_from_body per frame (frame 0: the current keyframe),
// each frame's own line pairs (frames[n], a PoseProblem with one camera, cam_from_body), tied by
// VIO relative-motion factors. Cost
//   1/2 sum_pairs Huber(|r|^2) + 1/2 sum_factors e^T Sigma^-1 e,
//   e = [Log(R_E); t_E],  E = (body_i_from_body_j^vio)^-1 * body_i_from_map * map_from_body_j.
struct WindowProblem {
  std::vector<PoseProblem> frames;
  std::vector<RelativeMotionFactor> motions;
  std::vector<SmoothnessFactor> smoothness;
};

// Levenberg-Marquardt on the 6F x 6F normal equations (analytic Jacobians, left perturbations
// of body_from_map per frame). In: start poses (one per frame), out: the solution; on failure the
// starts are kept. The summary's iterates, cost and degeneracy are those of frame 0 (degeneracy:
// of every pair seen from frame 0 through the solved relative poses).
PoseOptimizerSummary OptimizeWindow(const WindowProblem& problem,
                                    const PoseOptimizerOptions& options,
                                    std::vector<Rigid3d>* map_from_body);

// Solves H x = b for a symmetric positive definite H with H(i, j) = 0 for |i - j| >
// half_bandwidth (the window: 6 x the farthest pair of frames one factor ties, + 5) by Cholesky
// restricted to the band, O(n w^2). False when a pivot is not positive (the caller then solves
// densely). Exposed for tests.
bool SolveBanded(const Eigen::MatrixXd& h, const Eigen::VectorXd& b, int half_bandwidth,
                 Eigen::VectorXd* x);
// The motion prior's residual e (m/s) at body_from_map (one per window frame). Exposed for tests.
Eigen::Vector3d SmoothnessResidual(const SmoothnessFactor& factor,
                                   const std::vector<Rigid3d>& body_from_map);
// The factor's residual e and (optional) its 6x6 Jacobians in the left-perturbation tangents of
// body_i_from_map and body_j_from_map. Exposed for tests.
Eigen::Matrix<double, 6, 1> RelativeMotionResidual(const RelativeMotionFactor& factor,
                                                   const Rigid3d& body_i_from_map,
                                                   const Rigid3d& body_j_from_map,
                                                   Eigen::Matrix<double, 6, 6>* jacobian_i,
                                                   Eigen::Matrix<double, 6, 6>* jacobian_j);

}  // namespace lineloc::core
