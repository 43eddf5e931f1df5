// The line support of a pose: how much of the frame's detected line length the map explains.
#include "lineloc/core/registration/registration.h"

#include <algorithm>
#include <cmath>

namespace lineloc::core {
namespace {

// Support of the detected segment `d` by one projected map segment `m`: the length of d's
// stretch that projects onto m (overlap along m), weighted by 1 - e / tol where e is the larger
// distance of d's endpoints to m's infinite line; 0 when e >= tol or the angle reaches the gate.
double SegmentSupport(const Segment2d& d, const Segment2d& m, double tol_px, double max_angle_deg) {
  const double m_length = m.Length();
  if (m_length <= 0.0 || d.AngleToDeg(m) >= max_angle_deg) return 0.0;
  const double e =
      std::max(std::abs(m.SignedDistanceToLine(d.p1)), std::abs(m.SignedDistanceToLine(d.p2)));
  if (e >= tol_px) return 0.0;
  const Eigen::Vector2d u = m.Direction();
  const double t1 = u.dot(d.p1 - m.p1), t2 = u.dot(d.p2 - m.p1);
  const double overlap = std::min(std::max(t1, t2), m_length) - std::max(std::min(t1, t2), 0.0);
  return overlap > 0.0 ? overlap * (1.0 - e / tol_px) : 0.0;
}

}  // namespace

LineSupport ScoreLineSupport(const LineMap& map, const Camera& camera,
                             const std::vector<Segment2d>& lines, const Rigid3d& cam_from_map,
                             double tol_px, double max_angle_deg) {
  std::vector<VisibleLine> visible;
  ComputeVisibleLines(map, camera, cam_from_map, VisibilityOptions(), &visible);
  std::vector<const Segment2d*> projected;
  for (const VisibleLine& v : visible) {
    if (v.state != VisibleLine::kCulled) projected.push_back(&v.projected);
  }
  LineSupport support;
  for (const Segment2d& d : lines) {
    const double length = d.Length();
    if (!(length > 0.0)) continue;
    support.total_px += length;
    // The best single map line: a detected segment is one line, so its support is not summed
    // over near-duplicate map lines.
    double best = 0.0;
    for (const Segment2d* m : projected) {
      best = std::max(best, SegmentSupport(d, *m, tol_px, max_angle_deg));
    }
    support.supported_px += std::min(best, length);
    support.supported_lines += best > 0.0;
  }
  return support;
}

}  // namespace lineloc::core
