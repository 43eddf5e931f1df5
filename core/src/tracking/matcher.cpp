#include "lineloc/core/tracking/matcher.h"

#include "lineloc/core/options.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace lineloc::core {
namespace {

// Undistorted pixel of a camera-frame point; NaN behind the camera so that every gate fails.
Eigen::Vector2d ProjectOrNan(const Camera& camera, const Eigen::Vector3d& p_in_cam) {
  if (!(p_in_cam.z() > 1e-9)) return Eigen::Vector2d::Constant(std::nan(""));
  return camera.UndistortedPixelFromCam(p_in_cam);
}

// Clamps the orthogonal projection of p onto the finite segment [a, b].
Eigen::Vector2d ClampOntoSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                 const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  if (len2 <= 0) return a;
  return a + std::clamp((p - a).dot(d) / len2, 0.0, 1.0) * d;
}

// A 2D line with what every gate needs, computed once.
struct Observed {
  Eigen::Vector2d p1, p2, direction;
  Eigen::Vector3d coefficients;  // a x + b y + c = 0, a^2 + b^2 = 1
  double length = 0;
};

Observed MakeObserved(const Segment2d& s) {
  return {s.p1, s.p2, s.Direction(), s.Coefficients(), s.Length()};
}

// Evaluates the gates for one (observed, projected) pair; fills the record's values and gate
// (kAccepted when every gate passes).
// The angle itself (an acos) is computed only for accepted pairs unless `always_angle` (the
// trace, and the reference matcher, which computes it for every pair as the original does).
void EvaluatePair(const Observed& o, const Eigen::Vector2d& q1, const Eigen::Vector2d& q2,
                  double cos_max_angle, const MatcherOptions& options, bool always_angle,
                  CandidateRecord* record) {
  const Eigen::Vector2d dq = q2 - q1;
  const double q_length = dq.norm();
  const double cos_angle = q_length > 0 ? std::abs(o.direction.dot(dq)) / q_length : 0.0;
  const bool angle_ok = cos_angle >= cos_max_angle;  // NaN (a point behind the camera) fails too
  if (always_angle) {
    record->angle_deg = static_cast<float>(std::acos(std::min(1.0, cos_angle)) * kRadToDeg);
  }
  if (!angle_ok) {
    record->gate = CandidateRecord::kAngle;
    return;
  }
  const Eigen::Vector3d& l = o.coefficients;
  const double distance = std::abs(l.x() * q1.x() + l.y() * q1.y() + l.z()) +
                          std::abs(l.x() * q2.x() + l.y() * q2.y() + l.z());
  record->distance_px = static_cast<float>(distance);
  if (!(distance < options.max_distance_px)) {
    record->gate = CandidateRecord::kDistance;
    return;
  }
  if (q_length < options.min_length_ratio * o.length) {
    record->gate = CandidateRecord::kLength;
    return;
  }
  const double overlap =
      (ClampOntoSegment(q1, o.p1, o.p2) - ClampOntoSegment(q2, o.p1, o.p2)).norm();
  record->overlap_px = static_cast<float>(overlap);
  if (overlap < options.min_overlap_ratio * std::min(q_length, o.length) || overlap <= 0) {
    record->gate = CandidateRecord::kOverlap;
    return;
  }
  record->gate = CandidateRecord::kAccepted;
  if (!always_angle) {
    record->angle_deg = static_cast<float>(std::acos(std::min(1.0, cos_angle)) * kRadToDeg);
  }
}

// Keeps the max_pairs matches of largest overlap (stable), marking the rest over budget.
void ApplyBudget(const MatcherOptions& options, std::vector<LineMatch>* matches,
                 std::vector<CandidateRecord>* candidates) {
  std::stable_sort(matches->begin(), matches->end(), [](const LineMatch& a, const LineMatch& b) {
    return a.overlap_px > b.overlap_px;
  });
  if (static_cast<int>(matches->size()) <= options.max_pairs) return;
  if (candidates) {
    int max_index = 0;
    for (const LineMatch& m : *matches) max_index = std::max(max_index, m.line2d_index);
    std::vector<char> over(max_index + 1, 0);
    for (size_t k = options.max_pairs; k < matches->size(); ++k)
      over[(*matches)[k].line2d_index] = 1;
    for (CandidateRecord& r : *candidates) {
      if (r.gate == CandidateRecord::kAccepted && r.line2d_index <= max_index &&
          over[r.line2d_index]) {
        r.gate = CandidateRecord::kOverBudget;
      }
    }
  }
  matches->resize(options.max_pairs);
}

