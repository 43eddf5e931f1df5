#pragma once

#include "lineloc/app/track_inputs.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/status.h"
#include "lineloc/core/tracking/tracker.h"

#include <memory>
#include <string>

namespace lineloc::app {

// One tracked frame: its input, the tracker state before it (to re-run it) and its result.
struct SequenceStep {
  int k = 0;  // index into TrackInputs::frames
  core::FrameInput input;
  core::TrackerState state_before;
  core::FrameResult result;
  double track_ms = 0.0;            // Track() alone (not loading, not registering)
  std::string registration_report;  // set when frame 0 was registered first (--register-first)
};

// The one tracking loop over a TrackInputs sequence, shared by `lineloc track` and the GUI's
// DebugSession: frame k's input is loaded (lines from file or detected, VIO prior); frame 0 starts
// the tracker at the initial pose, registered first when asked; Track() is timed. Frames are
// tracked in order; Rerun and Restart go back to an earlier frame, after which the following
// frames are tracked again from the new result. `inputs` must outlive the runner.
class SequenceRunner {
 public:
  explicit SequenceRunner(const TrackInputs& inputs);

  // Frames tracked so far are 0..next()-1; Next() tracks frame next().
  int next() const { return next_; }
  int frame_count() const { return static_cast<int>(inputs_.frames.size()); }
  // The options for the frames tracked from now on.
  void set_options(const core::TrackerOptions& options) { options_ = options; }
  const core::TrackerOptions& options() const { return options_; }

  // Tracks frame next() into *step; an input that cannot be loaded or registered is an error.
  [[nodiscard]] core::Status Next(SequenceStep* step);
  // Tracks step->input again from step->state_before with options(): the same inputs, options and
  // state give the same result. Frames after step->k are to be tracked again (next() = k + 1).
  void Rerun(SequenceStep* step);
  // Starts the tracker again at frame k from map_from_body and tracks frame k into *step.
  [[nodiscard]] core::Status Restart(int k, const core::Rigid3d& map_from_body, SequenceStep* step);

 private:
  void TrackTimed(SequenceStep* step);

  const TrackInputs& inputs_;
  core::TrackerOptions options_;
  core::Tracker tracker_;
  std::unique_ptr<core::LineDetector> detector_;  // when the lines come from the images
  core::Status detector_status_;
  int next_ = 0;
};

}  // namespace lineloc::app
