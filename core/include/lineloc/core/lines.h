#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace lineloc::core {

// A finite 2D segment in pixels.
struct Segment2d {
  Eigen::Vector2d p1 = Eigen::Vector2d::Zero();
  Eigen::Vector2d p2 = Eigen::Vector2d::Zero();

  Segment2d() = default;
  Segment2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b) : p1(a), p2(b) {}

  double Length() const { return (p2 - p1).norm(); }
  Eigen::Vector2d Midpoint() const { return 0.5 * (p1 + p2); }
  // Unit direction p1 -> p2 (zero for a degenerate segment).
  Eigen::Vector2d Direction() const;
  // Infinite line a x + b y + c = 0 with a^2 + b^2 = 1 (zero vector for a degenerate segment).
  Eigen::Vector3d Coefficients() const;
  // Signed distance of p to the infinite line, pixels.
  double SignedDistanceToLine(const Eigen::Vector2d& p) const;
  // Distance of p to the finite segment, pixels.
  double DistanceToSegment(const Eigen::Vector2d& p) const;
  // Angle in [0, 90] degrees between the undirected lines.
  double AngleToDeg(const Segment2d& other) const;
};

// A finite 3D segment in metres.
struct Segment3d {
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d p2 = Eigen::Vector3d::Zero();

  Segment3d() = default;
  Segment3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b) : p1(a), p2(b) {}

  double Length() const { return (p2 - p1).norm(); }
  Eigen::Vector3d Midpoint() const { return 0.5 * (p1 + p2); }
  Eigen::Vector3d Direction() const;
  double DistanceToSegment(const Eigen::Vector3d& p) const;
};

// The prior 3D line map. A line's id is its index in `segments` (its 0-based line in line_3d.txt).
struct LineMap {
  std::vector<Segment3d> segments;

  size_t size() const { return segments.size(); }
  bool empty() const { return segments.empty(); }
  Eigen::AlignedBox3d Bounds() const;
};

}  // namespace lineloc::core
