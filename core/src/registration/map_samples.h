#pragma once

// Points sampled along the map lines a camera sees, shared by the chamfer alignment and the
// rotation search.

#include "lineloc/core/registration/registration.h"

#include <vector>

namespace lineloc::core::internal {

// A point on a map line, with the line's direction (both map frame).
struct MapSample {
  Eigen::Vector3d p_in_map;
  Eigen::Vector3d direction_in_map;
};

// Samples along every map line in front of the camera whose projection meets the field area,
// spaced about `spacing_px` apart at the pose cam_from_map.
std::vector<MapSample> SampleMapLines(const LineMap& map, const Camera& camera,
                                      const Rigid3d& cam_from_map, double spacing_px,
                                      const ChamferAlignmentOptions& options);

// A sample seen from a pose: undistorted pixel and projected direction (degrees). False when it
// is behind the near plane.
inline bool ProjectSample(const Camera& camera, const Eigen::Vector3d& p_in_cam,
                          const Eigen::Vector3d& direction_in_cam, double near,
                          Eigen::Vector2d* pixel, double* direction_deg) {
  const Eigen::Vector3d q = p_in_cam + 0.05 * direction_in_cam;
  if (p_in_cam.z() < near || q.z() < near) return false;
  *pixel = camera.UndistortedPixelFromCam(p_in_cam);
  const Eigen::Vector2d du = camera.UndistortedPixelFromCam(q) - *pixel;
  *direction_deg = std::atan2(du.y(), du.x()) * kRadToDeg;
  return true;
}

}  // namespace lineloc::core::internal
