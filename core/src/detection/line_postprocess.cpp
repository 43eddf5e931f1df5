// Post-processing of detected 2D segments: merging collinear fragments, dropping short ones,
// suppressing near-duplicate parallels. Pure geometry; no OpenCV.
#include "lineloc/core/detection/line_detector.h"

#include <algorithm>
#include <cmath>

namespace lineloc::core {
namespace {

void SortLongestFirst(std::vector<Segment2d>* segments) {
  std::stable_sort(segments->begin(), segments->end(),
                   [](const Segment2d& a, const Segment2d& b) { return a.Length() > b.Length(); });
}

// Interval [t_min, t_max] of `other`'s endpoints projected on `line`'s direction, measured
// from line.p1 (pixels).
void ProjectedInterval(const Segment2d& line, const Segment2d& other, double* t_min,
                       double* t_max) {
  const Eigen::Vector2d d = line.Direction();
  const double t1 = d.dot(other.p1 - line.p1);
  const double t2 = d.dot(other.p2 - line.p1);
  *t_min = std::min(t1, t2);
  *t_max = std::max(t1, t2);
}

// Both endpoints of `other` within `max_offset_px` of the infinite line through `line`.
bool WithinOffset(const Segment2d& line, const Segment2d& other, double max_offset_px) {
  return std::abs(line.SignedDistanceToLine(other.p1)) <= max_offset_px &&
         std::abs(line.SignedDistanceToLine(other.p2)) <= max_offset_px;
}

// A segment with its derived quantities cached for the pairwise tests.
struct Fragment {
  Segment2d segment;
  Eigen::Vector2d direction = Eigen::Vector2d::Zero();
  double length = 0.0;
  double angle_deg = 0.0;  // undirected, in [0, 180)
  bool alive = true;

  explicit Fragment(const Segment2d& s) { Set(s); }
  void Set(const Segment2d& s) {
    segment = s;
    length = s.Length();
    direction = s.Direction();
    angle_deg = std::atan2(direction.y(), direction.x()) * 180.0 / M_PI;
    if (angle_deg < 0.0) angle_deg += 180.0;
    if (angle_deg >= 180.0) angle_deg -= 180.0;
  }
  double Offset(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d r = p - segment.p1;
    return std::abs(direction.x() * r.y() - direction.y() * r.x());
  }
};

bool CanMerge(const Fragment& longer, const Fragment& shorter, double min_cos,
              const LinePostprocessOptions& options) {
  if (std::abs(longer.direction.dot(shorter.direction)) < min_cos) return false;
  if (longer.Offset(shorter.segment.p1) > options.merge_max_offset_px ||
      longer.Offset(shorter.segment.p2) > options.merge_max_offset_px) {
    return false;
  }
  const double t1 = longer.direction.dot(shorter.segment.p1 - longer.segment.p1);
  const double t2 = longer.direction.dot(shorter.segment.p2 - longer.segment.p1);
  const double gap = std::max({0.0, std::min(t1, t2) - longer.length, -std::max(t1, t2)});
  return gap <= options.merge_max_gap_px;
}

// The segment through the length-weighted mean of the two midpoints along their length-weighted
// mean direction, spanning the extreme projections of all four endpoints.
Segment2d MergePair(const Segment2d& a, const Segment2d& b) {
  const double wa = a.Length(), wb = b.Length();
  Eigen::Vector2d db = b.Direction();
  if (db.dot(a.Direction()) < 0.0) db = -db;
  Eigen::Vector2d direction = wa * a.Direction() + wb * db;
  if (direction.norm() < 1e-12) return a;
  direction.normalize();
  const Eigen::Vector2d centre = (wa * a.Midpoint() + wb * b.Midpoint()) / (wa + wb);
  double t_min = 0.0, t_max = 0.0;
  for (const Eigen::Vector2d& p : {a.p1, a.p2, b.p1, b.p2}) {
    const double t = direction.dot(p - centre);
    t_min = std::min(t_min, t);
    t_max = std::max(t_max, t);
  }
  return Segment2d(centre + t_min * direction, centre + t_max * direction);
}

// Tries to merge fragment `i` with `j`; the longer one absorbs the shorter. True on a merge.
bool TryMerge(std::vector<Fragment>* fragments, size_t i, size_t j, double min_cos,
              const LinePostprocessOptions& options) {
  Fragment& a = (*fragments)[i];
  Fragment& b = (*fragments)[j];
  if (!a.alive || !b.alive) return false;
  Fragment& longer = a.length >= b.length ? a : b;
  Fragment& shorter = a.length >= b.length ? b : a;
  if (!CanMerge(longer, shorter, min_cos, options)) return false;
  longer.Set(MergePair(longer.segment, shorter.segment));
  shorter.alive = false;
  return true;
}

// One pass over the pairs whose angles lie within the threshold (fragments sorted by angle,
// with the wrap-around at 180 degrees). Returns the number of merges.
int MergePass(std::vector<Fragment>* fragments, const LinePostprocessOptions& options) {
  std::vector<size_t> order(fragments->size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return (*fragments)[a].angle_deg < (*fragments)[b].angle_deg;
  });
  // A little slack on the window: merged fragments turn slightly within the pass.
  const double window = options.merge_max_angle_deg + 0.5;
  const double min_cos = std::cos(options.merge_max_angle_deg * M_PI / 180.0);
  int merges = 0;
  for (size_t p = 0; p < order.size(); ++p) {
    const double angle = (*fragments)[order[p]].angle_deg;
    for (size_t q = p + 1; q < order.size(); ++q) {
      if ((*fragments)[order[q]].angle_deg - angle > window) break;
      merges += TryMerge(fragments, order[p], order[q], min_cos, options);
    }
    if (angle + window < 180.0) continue;
    for (size_t q = 0; q < p; ++q) {
      if ((*fragments)[order[q]].angle_deg + 180.0 - angle > window) break;
      merges += TryMerge(fragments, order[p], order[q], min_cos, options);
    }
  }
  return merges;
}

}  // namespace

