#include "lineloc/core/lines.h"

#include "lineloc/core/rigid3.h"

#include <algorithm>
#include <cmath>

namespace lineloc::core {

Eigen::Vector2d Segment2d::Direction() const {
  const Eigen::Vector2d d = p2 - p1;
  const double n = d.norm();
  return n > 0 ? Eigen::Vector2d(d / n) : Eigen::Vector2d::Zero();
}

Eigen::Vector3d Segment2d::Coefficients() const {
  // The line through p1, p2 is their homogeneous cross product; scale so that a^2 + b^2 = 1.
  const Eigen::Vector3d l =
      Eigen::Vector3d(p1.x(), p1.y(), 1.0).cross(Eigen::Vector3d(p2.x(), p2.y(), 1.0));
  const double n = l.head<2>().norm();
  return n > 0 ? Eigen::Vector3d(l / n) : Eigen::Vector3d::Zero();
}

double Segment2d::SignedDistanceToLine(const Eigen::Vector2d& p) const {
  const Eigen::Vector3d l = Coefficients();
  return l.x() * p.x() + l.y() * p.y() + l.z();
}

double Segment2d::DistanceToSegment(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = p2 - p1;
  const double len2 = d.squaredNorm();
  if (len2 <= 0) return (p - p1).norm();
  const double t = std::clamp((p - p1).dot(d) / len2, 0.0, 1.0);
  return (p - (p1 + t * d)).norm();
}

double Segment2d::AngleToDeg(const Segment2d& other) const {
  const double c = std::abs(Direction().dot(other.Direction()));
  return std::acos(std::min(1.0, c)) * kRadToDeg;
}

Eigen::Vector3d Segment3d::Direction() const {
  const Eigen::Vector3d d = p2 - p1;
  const double n = d.norm();
  return n > 0 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::Zero();
}

double Segment3d::DistanceToSegment(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p2 - p1;
  const double len2 = d.squaredNorm();
  if (len2 <= 0) return (p - p1).norm();
  const double t = std::clamp((p - p1).dot(d) / len2, 0.0, 1.0);
  return (p - (p1 + t * d)).norm();
}

Eigen::AlignedBox3d LineMap::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const Segment3d& s : segments) {
    box.extend(s.p1);
    box.extend(s.p2);
  }
  return box;
}

}  // namespace lineloc::core
