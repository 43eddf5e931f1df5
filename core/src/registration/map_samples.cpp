// Sampling of the map lines in view.
#include "map_samples.h"

#include <algorithm>
#include <cmath>

namespace lineloc::core::internal {

std::vector<MapSample> SampleMapLines(const LineMap& map, const Camera& camera,
                                      const Rigid3d& cam_from_map, double spacing_px,
                                      const ChamferAlignmentOptions& options) {
  std::vector<MapSample> samples;
  const double near = options.near_plane_m;
  for (const Segment3d& s : map.segments) {
    Eigen::Vector3d a = cam_from_map * s.p1, b = cam_from_map * s.p2;
    if (a.z() < near && b.z() < near) continue;
    // Clip to the near plane in 3D (camera frame), then map back.
    if (a.z() < near) a = b + (a - b) * (b.z() - near) / (b.z() - a.z());
    if (b.z() < near) b = a + (b - a) * (a.z() - near) / (a.z() - b.z());
    const Eigen::Vector2d ua = camera.UndistortedPixelFromCam(a);
    const Eigen::Vector2d ub = camera.UndistortedPixelFromCam(b);
    const double margin = options.field_margin_px;
    if (std::max(ua.x(), ub.x()) < -margin || std::min(ua.x(), ub.x()) > camera.width + margin ||
        std::max(ua.y(), ub.y()) < -margin || std::min(ua.y(), ub.y()) > camera.height + margin) {
      continue;
    }
    const int n = std::clamp(static_cast<int>(std::ceil((ua - ub).norm() / spacing_px)), 2, 400);
    const Rigid3d map_from_cam = cam_from_map.Inverse();
    const Eigen::Vector3d a_map = map_from_cam * a, b_map = map_from_cam * b;
    const Eigen::Vector3d direction = (b_map - a_map).normalized();
    for (int k = 0; k < n; ++k) {
      const double t = (k + 0.5) / n;
      samples.push_back({(1 - t) * a_map + t * b_map, direction});
    }
  }
  return samples;
}

}  // namespace lineloc::core::internal
