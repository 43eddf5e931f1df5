#include "lineloc/app/gui/debug_session.h"

#include "lineloc/core/projection.h"

#include <algorithm>

namespace lineloc::app::gui {

namespace {

// The GUI reads every candidate pair (the match inspector), whatever the config says.
TrackInputs WithCandidates(TrackInputs inputs) {
  inputs.options.record_candidates = true;
  return inputs;
}

}  // namespace

DebugSession::DebugSession(TrackInputs inputs)
    : inputs_(WithCandidates(std::move(inputs))), runner_(inputs_) {}

core::Status DebugSession::GoTo(int k) {
  if (frame_count() == 0) return core::Status::InvalidArgument("the sequence has no frames");
  k = std::clamp(k, 0, frame_count() - 1);
  // Invariant: the runner's next frame is tracked() (Rerun and Reinitialize drop later records);
  // going back only moves the cursor.
  while (tracked() <= k) {
    SequenceStep step;
    LINELOC_RETURN_IF_ERROR(runner_.Next(&step));
    records_.push_back(std::move(step));
  }
  current_ = k;
  return core::Status::Ok();
}

void DebugSession::Rerun(const core::TrackerOptions& options) {
  runner_.set_options(options);
  if (current_ < 0) return;
  records_.resize(current_ + 1);
  runner_.Rerun(&records_.back());
}

std::optional<core::FrameResult> DebugSession::TryOptions(
    const core::TrackerOptions& options) const {
  if (current_ < 0) return std::nullopt;
  core::TrackerOptions o = options;
  o.record_candidates = true;
  core::Tracker tracker(inputs_.map, inputs_.dataset.camera(), inputs_.dataset.body_from_cam(), o);
  tracker.RestoreState(records_[current_].state_before);
  return tracker.Track(records_[current_].input);
}

core::Status DebugSession::Reinitialize(const core::Rigid3d& map_from_body) {
  const int k = std::max(0, current_);
  SequenceStep step;
  LINELOC_RETURN_IF_ERROR(runner_.Restart(k, map_from_body, &step));
  records_.resize(k);
  records_.push_back(std::move(step));
  current_ = k;
  return core::Status::Ok();
}

const core::FrameInput* DebugSession::Input(int k) const {
  return k >= 0 && k < tracked() ? &records_[k].input : nullptr;
}

const core::FrameResult* DebugSession::Result(int k) const {
  return k >= 0 && k < tracked() ? &records_[k].result : nullptr;
}

double DebugSession::TrackMs(int k) const {
  return k >= 0 && k < tracked() ? records_[k].track_ms : 0.0;
}

std::optional<core::Rigid3d> DebugSession::GroundTruthCamFromMap(int k) const {
  if (!inputs_.groundtruth_in_map || k < 0 || k >= frame_count()) return std::nullopt;
  const auto map_from_body =
      core::GroundTruthAt(*inputs_.groundtruth_in_map, inputs_.frames[k].time_s);
  if (!map_from_body) return std::nullopt;
  return core::CamFromMap(*map_from_body, inputs_.dataset.body_from_cam());
}

core::Trajectory DebugSession::TrackedTrajectory() const {
  core::Trajectory trajectory;
  for (const SequenceStep& r : records_)
    trajectory.poses.push_back({r.input.time_s, r.result.map_from_body});
  return trajectory;
}

std::optional<core::Trajectory> DebugSession::GroundTruthTrajectory() const {
  return inputs_.groundtruth_in_map;
}

std::optional<core::Trajectory> DebugSession::PriorInMap() const {
  if (!inputs_.prior || inputs_.frames.empty()) return std::nullopt;
  // The prior lives in the VIO's frame: anchor it on the initial pose at the first frame.
  const auto prior_first = inputs_.prior->Interpolated(inputs_.frames.front().time_s, 0.5);
  if (!prior_first) return std::nullopt;
  const core::Rigid3d map_from_vio = inputs_.initial_map_from_body * prior_first->Inverse();
  core::Trajectory in_map;
  for (const core::DatasetFrame& frame : inputs_.frames) {
    const auto prior = inputs_.prior->Interpolated(frame.time_s, 0.5);
    if (prior) in_map.poses.push_back({frame.time_s, map_from_vio * *prior});
  }
  return in_map;
}

}  // namespace lineloc::app::gui
