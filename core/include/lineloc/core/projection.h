#pragma once

// The one projection of the project: map lines into a camera's undistorted image, clipped at a
// near plane, and the frame compositions every caller needs (body, camera, map). The tracker's
// visibility step, the GUI's image view, `lineloc render --view image` and `lineloc pnp` all
// project through these.

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/rigid3.h"
#include "lineloc/core/trajectory.h"

#include <optional>

namespace lineloc::core {

// Near plane of drawn projections, metres in the camera frame (the visibility step's default).
inline constexpr double kProjectionNearPlaneM = 0.1;

// cam_from_map of a body pose in the map and the body-camera extrinsics.
inline Rigid3d CamFromMap(const Rigid3d& map_from_body, const Rigid3d& body_from_cam) {
  return (map_from_body * body_from_cam).Inverse();
}
// map_from_body of a camera pose cam_from_map; inverse of CamFromMap.
inline Rigid3d MapFromBody(const Rigid3d& cam_from_map, const Rigid3d& body_from_cam) {
  return cam_from_map.Inverse() * body_from_cam.Inverse();
}

struct ProjectedSegment {
  Segment2d pixels;      // undistorted pixels of the (clipped) ends, p1 from p1
  bool clipped = false;  // an end lay behind the near plane and was moved onto it
};

// The part of `segment_in_map` with depth z >= near_m in the camera frame, projected to
// undistorted pixels; nullopt when the whole segment lies behind the near plane. The clipped end
// is the segment's intersection with the plane z = near_m: p = a + (b - a) (near - z_a) / (z_b -
// z_a), exact in 3D (a pinhole maps 3D segments to 2D segments, so clipping before projecting
// keeps the image line right). No clipping at the image border: callers cull as they need.
std::optional<ProjectedSegment> ProjectSegmentClipped(const Camera& camera,
                                                      const Rigid3d& cam_from_map,
                                                      const Segment3d& segment_in_map,
                                                      double near_m = kProjectionNearPlaneM);
// Undistorted pixel of a map point, nullopt when it lies behind the near plane.
std::optional<Eigen::Vector2d> ProjectPoint(const Camera& camera, const Rigid3d& cam_from_map,
                                            const Eigen::Vector3d& p_in_map,
                                            double near_m = kProjectionNearPlaneM);

// The ground-truth body pose at time t, one rule for the whole project: interpolated within a
// 0.5 s gap, else the last pose at or before t within 50 ms, else the nearest within 50 ms (the
// sequence's first image may precede the first ground-truth row by a few ms).
std::optional<Rigid3d> GroundTruthAt(const Trajectory& groundtruth, double t);

}  // namespace lineloc::core
