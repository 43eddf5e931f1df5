#include "lineloc/app/sequence_runner.h"

#include <chrono>

namespace lineloc::app {

SequenceRunner::SequenceRunner(const TrackInputs& inputs)
    : inputs_(inputs),
      options_(inputs.options),
      tracker_(inputs.map, inputs.dataset.camera(), inputs.dataset.body_from_cam(), options_) {
  detector_status_ = MakeFrameDetector(inputs_, &detector_);
}

void SequenceRunner::TrackTimed(SequenceStep* step) {
  tracker_.set_options(options_);
  step->state_before = tracker_.SaveState();
  const auto start = std::chrono::steady_clock::now();
  step->result = tracker_.Track(step->input);
  step->track_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  next_ = step->k + 1;
}

core::Status SequenceRunner::Next(SequenceStep* step) {
  if (next_ >= frame_count()) {
    return core::Status::InvalidArgument("no frame " + std::to_string(next_) + " to track (" +
                                         std::to_string(frame_count()) + " frames)");
  }
  LINELOC_RETURN_IF_ERROR(detector_status_);
  *step = SequenceStep();
  step->k = next_;
  LINELOC_RETURN_IF_ERROR(LoadFrameInput(inputs_, step->k, detector_.get(), &step->input));
  if (step->k == 0) {
    core::Rigid3d start = inputs_.initial_map_from_body;
    if (inputs_.register_first) {
      LINELOC_RETURN_IF_ERROR(
          RegisterBodyPose(inputs_, step->input, &start, &step->registration_report)
              .WithContext("registering the first frame: "));
    }
    tracker_.Initialize(step->input.time_s, start, step->input.prior_map_from_body);
  }
  TrackTimed(step);
  return core::Status::Ok();
}

void SequenceRunner::Rerun(SequenceStep* step) {
  tracker_.RestoreState(step->state_before);
  TrackTimed(step);
}

core::Status SequenceRunner::Restart(int k, const core::Rigid3d& map_from_body,
                                     SequenceStep* step) {
  if (k < 0 || k >= frame_count()) {
    return core::Status::InvalidArgument("frame " + std::to_string(k) + " is not in 0.." +
                                         std::to_string(frame_count() - 1));
  }
  LINELOC_RETURN_IF_ERROR(detector_status_);
  *step = SequenceStep();
  step->k = k;
  LINELOC_RETURN_IF_ERROR(LoadFrameInput(inputs_, k, detector_.get(), &step->input));
  tracker_.Initialize(step->input.time_s, map_from_body, step->input.prior_map_from_body);
  TrackTimed(step);
  return core::Status::Ok();
}

}  // namespace lineloc::app
