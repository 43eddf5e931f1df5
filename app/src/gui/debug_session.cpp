#include "lineloc/app/gui/debug_session.h"

#include "lineloc/core/projection.h"

#include <algorithm>
#include <chrono>

namespace lineloc::app::gui {

namespace {

// The GUI reads every candidate pair (the match inspector), whatever the config says.
TrackInputs WithCandidates(TrackInputs inputs) {
  inputs.options.record_candidates = true;
  return inputs;
}

}  // namespace

DebugSession::DebugSession(TrackInputs inputs)
    : inputs_(WithCandidates(std::move(inputs))),
      options_(inputs_.options),
      tracker_(inputs_.map, inputs_.dataset.camera(), inputs_.dataset.body_from_cam(), options_) {
  detector_status_ = MakeFrameDetector(inputs_, &detector_);
}

void DebugSession::TrackTimed(Record* record) {
  const auto start = std::chrono::steady_clock::now();
  record->result = tracker_.Track(record->input);
  record->track_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

core::Status DebugSession::TrackNext() {
  const int k = tracked();
  Record record;
  LINELOC_RETURN_IF_ERROR(detector_status_);
  LINELOC_RETURN_IF_ERROR(LoadFrameInput(inputs_, k, detector_.get(), &record.input));
  if (k == 0) {
    core::Rigid3d start = inputs_.initial_map_from_body;
    if (inputs_.register_first) {
      LINELOC_RETURN_IF_ERROR(RegisterBodyPose(inputs_, record.input, &start, nullptr)
                                  .WithContext("registering the first frame: "));
    }
    tracker_.Initialize(record.input.time_s, start, record.input.prior_map_from_body);
  }
  tracker_.set_options(options_);
  record.state_before = tracker_.SaveState();
  TrackTimed(&record);
  records_.push_back(std::move(record));
  return core::Status::Ok();
}

core::Status DebugSession::GoTo(int k) {
  if (frame_count() == 0) return core::Status::InvalidArgument("the sequence has no frames");
  k = std::clamp(k, 0, frame_count() - 1);
  // Invariant: the tracker's state is the one after the last tracked frame (TrackNext and Rerun
  // both leave it so); going back only moves the cursor.
  while (tracked() <= k) LINELOC_RETURN_IF_ERROR(TrackNext());
  current_ = k;
  return core::Status::Ok();
}

void DebugSession::Rerun(const core::TrackerOptions& options) {
  options_ = options;
  if (current_ < 0) return;
  records_.resize(current_ + 1);
  Record& record = records_.back();
  tracker_.set_options(options_);
  tracker_.RestoreState(record.state_before);
  TrackTimed(&record);
}

core::Status DebugSession::Reinitialize(const core::Rigid3d& map_from_body) {
  const int k = std::max(0, current_);
  records_.resize(k);
  core::FrameInput input;
  LINELOC_RETURN_IF_ERROR(LoadFrameInput(inputs_, k, detector_.get(), &input));
  tracker_.Initialize(input.time_s, map_from_body, input.prior_map_from_body);
  // TrackNext initialises at frame 0 from the inputs; here the new pose must win.
  Record record;
  record.input = std::move(input);
  tracker_.set_options(options_);
  record.state_before = tracker_.SaveState();
  TrackTimed(&record);
  records_.push_back(std::move(record));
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
  for (const Record& r : records_)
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
