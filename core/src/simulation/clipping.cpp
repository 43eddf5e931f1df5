// Exact view clipping of map segments: the near plane in 3D, then the image rectangle in 2D.
#include <algorithm>

#include "lineloc/core/simulation.h"
#include "simulation_internal.h"

namespace lineloc::core {
namespace internal {

// Liang-Barsky: parameters [t0, t1] of p(t) = a + t (b - a), t in [0, 1], inside the box.
bool ClipToRectangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width,
                     double height, double* t0, double* t1) {
  const Eigen::Vector2d d = b - a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x(), width - a.x(), a.y(), height - a.y()};
  *t0 = 0.0;
  *t1 = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      *t0 = std::max(*t0, r);
    } else {
      *t1 = std::min(*t1, r);
    }
    if (*t0 > *t1) return false;
  }
  return true;
}

std::optional<Segment2d> ClipSegment2d(const Segment2d& s, double width, double height) {
  double t0 = 0, t1 = 1;
  if (!ClipToRectangle(s.p1, s.p2, width, height, &t0, &t1)) return std::nullopt;
  const Eigen::Vector2d d = s.p2 - s.p1;
  return Segment2d(s.p1 + t0 * d, s.p1 + t1 * d);
}

}  // namespace internal

// With A, B the endpoints in the camera, X(s) = (1 - s) A + s B projects to
// u(s) = u_A + lambda(s) (u_B - u_A) with lambda = s z_B / ((1 - s) z_A + s z_B); the inverse,
// s = lambda z_A / ((1 - lambda) z_B + lambda z_A), maps the 2D clip back onto the 3D segment.
std::optional<ClippedLine> ClipSegmentToView(const Segment3d& segment, const Rigid3d& cam_from_map,
                                             const Camera& camera, double near_plane_m) {
  Eigen::Vector3d a = cam_from_map * segment.p1, b = cam_from_map * segment.p2;
  if (a.z() <= near_plane_m && b.z() <= near_plane_m) return std::nullopt;
  double s0 = 0.0, s1 = 1.0;  // the part in front of the near plane, along the map segment
  if (a.z() < near_plane_m) s0 = (near_plane_m - a.z()) / (b.z() - a.z());
  if (b.z() < near_plane_m) s1 = (near_plane_m - a.z()) / (b.z() - a.z());
  const Eigen::Vector3d a_near = a + s0 * (b - a), b_near = a + s1 * (b - a);
  const Eigen::Vector2d ua = camera.UndistortedPixelFromCam(a_near);
  const Eigen::Vector2d ub = camera.UndistortedPixelFromCam(b_near);
  double l0 = 0, l1 = 1;
  if (!internal::ClipToRectangle(ua, ub, camera.width, camera.height, &l0, &l1)) return std::nullopt;
  auto to_s = [&](double lambda) {
    const double za = a_near.z(), zb = b_near.z();
    return lambda * za / ((1.0 - lambda) * zb + lambda * za);
  };
  const Eigen::Vector3d seg_a = a_near + to_s(l0) * (b_near - a_near);
  const Eigen::Vector3d seg_b = a_near + to_s(l1) * (b_near - a_near);
  const Rigid3d map_from_cam = cam_from_map.Inverse();
  ClippedLine clipped;
  clipped.visible_in_map = Segment3d(map_from_cam * seg_a, map_from_cam * seg_b);
  clipped.pixels = Segment2d(ua + l0 * (ub - ua), ua + l1 * (ub - ua));
  return clipped;
}

}  // namespace lineloc::core
