// Translation hypotheses with compensating rotations, aligned on sparse samples and scored.
#include "translation_hypotheses.h"

#include "chamfer_system.h"
#include "map_samples.h"
#include <Eigen/Dense>

#include <chrono>

namespace lineloc::core::internal {
namespace {

// The 3x3 matrix C with w = C v the rotation (left perturbation, camera frame) that best cancels
// the image motion of the translation v: with J = [J_w, J_v] the 2x6 Jacobian of a sample's
// pixel, w minimises sum |J_w w + J_v v|^2, so C = -(sum J_w^T J_w)^-1 (sum J_w^T J_v). Zero when
// too few samples are in front of the camera.
Eigen::Matrix3d CompensatingRotation(const std::vector<MapSample>& samples, const Camera& camera,
                                     const Rigid3d& cam_from_map, double near) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero(), b = Eigen::Matrix3d::Zero();
  int used = 0;
  for (const MapSample& s : samples) {
    const Eigen::Vector3d p = cam_from_map * s.p_in_map;
    if (p.z() < near) continue;
    Eigen::Matrix<double, 2, 3> j_proj;
    j_proj << camera.fx / p.z(), 0, -camera.fx * p.x() / (p.z() * p.z()), 0, camera.fy / p.z(),
        -camera.fy * p.y() / (p.z() * p.z());
    Eigen::Matrix3d skew;  // d(w x p)/dw = -[p]x
    skew << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;
    const Eigen::Matrix<double, 2, 3> j_w = j_proj * skew;
    a += j_w.transpose() * j_w;
    b += j_w.transpose() * j_proj;  // d p / d v = I
    ++used;
  }
  if (used < 12) return Eigen::Matrix3d::Zero();
  return -a.ldlt().solve(b);
}

// The camera-frame point shifts v of the grid: (2n+1)^2 lateral (x, y) offsets, times 2n+1
// along the optical axis when `depth` is set; the zero shift first.
std::vector<Eigen::Vector3d> ShiftGrid(double shift_m, int n, bool depth) {
  std::vector<Eigen::Vector3d> shifts = {Eigen::Vector3d::Zero()};
  const int nz = depth ? n : 0;
  for (int ix = -n; ix <= n; ++ix) {
    for (int iy = -n; iy <= n; ++iy) {
      for (int iz = -nz; iz <= nz; ++iz) {
        if (ix != 0 || iy != 0 || iz != 0) shifts.push_back(shift_m * Eigen::Vector3d(ix, iy, iz));
      }
    }
  }
  return shifts;
}

}  // namespace

void SelectTranslationHypothesis(const LineMap& map, const Camera& camera,
                                 const LineDistanceField& field,
                                 const ChamferAlignmentOptions& options, Rigid3d* cam_from_map,
                                 ChamferAlignmentSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  const double near = options.near_plane_m;
  const std::vector<MapSample> samples =
      SampleMapLines(map, camera, *cam_from_map, options.search_sample_spacing_px, options);
  const Eigen::Matrix3d compensation = CompensatingRotation(samples, camera, *cam_from_map, near);
  const std::vector<Eigen::Vector3d> shifts =
      ShiftGrid(options.hypothesis_shift_m, options.hypothesis_steps, options.hypothesis_depth);
  double best_cost = 0.0;
  Rigid3d best = *cam_from_map;
  for (size_t i = 0; i < shifts.size(); ++i) {
    Eigen::Matrix<double, 6, 1> step;
    step << compensation * shifts[i], shifts[i];
    Rigid3d pose = ApplyStep(step, *cam_from_map);
    for (double tau = options.start_truncation_px; tau >= options.end_truncation_px - 1e-9;
         tau *= options.truncation_shrink) {
      AlignStage(samples, camera, field, tau, options, &pose);
      if (options.truncation_shrink >= 1.0) break;
    }
    // The same samples for every hypothesis, so the costs compare.
    const double cost =
        Evaluate(samples, camera, field, pose, options.search_truncation_px, near, false).cost;
    if (i == 0 || cost < best_cost) {
      best_cost = cost;
      best = pose;
      summary->hypothesis_chosen = static_cast<int>(i);
      summary->hypothesis_shift_m = shifts[i].norm();
    }
  }
  *cam_from_map = best;
  summary->hypotheses = static_cast<int>(shifts.size());
  summary->hypothesis_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace lineloc::core::internal
