#pragma once

#include "lineloc/core/extraction/line_extraction.h"

#include "voxel_grid.h"
#include <Eigen/Core>

#include <vector>

namespace lineloc::core::internal {

// A planar region: the plane normal . x + offset = 0 (unit normal, metres) and its voxels.
struct PlaneRegion {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::vector<int> voxels;
  // Voxels of a neighbouring plane near this one too (at creases); they count for the contour.
  std::vector<int> shared_voxels;

  double SignedDistance(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
};

// Region growing over the voxel 26-neighbourhood from the flattest seeds (a voxel joins when its
// normal and centroid agree with the region's refitted plane), then absorption of the remaining
// voxels next to a plane towards creases, then merging of coplanar regions. Two threads grow
// the two halves of the cloud.
std::vector<PlaneRegion> SegmentPlanes(const LineExtractionOptions& options,
                                       const VoxelCloud& voxels, int num_threads);

}  // namespace lineloc::core::internal
