#pragma once

#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/options.h"
#include "lineloc/core/status.h"

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace lineloc::core {

// 3D line segments from an unorganised point cloud, after Lu et al. 2019 ("Fast 3D Line Segment
// Detection From Unorganized Point Cloud"): voxel down-sampling, voxel normals, region growing
// into planes, per plane an occupancy-grid contour split into 2D lines and lifted to 3D,
// plane-plane intersection lines where two planes both have support, merge of near-collinear
// segments, minimum length. See docs/extraction.md. Defaults suit indoor scans with 1-3 cm point
// spacing and about 1 cm noise.
struct LineExtractionOptions {
  // Voxel down-sampling: one point (the centroid) per cube of this edge, metres. Should be about
  // the point spacing or larger.
  double voxel_size_m = 0.02;
  // Normals: PCA of the voxels in the 3 x 3 x 3 block of cubes of this many voxels around each
  // voxel's cube (2: a 12 cm block at 2 cm voxels).
  int normal_cell_voxels = 2;
  // Fewer neighbours than this: no normal (the voxel can still join a plane afterwards).
  int min_normal_neighbours = 6;
  // Region growing: a voxel joins a plane when its normal is within this angle of the plane's
  // normal, degrees, and its centroid within this distance of the plane, metres.
  double max_normal_angle_deg = 15.0;
  double max_plane_distance_m = 0.03;
  // Seeds: surface variation lambda0 / (lambda0 + lambda1 + lambda2) at most this (0: flat).
  double max_seed_curvature = 0.03;
  // Planes smaller than this are dropped, square metres.
  double min_plane_area_m2 = 0.05;
  // Unassigned voxels next to a plane join the nearest one within max_plane_distance_m; passes of
  // that (each reaches one voxel further towards creases).
  // 12: sparse parts of a surface (seen from one far station) are reached voxel by voxel; with 4
  // the office scans' creases in such parts were cut (recall of the scanned edges -1 %).
  int absorb_passes = 12;
  // Planes this close in normal (degrees) are one plane when the smaller one's centroid is within
  // max_plane_distance_m of the larger one's plane.
  double coplanar_angle_deg = 3.0;
  // Occupancy-grid cell for contours, metres; 0 = 2 * voxel_size_m.
  double contour_cell_m = 0.0;
  // Morphological closing of the occupancy grid, cells (fills holes of sparse density).
  int closing_cells = 1;
  // Split-and-merge: a contour is split where it is farther than this from its chord, metres;
  // 0 = one contour cell.
  double split_tolerance_m = 0.0;
  // Intersection lines between planes meeting at least at this angle, degrees.
  bool intersect_planes = true;
  double min_intersection_angle_deg = 25.0;
  // A plane supports a point of an intersection line when it has points within this distance of
  // it, metres; 0 = 2 contour cells.
  double intersection_support_m = 0.0;
  // ... and only where the mean of that plane's voxels in such a cell is within this distance of
  // the line, metres (0 = 1.25 contour cells): planes that stop short of each other do not meet.
  double intersection_reach_m = 0.0;
  // With the cloud's viewpoints (scanner stations) known: drop contour lines that are only the
  // edge of an occlusion shadow (every station's view past them is blocked by nearer points).
  bool reject_shadow_edges = true;
  // Segments shorter than this are dropped, metres.
  double min_segment_length_m = 0.3;
  // Merge: segments within this angle (degrees) whose endpoints are within merge_distance_m of
  // the other's line and whose extents overlap or leave a gap of at most merge_gap_m.
  double merge_angle_deg = 3.0;
  double merge_distance_m = 0.04;
  double merge_gap_m = 0.1;
  // Worker threads for normals and contours; 0 = all cores.
  int num_threads = 0;
  // A cloud whose bounding box is larger than this (metres) is probably in millimetres: warning.
  double max_plausible_extent_m = 1000.0;

  void VisitFields(FieldVisitor* v);
  bool IsValid(std::string* error) const;
};

struct LineExtractionSummary {
  struct Stage {
    std::string name;
    double seconds = 0.0;      // wall clock
    double cpu_seconds = 0.0;  // CPU time of the whole process (all threads) during the stage
  };
  size_t points_in = 0;
  size_t points_dropped_nonfinite = 0;
  size_t voxels = 0;
  size_t voxels_in_planes = 0;
  int planes = 0;
  int contour_segments = 0;
  int shadow_segments = 0;  // contour lines dropped as occlusion-shadow edges
  int intersection_segments = 0;
  int segments_out = 0;
  double extent_m = 0.0;  // bounding-box diagonal of the finite points
  std::vector<Stage> stages;
  std::vector<std::string> warnings;

  double TotalSeconds() const;
  double TotalCpuSeconds() const;
  // One line: points, planes, segments, total time; then one line of stage times.
  std::string BriefReport() const;
};

// Called with the stage name and its completed fraction in [0, 1]; at least once per stage
// with 0 and once with 1. Called from the calling thread only.
using ProgressCallback = std::function<void(std::string_view stage, double fraction)>;

// Extracts the line map of `cloud`. Non-finite points are dropped (counted, with a warning); an
// empty cloud, one with no finite point or invalid options are errors.
[[nodiscard]] Status ExtractLines(const PointCloud& cloud, const LineExtractionOptions& options,
                                  LineMap* lines, LineExtractionSummary* summary,
                                  const ProgressCallback& progress = {});

// Extracted segments against true edges (protocol P3). An extracted segment is correct when
// some true edge is within max_angle_deg of it and both its endpoints (hence all of it) are
// within max_distance_m of that true edge (the finite segment). Recall: the fraction of the true
// edges' length within max_distance_m of an extracted segment within max_angle_deg of it
// (sampled every 1 cm). Precision: correct extracted segments / extracted segments.
struct LineMapAccuracy {
  double recall = 0.0;
  double precision = 0.0;
  double precision_by_length = 0.0;  // correct extracted length / extracted length
  int extracted = 0;
  int correct = 0;
  double true_length_m = 0.0;
  double covered_length_m = 0.0;
};
LineMapAccuracy EvaluateLineMap(const LineMap& extracted, const LineMap& truth,
                                double max_distance_m = 0.05, double max_angle_deg = 2.0);

}  // namespace lineloc::core
