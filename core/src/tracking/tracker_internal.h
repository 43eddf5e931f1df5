#pragma once
// Shared by the tracker's source files (tracker.cpp, window_hypotheses.cpp): the window problem
// Track() builds, and how a frame's pairs join a pose problem.
#include "lineloc/core/tracking/tracker.h"

#include <vector>

namespace lineloc::core {

// The window: the previous keyframes' pairs. Reference mode, or vio.in_window off (the paper):
// `fixed`, one PoseProblem whose frame n reaches the current body through body_n_from_body_t, the
// VIO relative motion taken as exact. Fast mode with vio.in_window: `joint`, the window poses
// are unknowns too, each with its own pairs, tied by VIO factors between consecutive frames with
// the VIO noise model's covariance (window_optimizer.h). Either way only window frames reached
// through VIO priors are used (newest first, up to the first without one; none when the current
// frame has no prior): relative motion from the estimates would only pull towards the prediction.
struct Tracker::Window {
  PoseProblem fixed;
  WindowProblem joint;
  std::vector<Rigid3d> starts;  // joint: the window frames' estimates (frame 0: set per round)
};

namespace internal {

// The pairs as observations of the problem's frame `frame`.
inline void AppendPairs(const std::vector<LineMatch>& matches, int frame, PoseProblem* problem) {
  for (const LineMatch& match : matches) {
    problem->observations.push_back(
        {frame, match.observed.Coefficients(), match.map_segment.p1, match.map_segment.p2});
  }
}

}  // namespace internal
}  // namespace lineloc::core
