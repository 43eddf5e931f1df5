#pragma once

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/rigid3.h"

#include <string>
#include <vector>

namespace lineloc::core {

class FieldVisitor;

// Which map lines a camera sees, and which part of each.
struct VisibilityOptions {
  // Points closer than this to the camera (z in the camera frame, metres) are not visible.
  double near_plane_m = 0.1;
  // The image rectangle [-margin, width + margin] x [-margin, height + margin], undistorted px.
  double image_margin_px = 0.0;
  // Visible parts whose projection is shorter than this (px) are culled.
  double min_projected_length_px = 5.0;
  // The original code's clipping (reference mode): keep a segment with both endpoints in view,
  // march from the one endpoint in view towards the other in steps of `fixed_step` of the segment
  // length, drop a segment with both endpoints out of view. Exact clipping when false.
  bool fixed_step_clipping = false;
  double fixed_step = 0.1;

  bool IsValid(std::string* error) const;
  void VisitFields(FieldVisitor* v);
};

// One map line as the camera sees it.
struct VisibleLine {
  enum State {
    kKept,     // entirely in view
    kClipped,  // partly in view: clipped_in_map is the part in view
    kCulled,   // not in view (or its visible part projects shorter than the minimum)
  };
  int map_id = -1;           // index into LineMap::segments
  Segment3d clipped_in_map;  // the part in view, map frame, metres (the whole segment if culled)
  Segment2d projected;       // clipped_in_map projected, undistorted px (zero if culled)
  State state = kCulled;
};
const char* VisibleLineStateName(VisibleLine::State state);

// Exact clipping: the segment is cut by the near plane in 3D and by the four planes through the
// camera centre and the image borders (the pinhole frustum of undistorted pixels), so segments
// whose endpoints both lie outside but that cross the image are kept as clipped.
// `lines` receives one entry per map line, culled ones included (for the trace), in map order.
void ComputeVisibleLines(const LineMap& map, const Camera& camera, const Rigid3d& cam_from_map,
                         const VisibilityOptions& options, std::vector<VisibleLine>* lines);

// Number of entries of `lines` in each state.
struct VisibilityCounts {
  int kept = 0, clipped = 0, culled = 0;
};
VisibilityCounts CountVisibility(const std::vector<VisibleLine>& lines);

}  // namespace lineloc::core