// The map-side rule (MatcherOptions::collinear_px): the 2D lines matched to one map line are
// grouped; the closest (smallest d = d_s + d_e) is the group's edge; a member whose endpoints are
// on average more than collinear_px from the edge's infinite line cannot be the same image line
// and is rejected; if a clearly separate one (more than 2 collinear_px off: a noisy fragment is
// not) is within ambiguity_margin_px of the edge's d, the group is ambiguous and rejected whole.
// Rejected accepted candidates are marked kAmbiguous.
void RejectAmbiguous(const MatcherOptions& options, size_t lines2d, std::vector<LineMatch>* matches,
                     std::vector<CandidateRecord>* candidates) {
  if (!(options.collinear_px > 0) || matches->size() < 2) return;
  std::vector<int> order(matches->size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  const auto by_map_then_d = [&](int a, int b) {
    const LineMatch &x = (*matches)[a], &y = (*matches)[b];
    if (x.map_id != y.map_id) return x.map_id < y.map_id;
    return x.distance_px != y.distance_px ? x.distance_px < y.distance_px : a < b;
  };
  std::sort(order.begin(), order.end(), by_map_then_d);
  std::vector<char> rejected(lines2d, 0);
  for (size_t g0 = 0, g1 = 0; g0 < order.size(); g0 = g1) {
    const LineMatch& edge = (*matches)[order[g0]];
    for (g1 = g0 + 1; g1 < order.size() && (*matches)[order[g1]].map_id == edge.map_id;) ++g1;
    const Eigen::Vector3d l = edge.observed.Coefficients();
    bool ambiguous = false;
    for (size_t k = g0 + 1; k < g1; ++k) {
      const LineMatch& m = (*matches)[order[k]];
      const double offset = 0.5 * (std::abs(l.dot(m.observed.p1.homogeneous())) +
                                   std::abs(l.dot(m.observed.p2.homogeneous())));
      if (offset <= options.collinear_px) continue;
      rejected[m.line2d_index] = 1;
      ambiguous |= offset > 2.0 * options.collinear_px &&
                   m.distance_px - edge.distance_px < options.ambiguity_margin_px;
    }
    for (size_t k = g0; k < g1 && ambiguous; ++k) rejected[(*matches)[order[k]].line2d_index] = 1;
  }
  std::erase_if(*matches, [&](const LineMatch& m) { return rejected[m.line2d_index] != 0; });
  if (!candidates) return;
  for (CandidateRecord& r : *candidates) {
    if (r.gate == CandidateRecord::kAccepted && rejected[r.line2d_index]) {
      r.gate = CandidateRecord::kAmbiguous;
    }
  }
}

// An accepted candidate's projection, for the image-side rule.
struct Projection {
  int j = -1;  // index into the visible lines
  double distance_px = 0.0;
  Eigen::Vector2d q1, q2;
};

// The image-side rule (MatcherOptions::second_best_margin_px): whether another accepted map line
// whose projection lies clearly apart from the best's (its endpoints on average more than 2
// collinear_px from the best's infinite line: a fragment of the same edge is not apart) has a d
// within the margin of the best's.
bool CloseSecond(const std::vector<Projection>& accepted, const Projection& best,
                 const MatcherOptions& options) {
  const Eigen::Vector2d dq = best.q2 - best.q1;
  const double length = dq.norm();
  if (!(length > 0)) return false;
  const Eigen::Vector2d normal(-dq.y() / length, dq.x() / length);
  for (const Projection& p : accepted) {
    if (p.j == best.j || p.distance_px - best.distance_px >= options.second_best_margin_px) {
      continue;
    }
    const double apart =
        0.5 * (std::abs(normal.dot(p.q1 - best.q1)) + std::abs(normal.dot(p.q2 - best.q1)));
    if (apart > 2.0 * options.collinear_px) return true;
  }
  return false;
}

// Shared by both matchers. `for_each_candidate(i, o, visit)` calls visit(j, q1, q2) for the
// visible lines j worth testing against 2D line i (all of them, or an angle bucket); the best is
// the smallest distance, ties to the smallest j, as a scan in map order gives.
template <typename ForEachCandidate>
void MatchWith(const std::vector<Segment2d>& lines2d, const std::vector<VisibleLine>& visible,
               const MatcherOptions& options, bool always_angle,
               ForEachCandidate&& for_each_candidate, std::vector<LineMatch>* matches,
               std::vector<CandidateRecord>* candidates) {
  matches->clear();
  if (candidates) candidates->clear();
  const double cos_max_angle = std::cos(options.max_angle_deg * kDegToRad);
  const bool image_side_rule = options.collinear_px > 0 && options.second_best_margin_px > 0;
  std::vector<Projection> accepted;  // this 2D line's accepted candidates (image-side rule)
  // The lines the image-side rule left unmatched, and their candidate records [first, end): put
  // back when the frame is too sparse for the rule (second_best_min_lines).
  std::vector<LineMatch> held;
  std::vector<std::pair<size_t, size_t>> held_records;
  for (size_t i = 0; i < lines2d.size(); ++i) {
    const Observed o = MakeObserved(lines2d[i]);
    if (o.length <= 0 || o.length < options.min_line_length_px) continue;
    const size_t first_record = candidates ? candidates->size() : 0;
    int best = -1;
    CandidateRecord best_record;
    accepted.clear();
    size_t best_accepted = 0;  // the best's entry in `accepted`
    for_each_candidate(o, [&](size_t j, const Eigen::Vector2d& q1, const Eigen::Vector2d& q2) {
      CandidateRecord record;
      record.line2d_index = static_cast<int>(i);
      record.map_id = visible[j].map_id;
      EvaluatePair(o, q1, q2, cos_max_angle, options, always_angle, &record);
      if (record.gate == CandidateRecord::kAccepted && image_side_rule) {
        accepted.push_back({static_cast<int>(j), record.distance_px, q1, q2});
      }
      if (record.gate == CandidateRecord::kAccepted &&
          (best < 0 || record.distance_px < best_record.distance_px ||
           (record.distance_px == best_record.distance_px && static_cast<int>(j) < best))) {
        best = static_cast<int>(j);
        best_record = record;
        best_accepted = accepted.empty() ? 0 : accepted.size() - 1;
      }
      if (candidates) candidates->push_back(record);
    });
    const bool close_second =
        best >= 0 && accepted.size() > 1 && CloseSecond(accepted, accepted[best_accepted], options);
    if (candidates) {
      for (size_t k = first_record; k < candidates->size(); ++k) {
        CandidateRecord& r = (*candidates)[k];
        if (r.gate != CandidateRecord::kAccepted) continue;
        if (close_second) {
          r.gate = CandidateRecord::kCloseSecond;
        } else if (r.map_id != best_record.map_id) {
          r.gate = CandidateRecord::kNotBest;
        }
      }
    }
    if (best < 0) continue;
    const LineMatch match{
        static_cast<int>(i),          visible[best].map_id,  lines2d[i],
        visible[best].clipped_in_map, best_record.angle_deg, best_record.distance_px,
        best_record.overlap_px};
    if (close_second) {
      held.push_back(match);
      held_records.emplace_back(first_record, candidates ? candidates->size() : 0);
    } else {
      matches->push_back(match);
    }
  }
  if (!held.empty() &&
      static_cast<int>(matches->size() + held.size()) < options.second_best_min_lines) {
    // A sparse view needs every line: the rule stands down, each held line takes its best.
    for (size_t h = 0; h < held.size(); ++h) {
      for (size_t k = held_records[h].first; k < held_records[h].second; ++k) {
        CandidateRecord& r = (*candidates)[k];
        if (r.gate != CandidateRecord::kCloseSecond) continue;
        r.gate =
            r.map_id == held[h].map_id ? CandidateRecord::kAccepted : CandidateRecord::kNotBest;
      }
    }
    std::vector<LineMatch> merged;
    merged.reserve(matches->size() + held.size());
    std::merge(
        matches->begin(), matches->end(), held.begin(), held.end(), std::back_inserter(merged),
        [](const LineMatch& a, const LineMatch& b) { return a.line2d_index < b.line2d_index; });
    matches->swap(merged);
  }
  RejectAmbiguous(options, lines2d.size(), matches, candidates);
  ApplyBudget(options, matches, candidates);
}

// Visible lines sorted by the angle of their projection in [0, pi), to visit only those within
// theta0 of a 2D line's angle.
class AngleBuckets {
 public:
  AngleBuckets(const std::vector<Eigen::Vector4d>& projected, const std::vector<char>& usable) {
    for (size_t j = 0; j < projected.size(); ++j) {
      if (!usable[j]) continue;
      const Eigen::Vector4d& p = projected[j];
      const double angle = LineAngle(p[2] - p[0], p[3] - p[1]);
      if (std::isfinite(angle)) entries_.push_back({angle, static_cast<int>(j)});
    }
    std::sort(entries_.begin(), entries_.end());
  }
  static double LineAngle(double dx, double dy) {
    double angle = std::atan2(dy, dx);
    if (angle < 0) angle += M_PI;
    return angle >= M_PI ? angle - M_PI : angle;
  }
  // Calls visit(j) for every entry with angle in [lo, hi] (radians, may wrap around pi).
  template <typename Visit>
  void ForRange(double lo, double hi, Visit&& visit) const {
    if (lo < 0) {
      Scan(lo + M_PI, M_PI, visit);
      lo = 0;
    }
    if (hi >= M_PI) {
      Scan(0, hi - M_PI, visit);
      hi = M_PI;
    }
    Scan(lo, hi, visit);
  }

 private:
  template <typename Visit>
  void Scan(double lo, double hi, Visit& visit) const {
    auto it = std::lower_bound(entries_.begin(), entries_.end(), std::make_pair(lo, -1));
    for (; it != entries_.end() && it->first <= hi; ++it) visit(static_cast<size_t>(it->second));
  }
  std::vector<std::pair<double, int>> entries_;
};

}  // namespace

