#include "segment_merge.h"

#include <algorithm>
#include <cmath>

namespace lineloc::core::internal {
namespace {

// A merged line: point + t * direction for t in [t0, t1].
struct MergedLine {
  Eigen::Vector3d point;
  Eigen::Vector3d direction;
  double t0 = 0.0, t1 = 0.0;
  int priority = 0;

  Segment3d Segment() const { return {point + t0 * direction, point + t1 * direction}; }
};

MergedLine FromSegment(const Segment3d& s, int priority) {
  MergedLine line;
  line.point = s.p1;
  line.direction = s.Direction();
  line.t1 = s.Length();
  line.priority = priority;
  return line;
}

constexpr double kMaxDuplicateAngleDeg = 10.0;

// A lower-priority segment along a higher-priority (intersection) line is a duplicate of it when
// it overlaps the line's extent and either both its endpoints are within anchored_distance_m of
// the line (the distance bounds the angle) or its midpoint is and it is within 10 degrees
// (contour lines of short or sparse edges are tilted by the grid). Duplicates do not stretch the
// line: its extent comes from both planes' support, contour ends overshoot corners by a cell.
bool IsDuplicateOfAnchor(const Segment3d& s, const MergeOptions& options, const MergedLine& line) {
  double t[3], distance[3];
  const Eigen::Vector3d points[3] = {s.p1, s.p2, s.Midpoint()};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d d = points[k] - line.point;
    t[k] = d.dot(line.direction);
    distance[k] = (d - t[k] * line.direction).norm();
  }
  const double lo = std::min(t[0], t[1]), hi = std::max(t[0], t[1]);
  if (lo > line.t1 + options.max_gap_m || hi < line.t0 - options.max_gap_m) return false;
  const double limit = options.anchored_distance_m;
  if (distance[0] <= limit && distance[1] <= limit) return true;
  const double cos_duplicate = std::cos(kMaxDuplicateAngleDeg * M_PI / 180.0);
  return distance[2] <= limit && std::abs(s.Direction().dot(line.direction)) >= cos_duplicate;
}

// Extends `line` by `s` when they are one line; false otherwise.
bool TryAbsorb(const Segment3d& s, int priority, const MergeOptions& options, double cos_angle,
               MergedLine* line) {
  if (line->priority > priority) return IsDuplicateOfAnchor(s, options, *line);
  if (std::abs(s.Direction().dot(line->direction)) < cos_angle) return false;
  double t[2];
  const Eigen::Vector3d* ends[2] = {&s.p1, &s.p2};
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d d = *ends[k] - line->point;
    t[k] = d.dot(line->direction);
    if ((d - t[k] * line->direction).norm() > options.max_distance_m) return false;
  }
  const double lo = std::min(t[0], t[1]), hi = std::max(t[0], t[1]);
  if (lo > line->t1 + options.max_gap_m || hi < line->t0 - options.max_gap_m) return false;
  line->t0 = std::min(line->t0, lo);
  line->t1 = std::max(line->t1, hi);
  return true;
}

// One greedy pass; returns true when anything merged.
bool MergePass(const MergeOptions& options, double cos_angle, std::vector<MergedLine>* lines) {
  std::sort(lines->begin(), lines->end(), [](const MergedLine& a, const MergedLine& b) {
    if (a.priority != b.priority) return a.priority > b.priority;
    return a.t1 - a.t0 > b.t1 - b.t0;
  });
  std::vector<MergedLine> merged;
  for (const MergedLine& candidate : *lines) {
    const Segment3d s = candidate.Segment();
    bool absorbed = false;
    for (MergedLine& line : merged) {
      if (TryAbsorb(s, candidate.priority, options, cos_angle, &line)) {
        absorbed = true;
        break;
      }
    }
    if (!absorbed) merged.push_back(candidate);
  }
  const bool changed = merged.size() != lines->size();
  lines->swap(merged);
  return changed;
}

}  // namespace

std::vector<Segment3d> MergeSegments(std::vector<CandidateSegment> candidates,
                                     const MergeOptions& options) {
  const double cos_angle = std::cos(options.max_angle_deg * M_PI / 180.0);
  std::vector<MergedLine> lines;
  lines.reserve(candidates.size());
  for (const CandidateSegment& c : candidates) {
    if (c.segment.Length() > 1e-9) lines.push_back(FromSegment(c.segment, c.priority));
  }
  for (int pass = 0; pass < 10 && MergePass(options, cos_angle, &lines); ++pass) {
  }
  std::vector<Segment3d> out;
  for (const MergedLine& line : lines) {
    if (line.t1 - line.t0 >= options.min_length_m) out.push_back(line.Segment());
  }
  return out;
}

}  // namespace lineloc::core::internal
