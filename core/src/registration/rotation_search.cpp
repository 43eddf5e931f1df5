// Grid search over camera rotations about the start pose, scored on the line distance field.
#include "rotation_search.h"

#include <chrono>

namespace lineloc::core::internal {
namespace {

// sum(max(0, 1 - d / tau)) over the samples (camera frame at the start) rotated by q.
double Score(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& dirs,
             const Camera& camera, const LineDistanceField& field, const Eigen::Matrix3d& q,
             double tau, double near) {
  double score = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d u;
    double direction_deg = 0.0, d = 0.0;
    if (!ProjectSample(camera, q * points[i], q * dirs[i], near, &u, &direction_deg)) continue;
    if (!field.InFootprint(u) || !field.Distance(u, direction_deg, &d)) continue;
    if (d < tau) score += 1.0 - d / tau;
  }
  return score;
}

}  // namespace

void SearchRotation(const LineMap& map, const Camera& camera, const LineDistanceField& field,
                    const ChamferAlignmentOptions& options, Rigid3d* cam_from_map,
                    ChamferAlignmentSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<MapSample> samples =
      SampleMapLines(map, camera, *cam_from_map, options.search_sample_spacing_px, options);
  std::vector<Eigen::Vector3d> points, dirs;
  const Eigen::Matrix3d r = cam_from_map->RotationMatrix();
  for (const MapSample& s : samples) {
    points.push_back(*cam_from_map * s.p_in_map);
    dirs.push_back(r * s.direction_in_map);
  }
  const double tau = options.search_truncation_px, near = options.near_plane_m;
  Eigen::Vector3d best = Eigen::Vector3d::Zero();  // axis-angle, radians
  double best_score = Score(points, dirs, camera, field, Eigen::Matrix3d::Identity(), tau, near);
  summary->search_start_score = best_score;
  double step = options.search_step_deg * kDegToRad;
  int half = static_cast<int>(std::round(options.search_range_deg / options.search_step_deg));
  for (int level = 0; level <= options.search_refine_levels; ++level) {
    const Eigen::Vector3d centre = best;
    for (int ix = -half; ix <= half; ++ix) {
      for (int iy = -half; iy <= half; ++iy) {
        for (int iz = -half; iz <= half; ++iz) {
          const Eigen::Vector3d w = centre + step * Eigen::Vector3d(ix, iy, iz);
          const double score = Score(points, dirs, camera, field,
                                     QuaternionFromAxisAngle(w).toRotationMatrix(), tau, near);
          if (score > best_score) {
            best_score = score;
            best = w;
          }
        }
      }
    }
    step /= 3.0;
    half = 2;
  }
  summary->search_best_score = best_score;
  summary->search_rotation_deg = best.norm() * kRadToDeg;
  *cam_from_map = Rigid3d(QuaternionFromAxisAngle(best), Eigen::Vector3d::Zero()) * *cam_from_map;
  summary->search_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace lineloc::core::internal
