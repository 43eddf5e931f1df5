// Contour lines that are only the edge of a scanner's shadow (see occlusion_boundaries.h).
#include "occlusion_boundaries.h"

#include <algorithm>
#include <cmath>

namespace lineloc::core::internal {
namespace {

// Which side of the contour line (through `point` along `direction`, in the plane) the plane is
// missing on: +side, -side, or 0 when the grid does not tell (both or neither side occupied).
int MissingSide(const PlaneGrid& grid, const Eigen::Vector3d& point, const Eigen::Vector3d& side) {
  const double probe = 1.5 * grid.cell;
  const bool plus = grid.Occupied(grid.ToPlane(point + probe * side));
  const bool minus = grid.Occupied(grid.ToPlane(point - probe * side));
  if (plus == minus) return 0;
  return plus ? -1 : 1;
}

Eigen::Vector3i CellOf(const VoxelCloud& voxels, const Eigen::Vector3d& p) {
  const double inverse_size = 1.0 / voxels.voxel_size;
  return {static_cast<int>(std::floor(p.x() * inverse_size)),
          static_cast<int>(std::floor(p.y() * inverse_size)),
          static_cast<int>(std::floor(p.z() * inverse_size))};
}

// Is some voxel off the plane (normal, offset) occupied on the segment from `from` to `to`?
// Marched at half-voxel steps (a ray can cut a voxel corner unseen; occluders are surfaces many
// voxels wide, so that does not matter). The plane's own voxels never block: a ray that grazes it
// near the contour would otherwise hit its noise.
bool Blocked(const VoxelCloud& voxels, const Eigen::Vector3d& normal, double offset,
             double plane_tolerance_m, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d delta = to - from;
  const double length = delta.norm();
  const double step = 0.5 * voxels.voxel_size;
  const int steps = static_cast<int>(length / step);
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Vector3d p = from + (k * step / length) * delta;
    const int voxel = voxels.Find(CellOf(voxels, p));
    if (voxel < 0) continue;
    const Eigen::Vector3d centroid = voxels.centroids[voxel].cast<double>();
    if (std::abs(normal.dot(centroid) + offset) > plane_tolerance_m) return true;
  }
  return false;
}

// Is there a voxel of the plane's surface (within tolerance of it, oriented like it) at `p`, or
// one voxel off it either way?
bool SurfaceAt(const VoxelCloud& voxels, const PlaneRegion& plane, double tolerance_m,
               const Eigen::Vector3d& p) {
  const double kMinCos = std::cos(30.0 * M_PI / 180.0);
  for (int k = -1; k <= 1; ++k) {
    const int voxel = voxels.Find(CellOf(voxels, p + (k * voxels.voxel_size) * plane.normal));
    if (voxel < 0) continue;
    const Eigen::Vector3d centroid = voxels.centroids[voxel].cast<double>();
    if (std::abs(plane.SignedDistance(centroid)) > tolerance_m) continue;
    // The same surface, not another one crossing the plane's extension (a wall behind a desk
    // top): a voxel normal, where there is one, along the plane's.
    const Eigen::Vector3d normal = voxels.normals[voxel].cast<double>();
    if (normal.squaredNorm() < 0.5 || std::abs(normal.dot(plane.normal)) >= kMinCos) return true;
  }
  return false;
}

// Does the surface go on past the contour, sampled too sparsely for the plane to take it in (a
// part only a distant or oblique station saw: its voxels have too few neighbours for a normal)?
// Looks for voxels on the plane at half-cell steps 2-5 grid cells beyond, 2 cells wide: a plane
// sampled at a point every 4 voxel faces still shows in a fifth of those places, where beyond a
// real edge there is nothing.
bool ContinuesSparsely(const PlaneGrid& grid, const PlaneRegion& plane, const VoxelCloud& voxels,
                       const Eigen::Vector3d& point, const Eigen::Vector3d& along,
                       const Eigen::Vector3d& outward, const OcclusionOptions& options) {
  int found = 0, places = 0;
  for (int k = 4; k <= 10; ++k) {
    for (int j = -2; j <= 2; ++j) {
      const Eigen::Vector3d p =
          point + (0.5 * k * grid.cell) * outward + (0.5 * j * grid.cell) * along;
      found += SurfaceAt(voxels, plane, options.plane_tolerance_m, p);
      ++places;
    }
  }
  return found >= options.sparse_fraction * places;
}

enum class SampleVerdict { kUndecided, kRealBoundary, kShadow };

// One point of a contour: the plane's continuation just beyond it, seen from each viewpoint.
SampleVerdict JudgeSample(const PlaneGrid& grid, const PlaneRegion& plane, const VoxelCloud& voxels,
                          const std::vector<Eigen::Vector3d>& viewpoints,
                          const Eigen::Vector3d& point, const Eigen::Vector3d& side,
                          const OcclusionOptions& options) {
  const int missing = MissingSide(grid, point, side);
  if (missing == 0) return SampleVerdict::kUndecided;
  const Eigen::Vector3d along = plane.normal.cross(side).normalized();
  if (ContinuesSparsely(grid, plane, voxels, point, along, missing * side, options)) {
    return SampleVerdict::kShadow;
  }
  const Eigen::Vector3d beyond = point + (missing * options.probe_cells * grid.cell) * side;
  const double min_sin = std::sin(options.min_grazing_deg * M_PI / 180.0);
  for (const Eigen::Vector3d& viewpoint : viewpoints) {
    const Eigen::Vector3d ray = beyond - viewpoint;
    const double range = ray.norm();
    if (range <= options.clearance_m) continue;
    // Below the scanner's field of view (the tripod's blind cone): it saw nothing there.
    if (ray.z() < std::sin(options.min_elevation_deg * M_PI / 180.0) * range) continue;
    // A ray this flat to the plane would have sampled it too sparsely to tell.
    if (std::abs(ray.dot(plane.normal)) < min_sin * range) continue;
    const Eigen::Vector3d stop = beyond - (options.clearance_m / range) * ray;
    // A clear line of sight to where the plane would go, and no points there: it ends here.
    if (!Blocked(voxels, plane.normal, plane.offset, options.plane_tolerance_m, viewpoint, stop))
      return SampleVerdict::kRealBoundary;
  }
  // Blocked from every station, or out of every station's view: nothing says the plane ends.
  return SampleVerdict::kShadow;
}

}  // namespace

bool IsOcclusionBoundary(const Segment3d& segment, const PlaneGrid& grid, const PlaneRegion& plane,
                         const VoxelCloud& voxels, const std::vector<Eigen::Vector3d>& viewpoints,
                         const OcclusionOptions& options) {
  const Eigen::Vector3d direction = segment.Direction();
  const Eigen::Vector3d side = plane.normal.cross(direction).normalized();
  const double length = segment.Length();
  const int samples = std::max(3, static_cast<int>(std::ceil(length / options.sample_step_m)));
  int shadow = 0, decided = 0;
  for (int k = 0; k < samples; ++k) {
    const Eigen::Vector3d point = segment.p1 + ((k + 0.5) / samples) * (segment.p2 - segment.p1);
    const SampleVerdict verdict =
        JudgeSample(grid, plane, voxels, viewpoints, point, side, options);
    if (verdict == SampleVerdict::kUndecided) continue;
    ++decided;
    if (verdict == SampleVerdict::kShadow) ++shadow;
  }
  return decided >= std::max(2, samples / 3) && shadow > options.shadow_fraction * decided;
}

}  // namespace lineloc::core::internal