bool MatcherOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = std::string("matcher: ") + what;
    return false;
  };
  if (!(max_angle_deg > 0 && max_angle_deg <= 90)) return fail("max_angle_deg must be in (0, 90]");
  if (!(max_distance_px > 0)) return fail("max_distance_px must be positive");
  if (!(min_length_ratio >= 0)) return fail("min_length_ratio must be >= 0");
  if (!(min_overlap_ratio >= 0 && min_overlap_ratio <= 1)) {
    return fail("min_overlap_ratio must be in [0, 1]");
  }
  if (max_pairs < 1 || max_pairs > 100000) return fail("max_pairs must be in [1, 100000]");
  if (!(min_line_length_px >= 0)) return fail("min_line_length_px must be >= 0");
  if (!(collinear_px >= 0)) return fail("collinear_px must be >= 0 (0: off)");
  if (!(ambiguity_margin_px >= 0)) return fail("ambiguity_margin_px must be >= 0");
  if (!(second_best_margin_px >= 0)) return fail("second_best_margin_px must be >= 0 (0: off)");
  if (second_best_min_lines < 0) return fail("second_best_min_lines must be >= 0");
  return true;
}

void MatcherOptions::VisitFields(FieldVisitor* v) {
  v->Field("max_angle_deg", &max_angle_deg, "angle gate theta0, degrees");
  v->Field("max_distance_px", &max_distance_px,
           "distance gate d0 on d_s + d_e (projected 3D endpoints to the 2D line), px");
  v->Field("min_length_ratio", &min_length_ratio,
           "projected 3D length must be at least this times the 2D length");
  v->Field("min_overlap_ratio", &min_overlap_ratio,
           "overlap must be at least this times the shorter of the two segments");
  v->Field("max_pairs", &max_pairs, "M0: pairs kept per frame, largest overlap first");
  v->Field("min_line_length_px", &min_line_length_px, "2D lines shorter than this are ignored, px");
  v->Field("collinear_px", &collinear_px,
           "2D lines matched to one map line: keep the closest and those within this of its line "
           "(fragments); reject the others as ambiguous (near-parallel copies), px; 0: off");
  v->Field("ambiguity_margin_px", &ambiguity_margin_px,
           "a rejected copy within this of the kept line's d: reject the whole group, px");
  v->Field("second_best_margin_px", &second_best_margin_px,
           "a 2D line whose second-best map line, clearly apart from the best one (more than 2 "
           "collinear_px), has a d within this of the best's is left unmatched, px; 0: off");
  v->Field("second_best_min_lines", &second_best_min_lines,
           "the image-side rule stands down in a frame where fewer 2D lines than this find a map "
           "line (a sparse view needs every line)");
}

