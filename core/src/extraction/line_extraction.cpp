#include "lineloc/core/extraction/line_extraction.h"

#include "occlusion_boundaries.h"
#include "plane_contours.h"
#include "plane_segmentation.h"
#include "segment_merge.h"
#include "voxel_grid.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <thread>

namespace lineloc::core {
namespace {

using internal::PlaneGrid;
using internal::PlaneRegion;
using internal::VoxelCloud;

double ProcessCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Times one stage (wall and CPU) and reports its progress (0 at the start, 1 at the end).
class StageTimer {
 public:
  StageTimer(const char* name, LineExtractionSummary* summary, const ProgressCallback& progress)
      : name_(name),
        summary_(summary),
        progress_(progress),
        start_(std::chrono::steady_clock::now()),
        cpu_start_(ProcessCpuSeconds()) {
    if (progress_) progress_(name_, 0.0);
  }
  ~StageTimer() {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    summary_->stages.push_back({name_, seconds, ProcessCpuSeconds() - cpu_start_});
    if (progress_) progress_(name_, 1.0);
  }

 private:
  const char* name_;
  LineExtractionSummary* summary_;
  const ProgressCallback& progress_;
  std::chrono::steady_clock::time_point start_;
  double cpu_start_;
};

int ThreadCount(const LineExtractionOptions& options) {
  if (options.num_threads > 0) return options.num_threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

// The finite points (copied into *finite only when some are not), their extent, and the
// warnings about them; *points is the array to use.
Status FilterPoints(const PointCloud& cloud, const LineExtractionOptions& options,
                    std::vector<Eigen::Vector3f>* finite,
                    const std::vector<Eigen::Vector3f>** points, LineExtractionSummary* summary) {
  if (cloud.empty()) return Status::InvalidArgument("the cloud has no points");
  Eigen::AlignedBox3f box;
  size_t dropped = 0;
  for (const Eigen::Vector3f& p : cloud.points) {
    if (p.allFinite()) {
      box.extend(p);
    } else {
      ++dropped;
    }
  }
  summary->points_dropped_nonfinite = dropped;
  if (dropped == cloud.size()) {
    return Status::InvalidArgument("all " + std::to_string(cloud.size()) +
                                   " points are NaN or Inf");
  }
  *points = &cloud.points;
  if (dropped > 0) {
    finite->reserve(cloud.size() - dropped);
    for (const Eigen::Vector3f& p : cloud.points) {
      if (p.allFinite()) finite->push_back(p);
    }
    *points = finite;
    summary->warnings.push_back("dropped " + std::to_string(dropped) +
                                " points with NaN or Inf coordinates");
  }
  summary->extent_m = box.diagonal().norm();
  char text[256];
  if (summary->extent_m > options.max_plausible_extent_m) {
    std::snprintf(text, sizeof(text),
                  "the cloud spans %.0f m (more than %.0f m): is it in millimetres? lineloc "
                  "expects metres (scale it by 0.001)",
                  summary->extent_m, options.max_plausible_extent_m);
    summary->warnings.push_back(text);
  }
  const double max_cells = box.sizes().maxCoeff() / options.voxel_size_m;
  if (max_cells >= static_cast<double>(internal::kVoxelAxisOffset)) {
    std::snprintf(text, sizeof(text),
                  "the cloud spans %.0f m: too many %.3f m voxels per axis (at most %lld); use a "
                  "larger voxel_size_m or check the units",
                  box.sizes().maxCoeff(), options.voxel_size_m,
                  static_cast<long long>(internal::kVoxelAxisOffset));
    return Status::InvalidArgument(text);
  }
  return Status::Ok();
}

constexpr double kMinFillRatio = 0.9;
// Fewer voxels than this fraction on planes: warn (sparse cloud or no planar structure).
constexpr double kMinPlanarFraction = 0.8;

// Grids and contour lines of every plane, planes in parallel (largest first).
void ContourStage(const LineExtractionOptions& options, const VoxelCloud& voxels,
                  const std::vector<PlaneRegion>& planes, double cell,
                  std::vector<PlaneGrid>* grids, std::vector<std::vector<Segment3d>>* lines) {
  const double tolerance = options.split_tolerance_m;  // 0: the grid's cell
  grids->assign(planes.size(), {});
  lines->assign(planes.size(), {});
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i = next++; i < planes.size(); i = next++) {
      PlaneGrid& grid = (*grids)[i];
      grid = internal::BuildPlaneGrid(planes[i], voxels, cell, options.closing_cells);
      // A sparse plane (many cells filled only by the closing) gets coarser cells, at most 2.25x.
      for (int coarser = 0; coarser < 2 && grid.fill_ratio < kMinFillRatio; ++coarser) {
        grid = internal::BuildPlaneGrid(planes[i], voxels, 1.5 * grid.cell, options.closing_cells);
      }
      if (grid.area_m2 < options.min_plane_area_m2) continue;
      internal::ContourSegments(grid, tolerance > 0 ? tolerance : grid.cell,
                                options.min_segment_length_m, &(*lines)[i]);
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < ThreadCount(options); ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& thread : threads) thread.join();
}

}  // namespace

Status ExtractLines(const PointCloud& cloud, const LineExtractionOptions& options, LineMap* lines,
                    LineExtractionSummary* summary, const ProgressCallback& progress) {
  *summary = LineExtractionSummary();
  lines->segments.clear();
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("extraction options: " + error);
  summary->points_in = cloud.size();
  std::vector<Eigen::Vector3f> finite;
  const std::vector<Eigen::Vector3f>* points = nullptr;
  {
    StageTimer timer("check", summary, progress);
    LINELOC_RETURN_IF_ERROR(FilterPoints(cloud, options, &finite, &points, summary));
  }
  VoxelCloud voxels;
  {
    StageTimer timer("voxels", summary, progress);
    internal::BuildVoxelCloud(*points, options.voxel_size_m, ThreadCount(options), &voxels);
    std::vector<Eigen::Vector3f>().swap(finite);
  }
  summary->voxels = voxels.size();
  {
    StageTimer timer("normals", summary, progress);
    internal::ComputeVoxelNormals(options.normal_cell_voxels, options.min_normal_neighbours,
                                  ThreadCount(options), &voxels);
  }
  std::vector<PlaneRegion> planes;
  {
    StageTimer timer("planes", summary, progress);
    planes = internal::SegmentPlanes(options, voxels, ThreadCount(options));
  }
  const double cell =
      options.contour_cell_m > 0 ? options.contour_cell_m : 2 * options.voxel_size_m;
  std::vector<PlaneGrid> grids;
  std::vector<std::vector<Segment3d>> contour_lines;
  {
    StageTimer timer("contours", summary, progress);
    ContourStage(options, voxels, planes, cell, &grids, &contour_lines);
  }
  std::vector<internal::CandidateSegment> candidates;
  const bool reject_shadows = options.reject_shadow_edges && !cloud.viewpoints.empty();
  std::vector<PlaneRegion> kept_planes;
  std::vector<PlaneGrid> kept_grids;
  for (size_t i = 0; i < planes.size(); ++i) {
    if (grids[i].area_m2 < options.min_plane_area_m2) continue;
    summary->voxels_in_planes += planes[i].voxels.size();
    for (const Segment3d& s : contour_lines[i]) {
      if (reject_shadows &&
          internal::IsOcclusionBoundary(s, grids[i], planes[i], voxels, cloud.viewpoints, {})) {
        ++summary->shadow_segments;
        continue;
      }
      candidates.push_back({s, 0});
    }
    summary->contour_segments += static_cast<int>(contour_lines[i].size());
    kept_planes.push_back(std::move(planes[i]));
    kept_grids.push_back(std::move(grids[i]));
  }
  summary->planes = static_cast<int>(kept_planes.size());
  if (summary->voxels_in_planes < kMinPlanarFraction * summary->voxels) {
    char text[256];
    std::snprintf(text, sizeof(text),
                  "only %.0f%% of the voxels lie on planes: if the points are sparser than the "
                  "%.3f m voxels, try a larger voxel_size_m (--voxel)",
                  100.0 * summary->voxels_in_planes / std::max<size_t>(1, summary->voxels),
                  options.voxel_size_m);
    summary->warnings.push_back(text);
  }
  if (options.intersect_planes) {
    StageTimer timer("intersections", summary, progress);
    std::vector<Segment3d> crossings;
    const double support =
        options.intersection_support_m > 0 ? options.intersection_support_m : 2 * cell;
    internal::IntersectionSegments(kept_planes, kept_grids, options.min_intersection_angle_deg,
                                   support, options.intersection_reach_m, options.merge_gap_m,
                                   options.min_segment_length_m, &crossings);
    summary->intersection_segments = static_cast<int>(crossings.size());
    for (const Segment3d& s : crossings) candidates.push_back({s, 1});
  }
  {
    StageTimer timer("merge", summary, progress);
    internal::MergeOptions merge;
    merge.max_angle_deg = options.merge_angle_deg;
    merge.max_distance_m = options.merge_distance_m;
    merge.anchored_distance_m = std::max(options.merge_distance_m, 1.5 * cell);
    merge.max_gap_m = options.merge_gap_m;
    merge.min_length_m = options.min_segment_length_m;
    lines->segments = internal::MergeSegments(std::move(candidates), merge);
  }
  summary->segments_out = static_cast<int>(lines->size());
  return Status::Ok();
}

}  // namespace lineloc::core
