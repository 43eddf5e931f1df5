#include "lineloc/core/projection.h"

namespace lineloc::core {

std::optional<ProjectedSegment> ProjectSegmentClipped(const Camera& camera,
                                                      const Rigid3d& cam_from_map,
                                                      const Segment3d& segment_in_map,
                                                      double near_m) {
  Eigen::Vector3d a = cam_from_map * segment_in_map.p1, b = cam_from_map * segment_in_map.p2;
  if (a.z() < near_m && b.z() < near_m) return std::nullopt;
  ProjectedSegment out;
  out.clipped = a.z() < near_m || b.z() < near_m;
  // At most one end is behind the plane here, so z_b - z_a is non-zero where it is divided by.
  if (a.z() < near_m) a = a + (b - a) * ((near_m - a.z()) / (b.z() - a.z()));
  if (b.z() < near_m) b = b + (a - b) * ((near_m - b.z()) / (a.z() - b.z()));
  out.pixels = Segment2d(camera.UndistortedPixelFromCam(a), camera.UndistortedPixelFromCam(b));
  return out;
}

std::optional<Eigen::Vector2d> ProjectPoint(const Camera& camera, const Rigid3d& cam_from_map,
                                            const Eigen::Vector3d& p_in_map, double near_m) {
  const Eigen::Vector3d p = cam_from_map * p_in_map;
  if (p.z() < near_m) return std::nullopt;
  return camera.UndistortedPixelFromCam(p);
}

std::optional<Rigid3d> GroundTruthAt(const Trajectory& groundtruth, double t) {
  constexpr double kMaxInterpolationGapS = 0.5, kMaxOffsetS = 0.05;
  if (auto pose = groundtruth.Interpolated(t, kMaxInterpolationGapS)) return pose;
  if (auto pose = groundtruth.AtOrBefore(t, kMaxOffsetS)) return pose;
  const int nearest = groundtruth.NearestIndex(t, kMaxOffsetS);
  if (nearest >= 0) return groundtruth.poses[nearest].pose;
  return std::nullopt;
}

}  // namespace lineloc::core
