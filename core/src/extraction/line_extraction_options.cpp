// LineExtractionOptions, LineExtractionSummary and the P3 accuracy measure.
#include "lineloc/core/extraction/line_extraction.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lineloc::core {

void LineExtractionOptions::VisitFields(FieldVisitor* v) {
  v->Field("voxel_size_m", &voxel_size_m,
           "voxel edge for down-sampling, metres (>= point spacing)");
  v->Field("normal_cell_voxels", &normal_cell_voxels,
           "normals: PCA over the 3x3x3 block of cubes of this many voxels");
  v->Field("min_normal_neighbours", &min_normal_neighbours, "fewer voxels around: no normal");
  v->Field("max_normal_angle_deg", &max_normal_angle_deg,
           "region growing: voxel normal vs plane normal, degrees");
  v->Field("max_plane_distance_m", &max_plane_distance_m,
           "region growing: voxel centroid to plane, metres");
  v->Field("max_seed_curvature", &max_seed_curvature,
           "seed voxels: surface variation l0/(l0+l1+l2) at most this");
  v->Field("min_plane_area_m2", &min_plane_area_m2, "smaller planes are dropped, square metres");
  v->Field("absorb_passes", &absorb_passes, "passes that extend planes towards creases");
  v->Field("coplanar_angle_deg", &coplanar_angle_deg, "regions this close are one plane, degrees");
  v->Field("contour_cell_m", &contour_cell_m, "occupancy-grid cell, metres (0: 2 voxels)");
  v->Field("closing_cells", &closing_cells, "morphological closing of the grid, cells");
  v->Field("split_tolerance_m", &split_tolerance_m,
           "split-and-merge tolerance on contours, metres (0: one cell)");
  v->Field("intersect_planes", &intersect_planes, "add plane-plane intersection lines");
  v->Field("min_intersection_angle_deg", &min_intersection_angle_deg,
           "planes meeting at a smaller angle are not intersected, degrees");
  v->Field("intersection_support_m", &intersection_support_m,
           "a plane supports an intersection line within this distance, metres (0: 2 cells)");
  v->Field("intersection_reach_m", &intersection_reach_m,
           "... where its points come this close to the line, metres (0: 1.25 cells)");
  v->Field("reject_shadow_edges", &reject_shadow_edges,
           "drop contour lines that only edge an occlusion shadow (needs the scan's viewpoints)");
  v->Field("min_segment_length_m", &min_segment_length_m, "shorter segments are dropped, metres");
  v->Field("merge_angle_deg", &merge_angle_deg, "merge: direction difference, degrees");
  v->Field("merge_distance_m", &merge_distance_m, "merge: endpoint distance to the line, metres");
  v->Field("merge_gap_m", &merge_gap_m, "merge: largest gap bridged along the line, metres");
  v->Field("num_threads", &num_threads, "worker threads (0: all cores)");
  v->Field("max_plausible_extent_m", &max_plausible_extent_m,
           "warn (millimetres?) when the cloud is larger than this, metres");
}

bool LineExtractionOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    *error = what;
    return false;
  };
  if (!(voxel_size_m > 0)) return fail("voxel_size_m must be > 0");
  if (normal_cell_voxels < 1 || normal_cell_voxels > 8)
    return fail("normal_cell_voxels must be in [1, 8]");
  if (min_normal_neighbours < 3 || min_normal_neighbours > 10000) {
    return fail("min_normal_neighbours must be in [3, 10000]");
  }
  if (!(max_normal_angle_deg > 0 && max_normal_angle_deg < 90))
    return fail("max_normal_angle_deg must be in (0, 90)");
  if (!(max_plane_distance_m > 0)) return fail("max_plane_distance_m must be > 0");
  if (!(max_seed_curvature > 0)) return fail("max_seed_curvature must be > 0");
  if (!(min_plane_area_m2 >= 0)) return fail("min_plane_area_m2 must be >= 0");
  if (absorb_passes < 0 || absorb_passes > 100) return fail("absorb_passes must be in [0, 100]");
  if (!(coplanar_angle_deg >= 0 && coplanar_angle_deg < 90))
    return fail("coplanar_angle_deg must be in [0, 90)");
  if (!(contour_cell_m >= 0)) return fail("contour_cell_m must be >= 0");
  if (closing_cells < 0 || closing_cells > 100) return fail("closing_cells must be in [0, 100]");
  if (!(split_tolerance_m >= 0)) return fail("split_tolerance_m must be >= 0");
  if (!(min_intersection_angle_deg > 0 && min_intersection_angle_deg <= 90))
    return fail("min_intersection_angle_deg must be in (0, 90]");
  if (!(intersection_support_m >= 0)) return fail("intersection_support_m must be >= 0");
  if (!(intersection_reach_m >= 0)) return fail("intersection_reach_m must be >= 0");
  if (!(min_segment_length_m > 0)) return fail("min_segment_length_m must be > 0");
  if (!(merge_angle_deg >= 0 && merge_angle_deg < 90))
    return fail("merge_angle_deg must be in [0, 90)");
  if (!(merge_distance_m >= 0)) return fail("merge_distance_m must be >= 0");
  if (!(merge_gap_m >= 0)) return fail("merge_gap_m must be >= 0");
  if (num_threads < 0 || num_threads > 256) return fail("num_threads must be in [0, 256]");
  if (!(max_plausible_extent_m > 0)) return fail("max_plausible_extent_m must be > 0");
  return true;
}

