#pragma once

#include "lineloc/core/lines.h"

#include "plane_contours.h"
#include "voxel_grid.h"
#include <Eigen/Core>

#include <vector>

namespace lineloc::core::internal {

// Shadow edges. A terrestrial scan leaves every surface unsampled where a nearer object hides it
// from all the scanner stations; the occupancy grid of such a plane then has a contour along the
// shadow's edge, which is no edge of the scene. With the stations known (the cloud's
// viewpoints) the two cases differ: where a plane really ends, some station has a clear line of
// sight to the place just beyond the contour and saw nothing there; where the plane only stops
// being sampled, every station's ray to that place is blocked by nearer points (or no station
// could look there: the blind cone under a scanner, rays grazing the plane). A plane that goes
// on beyond the contour with sparse points (a part seen only obliquely) is not an edge either.
struct OcclusionOptions {
  double probe_cells = 2.0;      // "just beyond": this many grid cells past the contour
  double clearance_m = 0.18;     // the last stretch of a ray before that place is not checked
  double min_grazing_deg = 8.0;  // rays flatter than this to the plane tell nothing
  // The scanners' lowest elevation (z up): below it is the tripod's blind cone. -60 degrees
  // suits most terrestrial scanners (lineloc synth scans down to -65).
  double min_elevation_deg = -60.0;
  double sample_step_m = 0.05;   // along the contour
  double shadow_fraction = 0.6;  // of the decided samples, to call the segment a shadow edge
  double plane_tolerance_m = 0.03;
  // Partly hidden surfaces are sampled sparsely (only an oblique or distant station saw them) and
  // leave holes in the plane: a contour with at least this fraction of the places 2-5 cells beyond
  // it holding voxels on the plane is no edge either.
  double sparse_fraction = 0.12;  // voxels this close to the plane are its own, never occluders
};

// True when `segment` (a contour line of `plane`, whose occupancy grid is `grid`) is the edge of
// a shadow: most of its samples are hidden from every viewpoint that could have seen past it.
bool IsOcclusionBoundary(const Segment3d& segment, const PlaneGrid& grid, const PlaneRegion& plane,
                         const VoxelCloud& voxels, const std::vector<Eigen::Vector3d>& viewpoints,
                         const OcclusionOptions& options);

}  // namespace lineloc::core::internal
