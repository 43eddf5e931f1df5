// Per-plane occupancy grids and their contours (OpenCV morphology and border following), split
// into straight pieces and fitted by least squares.
#include "plane_contours.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace lineloc::core::internal {
namespace {

constexpr int kPad = 2;                  // empty cells around the grid so contours close
constexpr double kMaxGridCells = 1.6e7;  // larger planes get coarser cells

void PlaneAxes(const Eigen::Vector3d& normal, Eigen::Vector3d* u, Eigen::Vector3d* v) {
  int axis = 0;
  normal.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d a = Eigen::Vector3d::Unit(axis);
  *u = (a - a.dot(normal) * normal).normalized();
  *v = normal.cross(*u).normalized();
}

// A closed contour in plane coordinates: per contour cell the mean of its voxels (measured) or,
// for a cell filled by the closing, its centre (not measured; never used to fit lines).
struct ContourRing {
  std::vector<Eigen::Vector2d> points;
  std::vector<char> measured;
};

ContourRing ContourPoints(const PlaneGrid& grid, const std::vector<cv::Point>& contour) {
  ContourRing ring;
  std::vector<Eigen::Vector2d>& points = ring.points;
  points.reserve(contour.size());
  for (const cv::Point& p : contour) {
    const int col = p.x - kPad, row = p.y - kPad;
    const size_t cell = static_cast<size_t>(row) * grid.cols + col;
    if (col >= 0 && row >= 0 && col < grid.cols && row < grid.rows && grid.counts[cell] > 0) {
      points.push_back((grid.sums[cell] / grid.counts[cell]).cast<double>());
      ring.measured.push_back(1);
    } else {
      points.emplace_back(grid.min.x() + (col + 0.5) * grid.cell,
                          grid.min.y() + (row + 0.5) * grid.cell);
      ring.measured.push_back(0);
    }
  }
  return ring;
}

double DistanceToChord(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length = ab.norm();
  if (length < 1e-12) return (p - a).norm();
  return std::abs(ab.x() * (p.y() - a.y()) - ab.y() * (p.x() - a.x())) / length;
}

// Douglas-Peucker split of points[first..last] (inclusive) into pieces within tolerance.
void SplitPieces(const std::vector<Eigen::Vector2d>& points, int first, int last, double tolerance,
                 std::vector<std::pair<int, int>>* pieces) {
  std::vector<std::pair<int, int>> stack = {{first, last}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    double worst = 0.0;
    int split = -1;
    for (int k = a + 1; k < b; ++k) {
      const double d = DistanceToChord(points[k], points[a], points[b]);
      if (d > worst) {
        worst = d;
        split = k;
      }
    }
    if (worst > tolerance && split > 0) {
      stack.emplace_back(split, b);
      stack.emplace_back(a, split);
    } else {
      pieces->emplace_back(a, b);
    }
  }
}

// Principal line (mean, unit direction) of the points selected by `use`.
template <typename Use>
bool PrincipalLine(const std::vector<Eigen::Vector2d>& points, int first, int last, Use use,
                   Eigen::Vector2d* mean, Eigen::Vector2d* direction) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int count = 0;
  for (int k = first; k <= last; ++k) {
    if (use(k)) {
      sum += points[k];
      ++count;
    }
  }
  if (count < 3) return false;
  *mean = sum / count;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (int k = first; k <= last; ++k) {
    if (!use(k)) continue;
    const Eigen::Vector2d d = points[k] - *mean;
    scatter += d * d.transpose();
  }
  const double angle = 0.5 * std::atan2(2.0 * scatter(0, 1), scatter(0, 0) - scatter(1, 1));
  *direction = {std::cos(angle), std::sin(angle)};
  return true;
}

