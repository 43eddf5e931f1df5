#include "lineloc/core/tracking/visibility.h"

#include "lineloc/core/options.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace lineloc::core {
namespace {

// The visible part of a camera-frame segment p(s) = a + s (b - a), s in [0, 1], as [s_min, s_max].
struct Interval {
  double s_min = 0.0, s_max = 1.0;
  bool empty() const { return !(s_min < s_max); }
};

// Liang-Barsky against the five half-spaces n . p + offset >= 0 of the frustum: z >= near and
// u >= -m, u <= w + m, v >= -m, v <= h + m written as planes through the camera centre, e.g.
// u >= -m  <=>  fx x + (cx + m) z >= 0 for z > 0. Exact in 3D: the pinhole projection maps
// segments to segments, so clipping in 3D is clipping in the image.
Interval ClipExact(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Camera& camera,
                   const VisibilityOptions& options) {
  const double m = options.image_margin_px;
  const double w = camera.width, h = camera.height;
  const std::array<Eigen::Vector4d, 5> planes = {
      Eigen::Vector4d(0, 0, 1, -options.near_plane_m),
      Eigen::Vector4d(camera.fx, 0, camera.cx + m, 0),
      Eigen::Vector4d(-camera.fx, 0, w + m - camera.cx, 0),
      Eigen::Vector4d(0, camera.fy, camera.cy + m, 0),
      Eigen::Vector4d(0, -camera.fy, h + m - camera.cy, 0),
  };
  Interval interval;
  for (const Eigen::Vector4d& plane : planes) {
    const double fa = plane.head<3>().dot(a) + plane.w();
    const double fb = plane.head<3>().dot(b) + plane.w();
    if (fa < 0 && fb < 0) return {1.0, 0.0};
    if (fa < 0) interval.s_min = std::max(interval.s_min, fa / (fa - fb));
    if (fb < 0) interval.s_max = std::min(interval.s_max, fa / (fa - fb));
    if (interval.empty()) return interval;
  }
  return interval;
}

bool InView(const Eigen::Vector3d& p_in_cam, const Camera& camera,
            const VisibilityOptions& options) {
  return p_in_cam.z() > options.near_plane_m &&
         camera.InImage(camera.UndistortedPixelFromCam(p_in_cam), options.image_margin_px);
}

// The original code: both endpoints in view -> kept; one in view -> step from it towards the other
// in `fixed_step` fractions while the point stays in view, and end one step before leaving;
// both out -> dropped.
Interval ClipFixedStep(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Camera& camera,
                       const VisibilityOptions& options) {
  const bool a_in = InView(a, camera, options);
  const bool b_in = InView(b, camera, options);
  if (a_in && b_in) return {0.0, 1.0};
  if (!a_in && !b_in) return {1.0, 0.0};
  const Eigen::Vector3d& inside = a_in ? a : b;
  const Eigen::Vector3d direction = (a_in ? b : a) - inside;
  double t = options.fixed_step;
  while (t <= 1.0 && InView(inside + t * direction, camera, options)) t += options.fixed_step;
  const double reach = t - options.fixed_step;
  return a_in ? Interval{0.0, reach} : Interval{1.0 - reach, 1.0};
}

}  // namespace

bool VisibilityOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = std::string("visibility: ") + what;
    return false;
  };
  if (!(near_plane_m > 0)) return fail("near_plane_m must be positive");
  if (!(image_margin_px >= 0 && image_margin_px <= 10000)) {
    return fail("image_margin_px must be in [0, 10000]");
  }
  if (!(min_projected_length_px >= 0)) return fail("min_projected_length_px must be >= 0");
  // The stepped clipping walks 1 / fixed_step points per segment end.
  if (!(fixed_step >= 1e-3 && fixed_step <= 1)) return fail("fixed_step must be in [0.001, 1]");
  return true;
}

void VisibilityOptions::VisitFields(FieldVisitor* v) {
  v->Field("near_plane_m", &near_plane_m, "near plane: minimum depth in the camera frame, metres");
  v->Field("image_margin_px", &image_margin_px,
           "the visible rectangle extends this far beyond the image borders, undistorted px");
  v->Field("min_projected_length_px", &min_projected_length_px,
           "visible parts projecting shorter than this are culled, px");
  v->Field("fixed_step_clipping", &fixed_step_clipping,
           "the original code's stepped clipping instead of exact clipping (reference mode)");
  v->Field("fixed_step", &fixed_step, "step of the stepped clipping, fraction of the segment");
}

const char* VisibleLineStateName(VisibleLine::State state) {
  switch (state) {
    case VisibleLine::kKept:
      return "kept";
    case VisibleLine::kClipped:
      return "clipped";
    case VisibleLine::kCulled:
      return "culled";
  }
  return "unknown";
}

void ComputeVisibleLines(const LineMap& map, const Camera& camera, const Rigid3d& cam_from_map,
                         const VisibilityOptions& options, std::vector<VisibleLine>* lines) {
  lines->resize(map.size());
  const Eigen::Matrix3d rotation = cam_from_map.RotationMatrix();
  for (size_t i = 0; i < map.size(); ++i) {
    const Segment3d& segment = map.segments[i];
    VisibleLine& line = (*lines)[i];
    line.map_id = static_cast<int>(i);
    line.clipped_in_map = segment;
    line.projected = Segment2d();
    line.state = VisibleLine::kCulled;
    const Eigen::Vector3d a = rotation * segment.p1 + cam_from_map.translation;
    const Eigen::Vector3d b = rotation * segment.p2 + cam_from_map.translation;
    const Interval interval = options.fixed_step_clipping ? ClipFixedStep(a, b, camera, options)
                                                          : ClipExact(a, b, camera, options);
    if (interval.empty()) continue;
    const Eigen::Vector3d ca = a + interval.s_min * (b - a);
    const Eigen::Vector3d cb = a + interval.s_max * (b - a);
    const Segment2d projected(camera.UndistortedPixelFromCam(ca),
                              camera.UndistortedPixelFromCam(cb));
    if (projected.Length() < options.min_projected_length_px) continue;
    const Eigen::Vector3d d = segment.p2 - segment.p1;
    line.clipped_in_map =
        Segment3d(segment.p1 + interval.s_min * d, segment.p1 + interval.s_max * d);
    line.projected = projected;
    const bool whole = interval.s_min <= 0.0 && interval.s_max >= 1.0;
    line.state = whole ? VisibleLine::kKept : VisibleLine::kClipped;
  }
}

VisibilityCounts CountVisibility(const std::vector<VisibleLine>& lines) {
  VisibilityCounts counts;
  for (const VisibleLine& line : lines) {
    if (line.state == VisibleLine::kKept) ++counts.kept;
    if (line.state == VisibleLine::kClipped) ++counts.clipped;
    if (line.state == VisibleLine::kCulled) ++counts.culled;
  }
  return counts;
}

}  // namespace lineloc::core
