#pragma once

#include "lineloc/app/sequence_runner.h"
#include "lineloc/app/track_inputs.h"
#include "lineloc/core/tracking/tracker.h"

#include <memory>
#include <optional>
#include <vector>

namespace lineloc::app::gui {

// The GUI's model of one tracking run: inputs, the tracker, and for every frame reached so far
// its input, the tracker state before it and its result. Stepping forward tracks; stepping back
// only moves the cursor; re-running the current frame with new options restarts from the state
// saved before it, so it is a pure function of (inputs, options, earlier frames) and later
// frames are dropped (they depended on the old result). No GL, no ImGui.
class DebugSession {
 public:
  explicit DebugSession(TrackInputs inputs);

  int frame_count() const { return static_cast<int>(inputs_.frames.size()); }
  // The frame shown, -1 before any frame has been tracked.
  int current() const { return current_; }
  // Frames tracked so far (0..tracked()-1 have results).
  int tracked() const { return static_cast<int>(records_.size()); }

  // Moves to frame k (clamped), tracking every frame up to it that has no result yet.
  [[nodiscard]] core::Status GoTo(int k);
  // Re-runs the current frame with `options` from the state before it; drops later frames.
  void Rerun(const core::TrackerOptions& options);
  // The current frame tracked again with `options` from the state before it, leaving the
  // session as it is (what-if comparisons); nullopt before any frame is tracked.
  std::optional<core::FrameResult> TryOptions(const core::TrackerOptions& options) const;
  // Restarts tracking at the current frame from `map_from_body` (e.g. a labelled PnP pose):
  // frames from the current one on are dropped and the current one is tracked again.
  [[nodiscard]] core::Status Reinitialize(const core::Rigid3d& map_from_body);

  const TrackInputs& inputs() const { return inputs_; }
  const core::TrackerOptions& options() const { return runner_.options(); }
  // The frame's input (lines, prior) and result; nullptr when k has not been tracked.
  const core::FrameInput* Input(int k) const;
  const core::FrameResult* Result(int k) const;
  double TrackMs(int k) const;
  // Camera pose in the map of frame k: the tracked one when there is a result.
  std::optional<core::Rigid3d> GroundTruthCamFromMap(int k) const;

  // Trajectories for the map view, body in map: tracked so far, ground truth (when known) and
  // the VIO prior expressed in the map frame through the initial pose.
  core::Trajectory TrackedTrajectory() const;
  std::optional<core::Trajectory> GroundTruthTrajectory() const;
  std::optional<core::Trajectory> PriorInMap() const;

 private:
  TrackInputs inputs_;
  SequenceRunner runner_;              // references inputs_
  std::vector<SequenceStep> records_;  // frames 0..tracked()-1; the runner's next() is tracked()
  int current_ = -1;
};

}  // namespace lineloc::app::gui
