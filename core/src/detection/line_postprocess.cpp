// Post-processing of detected 2D segments: merging collinear fragments, dropping short ones,
// suppressing near-duplicate parallels. Pure geometry; no OpenCV.
#include <algorithm>
#include <cmath>

#include "lineloc/core/line_detector.h"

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

bool CanMerge(const Segment2d& longer, const Segment2d& shorter,
              const LinePostprocessOptions& options) {
  if (longer.AngleToDeg(shorter) > options.merge_max_angle_deg) return false;
  if (!WithinOffset(longer, shorter, options.merge_max_offset_px)) return false;
  double t_min = 0.0, t_max = 0.0;
  ProjectedInterval(longer, shorter, &t_min, &t_max);
  const double gap = std::max({0.0, t_min - longer.Length(), -t_max});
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

}  // namespace

std::vector<Segment2d> MergeCollinearSegments(std::vector<Segment2d> segments,
                                              const LinePostprocessOptions& options) {
  SortLongestFirst(&segments);
  std::vector<bool> alive(segments.size(), true);
  bool changed = true;
  while (changed) {
    changed = false;
    for (size_t i = 0; i < segments.size(); ++i) {
      if (!alive[i]) continue;
      for (size_t j = 0; j < segments.size(); ++j) {
        if (j == i || !alive[j]) continue;
        const bool i_longer = segments[i].Length() >= segments[j].Length();
        const Segment2d& longer = i_longer ? segments[i] : segments[j];
        const Segment2d& shorter = i_longer ? segments[j] : segments[i];
        if (!CanMerge(longer, shorter, options)) continue;
        segments[i] = MergePair(longer, shorter);
        alive[j] = false;
        changed = true;
      }
    }
  }
  std::vector<Segment2d> merged;
  for (size_t i = 0; i < segments.size(); ++i) {
    if (alive[i]) merged.push_back(segments[i]);
  }
  return merged;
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