double LineExtractionSummary::TotalSeconds() const {
  double total = 0.0;
  for (const Stage& stage : stages) total += stage.seconds;
  return total;
}

double LineExtractionSummary::TotalCpuSeconds() const {
  double total = 0.0;
  for (const Stage& stage : stages) total += stage.cpu_seconds;
  return total;
}

std::string LineExtractionSummary::BriefReport() const {
  char text[512];
  std::snprintf(text, sizeof(text),
                "%zu points (%zu non-finite dropped), %zu voxels, %d planes, %d contour (%d shadow "
                "edges dropped) + %d intersection segments -> %d segments in %.2f s (CPU %.2f "
                "s)\n",
                points_in, points_dropped_nonfinite, voxels, planes, contour_segments,
                shadow_segments, intersection_segments, segments_out, TotalSeconds(),
                TotalCpuSeconds());
  std::string report = text;
  for (size_t i = 0; i < stages.size(); ++i) {
    std::snprintf(text, sizeof(text), "%s%s %.3f s (CPU %.3f)",
                  i ? ", " : "stages: ", stages[i].name.c_str(), stages[i].seconds,
                  stages[i].cpu_seconds);
    report += text;
  }
  report += "\n";
  return report;
}

namespace {

double AngleDeg(const Segment3d& a, const Segment3d& b) {
  const double c = std::min(1.0, std::abs(a.Direction().dot(b.Direction())));
  return std::acos(c) * 180.0 / M_PI;
}

}  // namespace

LineMapAccuracy EvaluateLineMap(const LineMap& extracted, const LineMap& truth,
                                double max_distance_m, double max_angle_deg) {
  LineMapAccuracy accuracy;
  accuracy.extracted = static_cast<int>(extracted.size());
  double extracted_length = 0.0, correct_length = 0.0;
  for (const Segment3d& s : extracted.segments) {
    extracted_length += s.Length();
    const bool correct =
        std::any_of(truth.segments.begin(), truth.segments.end(), [&](const Segment3d& edge) {
          return AngleDeg(s, edge) <= max_angle_deg &&
                 edge.DistanceToSegment(s.p1) <= max_distance_m &&
                 edge.DistanceToSegment(s.p2) <= max_distance_m;
        });
    if (correct) {
      ++accuracy.correct;
      correct_length += s.Length();
    }
  }
  constexpr double kStep = 0.01;
  for (const Segment3d& edge : truth.segments) {
    const double length = edge.Length();
    accuracy.true_length_m += length;
    std::vector<const Segment3d*> parallel;
    for (const Segment3d& s : extracted.segments) {
      if (AngleDeg(s, edge) <= max_angle_deg) parallel.push_back(&s);
    }
    const int samples = std::max(1, static_cast<int>(std::ceil(length / kStep)));
    for (int k = 0; k < samples; ++k) {
      const Eigen::Vector3d q = edge.p1 + (k + 0.5) / samples * (edge.p2 - edge.p1);
      const bool covered = std::any_of(parallel.begin(), parallel.end(), [&](const Segment3d* s) {
        return s->DistanceToSegment(q) <= max_distance_m;
      });
      if (covered) accuracy.covered_length_m += length / samples;
    }
  }
  accuracy.recall =
      accuracy.true_length_m > 0 ? accuracy.covered_length_m / accuracy.true_length_m : 0;
  accuracy.precision = accuracy.extracted > 0 ? double(accuracy.correct) / accuracy.extracted : 0;
  accuracy.precision_by_length = extracted_length > 0 ? correct_length / extracted_length : 0;
  return accuracy;
}

}  // namespace lineloc::core