// Robust least-squares line through the measured points of ring[first..last]: fitted, then
// refitted twice on the points within `band` of it (rounded corners and notches of sparse
// spots drop out). Endpoints are the extreme inlier projections. False when fewer than
// min_inlier_fraction of the measured points are inliers.
bool FitPiece(const ContourRing& ring, int first, int last, double band, double min_inlier_fraction,
              Eigen::Vector2d* p1, Eigen::Vector2d* p2) {
  const std::vector<Eigen::Vector2d>& points = ring.points;
  Eigen::Vector2d mean, direction;
  auto measured = [&](int k) { return ring.measured[k] != 0; };
  auto inlier = [&](int k) {
    const Eigen::Vector2d d = points[k] - mean;
    return measured(k) && std::abs(direction.x() * d.y() - direction.y() * d.x()) <= band;
  };
  if (!PrincipalLine(points, first, last, measured, &mean, &direction)) return false;
  for (int iteration = 0; iteration < 3; ++iteration) {
    Eigen::Vector2d new_mean, new_direction;
    if (!PrincipalLine(points, first, last, inlier, &new_mean, &new_direction)) return false;
    mean = new_mean;
    direction = new_direction;
  }
  int inliers = 0, measured_count = 0;
  double t_min = 1e300, t_max = -1e300;
  for (int k = first; k <= last; ++k) {
    measured_count += measured(k);
    if (!inlier(k)) continue;
    ++inliers;
    const double t = direction.dot(points[k] - mean);
    t_min = std::min(t_min, t);
    t_max = std::max(t_max, t);
  }
  if (inliers < min_inlier_fraction * measured_count) return false;
  *p1 = mean + t_min * direction;
  *p2 = mean + t_max * direction;
  return true;
}

// The merge half of split-and-merge: neighbouring pieces whose union has a robust line with 90%
// of its points within `tolerance` become one (the split compares with chords between noisy
// endpoints, which cuts straight noisy edges at notches).
void MergePieces(const ContourRing& ring, double tolerance,
                 std::vector<std::pair<int, int>>* pieces) {
  bool merged = true;
  Eigen::Vector2d p1, p2;
  while (merged && pieces->size() > 1) {
    merged = false;
    for (size_t k = 0; k + 1 < pieces->size(); ++k) {
      const int first = (*pieces)[k].first, last = (*pieces)[k + 1].second;
      if (!FitPiece(ring, first, last, tolerance, 0.9, &p1, &p2)) continue;
      (*pieces)[k].second = last;
      pieces->erase(pieces->begin() + k + 1);
      merged = true;
    }
  }
}

}  // namespace