MatcherOptions MatcherOptions::Shrunk(double factor) const {
  MatcherOptions shrunk = *this;
  shrunk.max_angle_deg *= factor;
  shrunk.max_distance_px *= factor;
  return shrunk;
}

const char* GateName(CandidateRecord::Gate gate) {
  switch (gate) {
    case CandidateRecord::kAccepted:
      return "accepted";
    case CandidateRecord::kAngle:
      return "angle";
    case CandidateRecord::kDistance:
      return "distance";
    case CandidateRecord::kLength:
      return "length";
    case CandidateRecord::kOverlap:
      return "overlap";
    case CandidateRecord::kNotBest:
      return "not-best";
    case CandidateRecord::kOverBudget:
      return "over-budget";
    case CandidateRecord::kAmbiguous:
      return "ambiguous";
    case CandidateRecord::kCloseSecond:
      return "close-second";
  }
  return "unknown";
}

void MatchLines(const std::vector<Segment2d>& lines2d, const std::vector<VisibleLine>& visible,
                const Camera& camera, const Rigid3d& cam_from_map, const MatcherOptions& options,
                std::vector<LineMatch>* matches, std::vector<CandidateRecord>* candidates) {
  // Each visible line is projected once; the pair loop then only does 2D arithmetic. Without a
  // trace only the lines in the 2D line's angle bucket are visited (the same result: the angle
  // gate rejects every other one).
  const Eigen::Matrix3d rotation = cam_from_map.RotationMatrix();
  std::vector<Eigen::Vector4d> projected(visible.size(), Eigen::Vector4d::Zero());
  std::vector<char> usable(visible.size(), 0);
  for (size_t j = 0; j < visible.size(); ++j) {
    if (visible[j].state == VisibleLine::kCulled) continue;
    const Segment3d& s = visible[j].clipped_in_map;
    projected[j] << ProjectOrNan(camera, rotation * s.p1 + cam_from_map.translation),
        ProjectOrNan(camera, rotation * s.p2 + cam_from_map.translation);
    usable[j] = 1;
  }
  const auto visit_projected = [&](auto& visit, size_t j) {
    visit(j, Eigen::Vector2d(projected[j].head<2>()), Eigen::Vector2d(projected[j].tail<2>()));
  };
  if (candidates) {
    MatchWith(
        lines2d, visible, options, true,
        [&](const Observed&, auto&& visit) {
          for (size_t j = 0; j < visible.size(); ++j) {
            if (usable[j]) visit_projected(visit, j);
          }
        },
        matches, candidates);
    return;
  }
  // Within the bucket, d = |l.q1| + |l.q2| >= 2 |l.mid| rejects most lines (they are parallel
  // but elsewhere in the image: map lines are mostly Manhattan) with one dot product.
  std::vector<Eigen::Vector2d> midpoints(visible.size());
  for (size_t j = 0; j < visible.size(); ++j) {
    midpoints[j] = 0.5 * (projected[j].head<2>() + projected[j].tail<2>());
  }
  const AngleBuckets buckets(projected, usable);
  const double margin = options.max_angle_deg * kDegToRad + 1e-6;
  MatchWith(
      lines2d, visible, options, false,
      [&](const Observed& o, auto&& visit) {
        const double angle = AngleBuckets::LineAngle(o.direction.x(), o.direction.y());
        const Eigen::Vector3d& l = o.coefficients;
        buckets.ForRange(angle - margin, angle + margin, [&](size_t j) {
          const double mid = l.x() * midpoints[j].x() + l.y() * midpoints[j].y() + l.z();
          if (2.0 * std::abs(mid) < options.max_distance_px) visit_projected(visit, j);
        });
      },
      matches, nullptr);
}

void MatchLinesBruteForce(const std::vector<Segment2d>& lines2d,
                          const std::vector<VisibleLine>& visible, const Camera& camera,
                          const Rigid3d& cam_from_map, const MatcherOptions& options,
                          std::vector<LineMatch>* matches,
                          std::vector<CandidateRecord>* candidates) {
  const Eigen::Matrix3d rotation = cam_from_map.RotationMatrix();
  MatchWith(
      lines2d, visible, options, true,
      [&](const Observed&, auto&& visit) {
        for (size_t j = 0; j < visible.size(); ++j) {
          if (visible[j].state == VisibleLine::kCulled) continue;
          const Segment3d& s = visible[j].clipped_in_map;
          const Eigen::Vector3d a = rotation * s.p1 + cam_from_map.translation;
          const Eigen::Vector3d b = rotation * s.p2 + cam_from_map.translation;
          visit(j, ProjectOrNan(camera, a), ProjectOrNan(camera, b));
        }
      },
      matches, candidates);
}

}  // namespace lineloc::core
