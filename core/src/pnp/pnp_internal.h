#pragma once

#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/tracking/pose_optimizer.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace lineloc::core::internal {

// The pairs in undistorted pixels, as the solver uses them. Pair index i < points.size() is a
// point pair, else line pair i - points.size().
struct PnpProblem {
  Camera camera;
  std::vector<Eigen::Vector3d> points_in_map;
  std::vector<Eigen::Vector2d> pixels;      // undistorted
  std::vector<Eigen::Vector2d> raw_pixels;  // as labelled, for the reported errors
  PoseProblem lines;                        // one frame (cam_from_current_body = identity)
  std::vector<Segment2d> segments;          // undistorted drawn segments, per line pair

  int num_points() const { return static_cast<int>(points_in_map.size()); }
  int size() const { return num_points() + static_cast<int>(lines.observations.size()); }
};

PnpProblem MakePnpProblem(const PointPairSet& pairs, const Camera& camera);

// Residuals (2, px) of pair i at cam_from_map and their 2x6 Jacobian in the left perturbation
// [d_theta, d_t] of cam_from_map. False when a point lies behind the camera (z <= 1e-6).
bool PairResiduals(const PnpProblem& problem, int i, const Rigid3d& cam_from_map,
                   Eigen::Vector2d* r, Eigen::Matrix<double, 2, 6>* jacobian);
// The reported error of pair i: raw-pixel distance for a point, RMS line distance for a line;
// infinity behind the camera.
double PairError(const PnpProblem& problem, int i, const Rigid3d& cam_from_map);
// True when pair i lies in front of the camera; a line pair's projected map segment must also
// overlap the drawn segment (rules out mirrored solutions that fit the infinite lines).
bool PairPlausible(const PnpProblem& problem, int i, const Rigid3d& cam_from_map);

struct JointFit {
  Rigid3d cam_from_map;
  double cost = 0.0;  // 1/2 sum rho(|r|^2) over the used pairs, px^2
  Eigen::Matrix<double, 6, 6> hessian = Eigen::Matrix<double, 6, 6>::Zero();  // J^T W J
  bool ok = false;
};

// Levenberg-Marquardt on the pairs flagged in `use` (all when empty), Huber width huber_px
// (0: plain least squares), from `start`.
JointFit RefineJoint(const PnpProblem& problem, const std::vector<bool>& use, const Rigid3d& start,
                     double huber_px, int max_iterations);

// Given the rotation of cam_from_map, the translation minimising the algebraic point and line
// constraints: [m]x (R X + t) = 0 for a point with ray m, n . (R P + t) = 0 for a line end with
// image-plane normal n = K^T l. False when fewer than 3 independent constraints exist.
bool TranslationForRotation(const PnpProblem& problem, const std::vector<bool>& use,
                            const Eigen::Quaterniond& cam_from_map_rotation,
                            Eigen::Vector3d* translation);

// Sets summary->degeneracy (+ detail, hessian_condition) from the inliers' 3D geometry at the
// fit; alternatives already in the summary make it kAmbiguous.
void AssessDegeneracy(const PnpProblem& problem, const std::vector<bool>& inliers,
                      const JointFit& fit, PnpSummary* summary);

// Hard degeneracies (an error, not a warning): "" when none. DegenerateImageSpread: the pairs'
// pixels (points, segment ends) lie within kMinPixelSpreadPx RMS of one spot, which any camera
// far enough away fits. DegenerateDistance: the fit puts the camera more than
// kMaxDistanceOverSpread times the 3D points' RMS spread from their centroid.
constexpr double kMinPixelSpreadPx = 3.0;
constexpr double kMaxDistanceOverSpread = 1e4;
std::string DegenerateImageSpread(const PnpProblem& problem);
std::string DegenerateDistance(const PnpProblem& problem, const Rigid3d& cam_from_map);

// Deterministic samples of SO(3) (uniform quaternions, fixed seed).
std::vector<Eigen::Quaterniond> SampleRotations(int count);

}  // namespace lineloc::core::internal
