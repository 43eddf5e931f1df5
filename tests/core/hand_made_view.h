#pragma once

// Hand-made maps seen by the synthetic camera at the origin looking along +z of the map
// (cam_from_map = identity): shared by the visibility and matcher tests.
#include "lineloc/core/tracking/synthetic_scene.h"
#include "lineloc/core/tracking/visibility.h"

#include <utility>
#include <vector>

namespace lineloc::core::testing {

inline LineMap MapOf(std::vector<Segment3d> segments) {
  LineMap map;
  map.segments = std::move(segments);
  return map;
}

inline std::vector<VisibleLine> Visible(const LineMap& map, const VisibilityOptions& options = {}) {
  std::vector<VisibleLine> lines;
  ComputeVisibleLines(map, MakeSyntheticCamera(), Rigid3d(), options, &lines);
  return lines;
}

}  // namespace lineloc::core::testing
