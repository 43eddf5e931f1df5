// Plane-plane intersection lines, clipped to where both planes have support.
#include "plane_contours.h"
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace lineloc::core::internal {
namespace {

// Clips the 2D line st0 + t * dir to the grid rectangle: [t0, t1] shrinks; false when empty.
bool ClipToGrid(const PlaneGrid& grid, const Eigen::Vector2d& st0, const Eigen::Vector2d& dir,
                double margin, double* t0, double* t1) {
  const Eigen::Vector2d lo = grid.min - Eigen::Vector2d::Constant(margin);
  const Eigen::Vector2d hi = grid.min + grid.cell * Eigen::Vector2d(grid.cols, grid.rows) +
                             Eigen::Vector2d::Constant(margin);
  for (int axis = 0; axis < 2; ++axis) {
    if (std::abs(dir[axis]) < 1e-12) {
      if (st0[axis] < lo[axis] || st0[axis] > hi[axis]) return false;
      continue;
    }
    double a = (lo[axis] - st0[axis]) / dir[axis], b = (hi[axis] - st0[axis]) / dir[axis];
    if (a > b) std::swap(a, b);
    *t0 = std::max(*t0, a);
    *t1 = std::min(*t1, b);
  }
  return *t0 < *t1;
}

// The line as seen in one plane's grid: st(t) = st0 + t * dir, perpendicular side direction.
// A step is supported when a cell within `steps` cells across holds voxels of the plane whose
// mean lies within `reach` of the line: two planes that would meet there but stop short of each
// other (a desk top 5 cm in front of the wall) give no line.
struct LineInGrid {
  const PlaneGrid* grid;
  Eigen::Vector2d st0, dir, side;
  int steps;     // support cells checked on each side
  double reach;  // metres

  bool Supported(double t) const {
    const Eigen::Vector2d st = st0 + t * dir;
    for (int k = -steps; k <= steps; ++k) {
      const Eigen::Vector2d probe = st + (k * grid->cell) * side;
      const long index = grid->CellIndex(probe);
      if (index < 0 || !grid->occupied[index]) continue;
      const size_t cell = static_cast<size_t>(index);
      if (grid->counts[cell] == 0) continue;  // filled by the closing only
      const Eigen::Vector2d mean = (grid->sums[cell] / grid->counts[cell]).cast<double>();
      if (std::abs((mean - st).dot(side)) <= reach) return true;
    }
    return false;
  }
};

LineInGrid MakeLineInGrid(const PlaneGrid& grid, const Eigen::Vector3d& point,
                          const Eigen::Vector3d& direction, double support_m, double reach_m) {
  LineInGrid line;
  line.grid = &grid;
  line.reach = reach_m > 0 ? reach_m : 1.25 * grid.cell;
  line.st0 = grid.ToPlane(point);
  line.dir = Eigen::Vector2d(direction.dot(grid.u_axis), direction.dot(grid.v_axis)).normalized();
  line.side = Eigen::Vector2d(-line.dir.y(), line.dir.x());
  line.steps = std::max(1, static_cast<int>(std::ceil(support_m / grid.cell)));
  return line;
}

// Runs of supported samples along the line, gaps up to max_gap bridged.
void SupportedRuns(const LineInGrid& a, const LineInGrid& b, double t0, double t1, double step,
                   double max_gap, std::vector<std::pair<double, double>>* runs) {
  double run_start = 0.0, run_end = 0.0;
  bool open = false;
  for (double t = t0; t <= t1; t += step) {
    if (!a.Supported(t) || !b.Supported(t)) continue;
    if (open && t - run_end <= max_gap + step) {
      run_end = t;
      continue;
    }
    if (open) runs->emplace_back(run_start, run_end);
    run_start = run_end = t;
    open = true;
  }
  if (open) runs->emplace_back(run_start, run_end);
}

}  // namespace

void IntersectionSegments(const std::vector<PlaneRegion>& planes,
                          const std::vector<PlaneGrid>& grids, double min_angle_deg,
                          double support_m, double reach_m, double max_gap_m, double min_length_m,
                          std::vector<Segment3d>* segments) {
  const double max_cos = std::cos(min_angle_deg * M_PI / 180.0);
  for (size_t i = 0; i < planes.size(); ++i) {
    for (size_t j = i + 1; j < planes.size(); ++j) {
      const PlaneRegion& a = planes[i];
      const PlaneRegion& b = planes[j];
      if (std::abs(a.normal.dot(b.normal)) > max_cos) continue;
      const Eigen::Vector3d direction = a.normal.cross(b.normal).normalized();
      // The point of the line nearest the origin: n_a.x = -d_a, n_b.x = -d_b, direction.x = 0.
      Eigen::Matrix3d system;
      system << a.normal.transpose(), b.normal.transpose(), direction.transpose();
      const Eigen::Vector3d point =
          system.partialPivLu().solve(Eigen::Vector3d(-a.offset, -b.offset, 0.0));
      const LineInGrid in_a = MakeLineInGrid(grids[i], point, direction, support_m, reach_m);
      const LineInGrid in_b = MakeLineInGrid(grids[j], point, direction, support_m, reach_m);
      // In-plane directions are the 3D direction projected (unit, same parameter t).
      double t0 = -1e300, t1 = 1e300;
      if (!ClipToGrid(grids[i], in_a.st0, in_a.dir, support_m, &t0, &t1) ||
          !ClipToGrid(grids[j], in_b.st0, in_b.dir, support_m, &t0, &t1)) {
        continue;
      }
      std::vector<std::pair<double, double>> runs;
      const double step = 0.5 * std::min(grids[i].cell, grids[j].cell);
      SupportedRuns(in_a, in_b, t0, t1, step, max_gap_m, &runs);
      // A cell is occupied up to a cell beyond its last point: runs end half a cell early.
      const double trim = 0.25 * (grids[i].cell + grids[j].cell);
      for (const auto& [start, end] : runs) {
        if (end - start - 2 * trim < min_length_m) continue;
        segments->emplace_back(point + (start + trim) * direction,
                               point + (end - trim) * direction);
      }
    }
  }
}

}  // namespace lineloc::core::internal
