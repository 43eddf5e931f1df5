// 2D clipping of noisy simulated segments to the image (map lines are clipped by visibility.h).
#include "lineloc/core/simulation/simulation.h"

#include "simulation_internal.h"

#include <algorithm>

namespace lineloc::core {
namespace internal {

// Liang-Barsky: parameters [t0, t1] of p(t) = a + t (b - a), t in [0, 1], inside the box.
bool ClipToRectangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width,
                     double height, double* t0, double* t1) {
  const Eigen::Vector2d d = b - a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x(), width - a.x(), a.y(), height - a.y()};
  *t0 = 0.0;
  *t1 = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      *t0 = std::max(*t0, r);
    } else {
      *t1 = std::min(*t1, r);
    }
    if (*t0 > *t1) return false;
  }
  return true;
}

std::optional<Segment2d> ClipSegment2d(const Segment2d& s, double width, double height) {
  double t0 = 0, t1 = 1;
  if (!ClipToRectangle(s.p1, s.p2, width, height, &t0, &t1)) return std::nullopt;
  const Eigen::Vector2d d = s.p2 - s.p1;
  return Segment2d(s.p1 + t0 * d, s.p1 + t1 * d);
}

}  // namespace internal

}  // namespace lineloc::core
