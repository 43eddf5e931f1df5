#pragma once

#include "lineloc/core/lines.h"

#include <vector>

namespace lineloc::core::internal {

struct CandidateSegment {
  Segment3d segment;
  // Higher first: merged groups keep the line of their best member (intersection lines are
  // exact where two planes meet; contour lines are quantised by the grid).
  int priority = 0;
};

// Greedy merge of near-collinear segments: a segment joins a merged line when its direction is
// within max_angle_deg, both its endpoints within max_distance_m of the line, and its extent
// overlaps the line's or leaves a gap of at most max_gap_m; the line's extent grows to the union.
// A segment along a line of higher priority joins it when both its endpoints are within
// anchored_distance_m, whatever its direction. Repeated until nothing merges; lines shorter than
// min_length_m are dropped.
struct MergeOptions {
  double max_angle_deg = 3.0;
  double max_distance_m = 0.04;
  double anchored_distance_m = 0.06;
  double max_gap_m = 0.1;
  double min_length_m = 0.3;
};
std::vector<Segment3d> MergeSegments(std::vector<CandidateSegment> candidates,
                                     const MergeOptions& options);

}  // namespace lineloc::core::internal
