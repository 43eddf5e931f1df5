#pragma once

#include "lineloc/core/lines.h"

#include "plane_segmentation.h"
#include "voxel_grid.h"
#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

namespace lineloc::core::internal {

// A plane's occupancy grid in plane coordinates (s, t): p = origin + s * u_axis + t * v_axis.
// Cell (col, row) covers s in min.x() + [col, col + 1) * cell (same for t with rows).
struct PlaneGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v_axis = Eigen::Vector3d::UnitY();
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  double cell = 0.0;
  int cols = 0;
  int rows = 0;
  std::vector<uint8_t> occupied;  // row-major, 0 or 255, after closing
  double area_m2 = 0.0;           // occupied cells * cell^2
  double fill_ratio = 0.0;        // cells with voxels / occupied cells (the rest: closing)
  // Per cell: sum and number of the voxel centroids in it (plane coordinates). Contours use the
  // mean rather than the cell centre, which gives lines sub-cell accuracy.
  std::vector<Eigen::Vector2f> sums;
  std::vector<uint16_t> counts;

  Eigen::Vector2d ToPlane(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin;
    return {d.dot(u_axis), d.dot(v_axis)};
  }
  Eigen::Vector3d ToWorld(const Eigen::Vector2d& st) const {
    return origin + st.x() * u_axis + st.y() * v_axis;
  }
  // Row-major index of the cell holding st, -1 outside the grid.
  long CellIndex(const Eigen::Vector2d& st) const {
    const int col = static_cast<int>(std::floor((st.x() - min.x()) / cell));
    const int row = static_cast<int>(std::floor((st.y() - min.y()) / cell));
    if (col < 0 || row < 0 || col >= cols || row >= rows) return -1;
    return static_cast<long>(row) * cols + col;
  }
  bool Occupied(const Eigen::Vector2d& st) const {
    const long index = CellIndex(st);
    return index >= 0 && occupied[static_cast<size_t>(index)] != 0;
  }
};

// The grid of the plane's voxels: plane axes follow the world axis most parallel to the plane,
// so that axis-aligned edges run along grid rows; closed with a (2 closing_cells + 1) square.
PlaneGrid BuildPlaneGrid(const PlaneRegion& plane, const VoxelCloud& voxels, double cell,
                         int closing_cells);

// Split-and-merge lines on every contour of the grid (outer boundaries and holes), each fitted by
// least squares to its contour cells and lifted to 3D; lines shorter than min_length_m dropped.
void ContourSegments(const PlaneGrid& grid, double split_tolerance_m, double min_length_m,
                     std::vector<Segment3d>* segments);

// Lines where two planes at least min_angle_deg apart meet, clipped to where both grids have
// occupied cells within support_m of the line whose voxels' mean is within reach_m of it (0: 1.25
// cells); gaps up to max_gap_m bridged.
void IntersectionSegments(const std::vector<PlaneRegion>& planes,
                          const std::vector<PlaneGrid>& grids, double min_angle_deg,
                          double support_m, double reach_m, double max_gap_m, double min_length_m,
                          std::vector<Segment3d>* segments);

}  // namespace lineloc::core::internal