PlaneGrid BuildPlaneGrid(const PlaneRegion& plane, const VoxelCloud& voxels, double cell,
                         int closing_cells) {
  PlaneGrid grid;
  grid.origin = plane.centroid;
  PlaneAxes(plane.normal, &grid.u_axis, &grid.v_axis);
  std::vector<Eigen::Vector2d> st;
  st.reserve(plane.voxels.size());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (const std::vector<int>* list : {&plane.voxels, &plane.shared_voxels}) {
    for (const int i : *list) {
      // Projected onto the plane: shared voxels lie up to max_plane_distance_m off it.
      st.push_back(grid.ToPlane(voxels.centroids[i].cast<double>()));
      lo = lo.cwiseMin(st.back());
      hi = hi.cwiseMax(st.back());
    }
  }
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(0.0);
  const double cells = (extent.x() / cell + 1) * (extent.y() / cell + 1);
  if (cells > kMaxGridCells) cell *= std::sqrt(cells / kMaxGridCells);
  grid.cell = cell;
  grid.min = lo - Eigen::Vector2d::Constant(0.5 * cell);
  grid.cols = static_cast<int>(std::floor(extent.x() / cell)) + 2;
  grid.rows = static_cast<int>(std::floor(extent.y() / cell)) + 2;
  cv::Mat image = cv::Mat::zeros(grid.rows + 2 * kPad, grid.cols + 2 * kPad, CV_8U);
  grid.sums.assign(static_cast<size_t>(grid.rows) * grid.cols, Eigen::Vector2f::Zero());
  grid.counts.assign(grid.sums.size(), 0);
  for (const Eigen::Vector2d& p : st) {
    const int col = std::clamp(static_cast<int>((p.x() - grid.min.x()) / cell), 0, grid.cols - 1);
    const int row = std::clamp(static_cast<int>((p.y() - grid.min.y()) / cell), 0, grid.rows - 1);
    image.at<uint8_t>(row + kPad, col + kPad) = 255;
    const size_t index = static_cast<size_t>(row) * grid.cols + col;
    grid.sums[index] += p.cast<float>();
    ++grid.counts[index];
  }
  if (closing_cells > 0) {
    const int size = 2 * closing_cells + 1;
    cv::morphologyEx(image, image, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_RECT, cv::Size(size, size)));
  }
  grid.occupied.resize(static_cast<size_t>(grid.rows) * grid.cols);
  for (int row = 0; row < grid.rows; ++row) {
    const uint8_t* source = image.ptr<uint8_t>(row + kPad) + kPad;
    std::copy(source, source + grid.cols,
              grid.occupied.begin() + static_cast<size_t>(row) * grid.cols);
  }
  const int occupied = cv::countNonZero(image);
  grid.area_m2 = occupied * cell * cell;
  const auto measured =
      std::count_if(grid.counts.begin(), grid.counts.end(), [](uint16_t c) { return c > 0; });
  grid.fill_ratio = occupied > 0 ? static_cast<double>(measured) / occupied : 0.0;
  return grid;
}

void ContourSegments(const PlaneGrid& grid, double split_tolerance_m, double min_length_m,
                     std::vector<Segment3d>* segments) {
  cv::Mat image = cv::Mat::zeros(grid.rows + 2 * kPad, grid.cols + 2 * kPad, CV_8U);
  for (int row = 0; row < grid.rows; ++row) {
    std::copy_n(grid.occupied.begin() + static_cast<size_t>(row) * grid.cols, grid.cols,
                image.ptr<uint8_t>(row + kPad) + kPad);
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(image, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  const int min_cells = static_cast<int>(min_length_m / grid.cell);
  for (const std::vector<cv::Point>& contour : contours) {
    if (static_cast<int>(contour.size()) < 2 * min_cells) continue;
    ContourRing contour_ring = ContourPoints(grid, contour);
    std::vector<Eigen::Vector2d>& ring = contour_ring.points;
    // Start the closed contour at the point farthest from its first point, then close it.
    int far = 0;
    double far_distance = -1.0;
    for (size_t k = 0; k < ring.size(); ++k) {
      const double d = (ring[k] - ring[0]).squaredNorm();
      if (d > far_distance) {
        far_distance = d;
        far = static_cast<int>(k);
      }
    }
    std::rotate(ring.begin(), ring.begin() + far, ring.end());
    std::rotate(contour_ring.measured.begin(), contour_ring.measured.begin() + far,
                contour_ring.measured.end());
    ring.push_back(ring.front());
    contour_ring.measured.push_back(contour_ring.measured.front());
    std::vector<std::pair<int, int>> pieces;
    const int n = static_cast<int>(ring.size()) - 1;
    SplitPieces(ring, 0, n - far, split_tolerance_m, &pieces);
    SplitPieces(ring, n - far, n, split_tolerance_m, &pieces);
    MergePieces(contour_ring, split_tolerance_m, &pieces);
    for (const auto& [first, last] : pieces) {
      Eigen::Vector2d p1, p2;
      if (!FitPiece(contour_ring, first, last, 0.5 * grid.cell, 0.7, &p1, &p2) ||
          (p2 - p1).norm() < min_length_m) {
        continue;
      }
      segments->emplace_back(grid.ToWorld(p1), grid.ToWorld(p2));
    }
  }
}

}  // namespace lineloc::core::internal
