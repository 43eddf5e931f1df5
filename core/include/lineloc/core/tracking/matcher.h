#pragma once

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/rigid3.h"
#include "lineloc/core/tracking/visibility.h"

#include <string>
#include <vector>

namespace lineloc::core {

class FieldVisitor;

// The paper's 2D-3D line association (Yu et al. 2020, Sec. III-B, and its code's gates).
struct MatcherOptions {
  double max_angle_deg = 10.0;      // theta0: angle between the 2D line and the projected 3D line
  double max_distance_px = 25.0;    // d0: d_s + d_e, projected 3D endpoints to the infinite 2D line
  double min_length_ratio = 0.5;    // projected 3D length >= ratio x 2D length
  double min_overlap_ratio = 0.5;   // overlap >= ratio x the shorter of the two, px
  int max_pairs = 40;               // M0: pairs kept per frame, largest overlap first
  double min_line_length_px = 0.0;  // 2D lines shorter than this are not matched
  // One map line projects to one image line: of the 2D lines matched to one map line, the
  // closest (smallest d) is kept with those collinear with it (both endpoints within collinear_px
  // of its line on average: fragments of one edge); the others (near-parallel copies: double
  // edges, texture, clutter) are rejected as ambiguous. 0: off (the paper's matcher; reference mode
  // and registration). When a rejected one that is clearly another line (more than 2 collinear_px
  // off) is within ambiguity_margin_px of the kept one's d, nobody can tell which is the edge: the
  // whole group is rejected (docs/tracking.md).
  double collinear_px = 2.0;
  double ambiguity_margin_px = 10.0;
  // The image-side rule: a 2D line whose second-best map line projects clearly apart from its
  // best one (more than 2 collinear_px between the two) with a d within second_best_margin_px
  // of the best's is left unmatched (kCloseSecond): which of the two it shows cannot be told.
  // 0: off; off too with collinear_px 0 (docs/tracking.md, fourteenth pass).
  double second_best_margin_px = 10.0;
  // ... but only in a frame where at least this many 2D lines find a map line (the lines the rule
  // would leave unmatched included): in a sparse view every line counts, and the rule stands down.
  int second_best_min_lines = 20;

  bool IsValid(std::string* error) const;
  void VisitFields(FieldVisitor* v);
  // The gates theta0 and d0 multiplied by `factor` (refinement rounds).
  MatcherOptions Shrunk(double factor) const;
};

// One accepted 2D-3D pair.
struct LineMatch {
  int line2d_index = -1;  // index into the frame's 2D lines
  int map_id = -1;        // map line id
  Segment2d observed;     // the 2D line, undistorted px
  Segment3d map_segment;  // the visible (clipped) part of the map line, map frame, metres
  double angle_deg = 0.0;
  double distance_px = 0.0;  // d_s + d_e
  double overlap_px = 0.0;
};

// Every (2D line, visible 3D line) pair the matcher looked at, for the trace. Gates are tested
// in the order angle, distance, length, overlap; the first that fails is recorded.
struct CandidateRecord {
  enum Gate {
    kAccepted,
    kAngle,
    kDistance,
    kLength,
    kOverlap,
    kNotBest,
    kOverBudget,
    kAmbiguous,   // another 2D line, not collinear with this one, matched the same map line better
    kCloseSecond  // another map line, clearly apart from the best one, fits this 2D line nearly as
                  // well (MatcherOptions::second_best_margin_px)
  };
  int line2d_index = -1;
  int map_id = -1;
  float angle_deg = 0;
  float distance_px = 0;  // only computed once the angle gate passed
  float overlap_px = 0;   // only computed once the length gate passed
  Gate gate = kAngle;
};
const char* GateName(CandidateRecord::Gate gate);

// For each 2D line the visible 3D line of smallest d among those passing every gate, unless a
// clearly separate second one is nearly as close (the image-side rule); then the map-side
// ambiguity rule (MatcherOptions::collinear_px); then the max_pairs pairs of largest overlap
// (stable order: ties keep 2D line order). The 3D lines are projected with cam_from_map.
// `candidates` (optional) receives every pair looked at.
void MatchLines(const std::vector<Segment2d>& lines2d, const std::vector<VisibleLine>& visible,
                const Camera& camera, const Rigid3d& cam_from_map, const MatcherOptions& options,
                std::vector<LineMatch>* matches,
                std::vector<CandidateRecord>* candidates = nullptr);

// The same association computed as the original code does (reference mode): for every pair the
// 3D segment is transformed and projected again. Same results as MatchLines, slower.
void MatchLinesBruteForce(const std::vector<Segment2d>& lines2d,
                          const std::vector<VisibleLine>& visible, const Camera& camera,
                          const Rigid3d& cam_from_map, const MatcherOptions& options,
                          std::vector<LineMatch>* matches,
                          std::vector<CandidateRecord>* candidates = nullptr);

}  // namespace lineloc::core