std::vector<Segment2d> MergeCollinearSegments(std::vector<Segment2d> segments,
                                              const LinePostprocessOptions& options) {
  SortLongestFirst(&segments);
  std::vector<Fragment> fragments;
  fragments.reserve(segments.size());
  for (const Segment2d& s : segments) {
    if (s.Length() > 0.0) fragments.emplace_back(s);
  }
  while (MergePass(&fragments, options) > 0) {
    fragments.erase(std::remove_if(fragments.begin(), fragments.end(),
                                   [](const Fragment& f) { return !f.alive; }),
                    fragments.end());
  }
  std::vector<Segment2d> merged;
  merged.reserve(fragments.size());
  for (const Fragment& f : fragments) merged.push_back(f.segment);
  SortLongestFirst(&merged);
  return merged;
}

std::vector<Segment2d> ClipSegmentsToBox(const std::vector<Segment2d>& segments, double x_min,
                                         double y_min, double x_max, double y_max) {
  std::vector<Segment2d> clipped;
  clipped.reserve(segments.size());
  for (const Segment2d& s : segments) {
    const Eigen::Vector2d d = s.p2 - s.p1;
    double t0 = 0.0, t1 = 1.0;
    // p1 + t d inside each half-plane: -d.x t <= p1.x - x_min, d.x t <= x_max - p1.x, ...
    const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
    const double q[4] = {s.p1.x() - x_min, x_max - s.p1.x(), s.p1.y() - y_min, y_max - s.p1.y()};
    bool inside = true;
    for (int k = 0; k < 4 && inside; ++k) {
      if (p[k] == 0.0) {
        inside = q[k] >= 0.0;
      } else if (p[k] < 0.0) {
        t0 = std::max(t0, q[k] / p[k]);
      } else {
        t1 = std::min(t1, q[k] / p[k]);
      }
    }
    if (inside && t0 < t1) clipped.emplace_back(s.p1 + t0 * d, s.p1 + t1 * d);
  }
  return clipped;
}

std::vector<Segment2d> DropShortSegments(std::vector<Segment2d> segments, double min_length_px) {
  segments.erase(std::remove_if(segments.begin(), segments.end(),
                                [&](const Segment2d& s) { return s.Length() < min_length_px; }),
                 segments.end());
  return segments;
}

std::vector<Segment2d> SuppressParallelDuplicates(std::vector<Segment2d> segments,
                                                  const LinePostprocessOptions& options) {
  SortLongestFirst(&segments);
  std::vector<Segment2d> kept;
  for (const Segment2d& candidate : segments) {
    const double length = candidate.Length();
    bool duplicate = false;
    for (const Segment2d& longer : kept) {
      if (longer.AngleToDeg(candidate) > options.nms_max_angle_deg) continue;
      if (!WithinOffset(longer, candidate, options.nms_max_distance_px)) continue;
      double t_min = 0.0, t_max = 0.0;
      ProjectedInterval(longer, candidate, &t_min, &t_max);
      const double overlap = std::min(t_max, longer.Length()) - std::max(t_min, 0.0);
      if (length > 0.0 && overlap >= options.nms_min_overlap * length) {
        duplicate = true;
        break;
      }
    }
    if (!duplicate) kept.push_back(candidate);
  }
  return kept;
}

std::vector<Eigen::Vector2d> DistortedPolyline(const Camera& camera, const Segment2d& undistorted,
                                               double step_px) {
  const int steps = std::max(1, static_cast<int>(std::ceil(undistorted.Length() / step_px)));
  std::vector<Eigen::Vector2d> points;
  points.reserve(steps + 1);
  for (int k = 0; k <= steps; ++k) {
    const double s = static_cast<double>(k) / steps;
    points.push_back(camera.DistortPixel((1.0 - s) * undistorted.p1 + s * undistorted.p2));
  }
  return points;
}

}  // namespace lineloc::core
