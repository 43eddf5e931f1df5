// `lineloc track`: runs the tracker over a sequence headless; writes the trajectory (body in map)
// and per-frame statistics.
#include "lineloc/app/command.h"
#include "lineloc/app/sequence_runner.h"
#include "lineloc/app/track_inputs.h"
#include "lineloc/core/io.h"
#include "lineloc/core/output.h"
#include "lineloc/core/projection.h"
#include "lineloc/core/tracking/tracker.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace lineloc::app {
namespace {

// A one-line progress bar on stderr, redrawn in place; only on a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(int total) : total_(total), enabled_(isatty(STDERR_FILENO) == 1) {}
  void Update(int done, int fallbacks) {
    if (!enabled_ || (done != total_ && done % 5 != 0)) return;
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? kWidth * done / total_ : kWidth;
    std::fprintf(stderr, "\r[%s%s] %d/%d frames, %d fallbacks", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(), done, total_, fallbacks);
    if (done == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  int total_;
  bool enabled_;
};

std::string CsvField(const std::string& text) {
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

constexpr const char* kStatsHeader =
    "frame,timestamp_ns,pairs_before_refinement,pairs_after_refinement,window_frames,"
    "window_pairs,cost_px2,min_hessian_eigenvalue,jump_m,jump_deg,fallback,fallback_detail,"
    "confidence,match_ratio,inlier_ratio,residual_rms_px,recovery,time_ms\n";

// One --stats row (columns: kStatsHeader).
std::string StatsRow(const TrackInputs& inputs, const SequenceStep& f) {
  const core::FrameTrace& trace = f.result.trace;
  const core::DatasetFrame& frame = inputs.frames[f.k];
  const int window_pairs = trace.rounds.empty() ? 0 : trace.rounds.back().window_pairs;
  const core::RecoveryAttempt& recovery = trace.recovery;
  char row[512];
  std::snprintf(
      row, sizeof(row), "%d,%lld,%d,%d,%d,%d,%.6g,%.6g,%.6f,%.5f,%s,%s,%s,%.3f,%.3f,%.3f,%s,%.3f\n",
      frame.index, static_cast<long long>(frame.timestamp_ns), trace.pairs_before_refinement,
      trace.pairs_after_refinement, trace.window_frames, window_pairs, trace.final_cost,
      trace.degeneracy.min_eigenvalue, trace.jump_m, trace.jump_deg,
      core::FallbackName(f.result.fallback), CsvField(f.result.fallback_detail).c_str(),
      core::ConfidenceName(trace.confidence), trace.evidence.match_ratio,
      trace.evidence.inlier_ratio, trace.evidence.residual_rms_px,
      !recovery.attempted ? "none"
      : recovery.accepted ? "accepted"
                          : "refused",
      f.track_ms);
  return row;
}

// The numbers of a run, added up frame by frame (nothing per frame is kept): printed, and
// written by --json (field names: docs/json.md).
struct TrackSummary {
  int frames = 0, fallbacks = 0, fallbacks_too_few = 0, fallbacks_jump = 0, fallbacks_failed = 0;
  int weak = 0, lost = 0, recovery_attempts = 0, recoveries = 0;  // confidence, recovery
  bool ends_lost = false;
  double total_ms = 0.0;
  double squared_error_sum = 0.0;  // translation vs ground truth, map frame, unaligned
  int rmse_frames = 0;

  void Add(const TrackInputs& inputs, const SequenceStep& f) {
    ++frames;
    total_ms += f.track_ms;
    fallbacks += f.result.is_fallback();
    fallbacks_too_few += f.result.fallback == core::Fallback::kTooFewPairs;
    fallbacks_jump += f.result.fallback == core::Fallback::kJumpGuard;
    fallbacks_failed += f.result.fallback == core::Fallback::kSolverFailed;
    weak += f.result.trace.confidence == core::Confidence::kWeak;
    lost += f.result.trace.confidence == core::Confidence::kLost;
    recovery_attempts += f.result.trace.recovery.attempted;
    recoveries += f.result.trace.recovery.accepted;
    ends_lost = f.result.trace.confidence == core::Confidence::kLost;
    if (!inputs.groundtruth_in_map) return;
    const auto truth = core::GroundTruthAt(*inputs.groundtruth_in_map, inputs.frames[f.k].time_s);
    if (!truth) return;
    squared_error_sum += (f.result.map_from_body.translation - truth->translation).squaredNorm();
    ++rmse_frames;
  }
  double ms_per_frame() const { return frames > 0 ? total_ms / frames : 0.0; }
  // Translation RMSE against the ground truth; -1 without one.
  double rmse_m() const {
    return rmse_frames > 0 ? std::sqrt(squared_error_sum / rmse_frames) : -1;
  }
};

// --out and --stats, written while the run goes (core::StreamingFile): a row per frame, so a
// killed run leaves `X.partial` with every frame tracked so far; renamed to X at the end.
class TrackOutputs {
 public:
  core::Status Open(const TrackArgs& args) {
    if (!args.out.empty()) {
      if (!core::ParseTrajectoryFormat(args.format, &format_)) {
        return core::Status::InvalidArgument("--format '" + args.format +
                                             "': expected tum, euroc or kitti");
      }
      core::Trajectory frames;
      frames.target_frame = "map";
      frames.source_frame = "body";
      LINELOC_RETURN_IF_ERROR(trajectory_.Open(args.out));
      LINELOC_RETURN_IF_ERROR(trajectory_.Append(core::TrajectoryHeader(frames, format_)));
    }
    if (!args.stats.empty()) {
      LINELOC_RETURN_IF_ERROR(stats_.Open(args.stats));
      LINELOC_RETURN_IF_ERROR(stats_.Append(kStatsHeader));
    }
    return core::Status::Ok();
  }
  core::Status Add(const TrackInputs& inputs, const SequenceStep& step) {
    if (trajectory_.is_open()) {
      const core::StampedPose pose{inputs.frames[step.k].time_s, step.result.map_from_body};
      LINELOC_RETURN_IF_ERROR(trajectory_.Append(core::TrajectoryRow(pose, format_)));
    }
    if (stats_.is_open()) LINELOC_RETURN_IF_ERROR(stats_.Append(StatsRow(inputs, step)));
    return core::Status::Ok();
  }
  core::Status Finish() {
    if (trajectory_.is_open()) LINELOC_RETURN_IF_ERROR(trajectory_.Finish());
    if (stats_.is_open()) LINELOC_RETURN_IF_ERROR(stats_.Finish());
    return core::Status::Ok();
  }
  // " the frames tracked so far are in X.partial, Y.partial" while files are open.
  std::string PartialNote() const {
    std::string files;
    for (const core::StreamingFile* f : {&trajectory_, &stats_}) {
      if (f->is_open()) files += (files.empty() ? "" : ", ") + f->partial_path().string();
    }
    return files.empty() ? "" : " the frames tracked so far are in " + files;
  }

 private:
  core::TrajectoryFormat format_ = core::TrajectoryFormat::kTum;
  core::StreamingFile trajectory_, stats_;
};

// Tracks every frame (the first one starts from the initial pose), one SequenceStep at a time:
// each frame's rows are written and added to the summary, then the step is reused.
core::Status TrackFrames(const TrackInputs& inputs, TrackOutputs* outputs, TrackSummary* summary) {
  SequenceRunner runner(inputs);
  ProgressBar progress(runner.frame_count());
  SequenceStep step;
  while (runner.next() < runner.frame_count()) {
    LINELOC_RETURN_IF_ERROR(runner.Next(&step));
    if (!step.registration_report.empty()) {
      std::fprintf(stderr, "first frame registered: %s\n", step.registration_report.c_str());
    }
    summary->Add(inputs, step);
    LINELOC_RETURN_IF_ERROR(outputs->Add(inputs, step));
    progress.Update(runner.next(), summary->fallbacks);
  }
  return core::Status::Ok();
}

void PrintSummary(const TrackInputs& inputs, const TrackSummary& summary) {
  std::printf("tracked %d frames (%s solver, start: %s, prior: %s)\n", summary.frames,
              core::SolverModeName(inputs.options.solver), inputs.init_description.c_str(),
              inputs.prior ? inputs.prior_source.c_str() : "none, constant velocity");
  std::printf(
      "  %.2f ms per frame; fallbacks %d (too few pairs %d, jump guard %d, solver failed %d)\n",
      summary.ms_per_frame(), summary.fallbacks, summary.fallbacks_too_few, summary.fallbacks_jump,
      summary.fallbacks_failed);
  std::printf("  confidence: %d tracked, %d weak, %d lost; recoveries %d of %d attempts%s\n",
              summary.frames - summary.weak - summary.lost, summary.weak, summary.lost,
              summary.recoveries, summary.recovery_attempts,
              summary.ends_lost ? "; the run ENDS LOST" : "");
  if (summary.rmse_m() >= 0) {
    std::printf("  translation RMSE vs ground truth (map frame, unaligned, %d frames): %.4f m\n",
                summary.rmse_frames, summary.rmse_m());
  }
}

core::Status WriteSummaryJson(const std::string& path, const TrackInputs& inputs,
                              const TrackSummary& summary) {
  nlohmann::ordered_json json = {
      {"frames", summary.frames},
      {"solver", core::SolverModeName(inputs.options.solver)},
      {"start", inputs.init_description},
      {"prior", inputs.prior ? nlohmann::ordered_json(inputs.prior_source) : nullptr},
      {"ms_per_frame", summary.ms_per_frame()},
      {"fallbacks", summary.fallbacks},
      {"fallbacks_too_few_pairs", summary.fallbacks_too_few},
      {"fallbacks_jump_guard", summary.fallbacks_jump},
      {"fallbacks_solver_failed", summary.fallbacks_failed},
      {"weak_frames", summary.weak},
      {"lost_frames", summary.lost},
      {"ends_lost", summary.ends_lost},
      {"recovery_attempts", summary.recovery_attempts},
      {"recoveries", summary.recoveries},
      {"translation_rmse_m",
       summary.rmse_m() >= 0 ? nlohmann::ordered_json(summary.rmse_m()) : nullptr},
      {"rmse_frames", summary.rmse_frames}};
  return core::WriteFileAtomic(path, json.dump(2) + "\n");
}

int RunTrack(const TrackArgs& args) {
  TrackInputs inputs;
  core::Status status = LoadTrackInputs(args, &inputs);
  if (!status.ok()) return ReportError(status);
  TrackOutputs outputs;
  TrackSummary summary;
  status = outputs.Open(args);
  if (status.ok()) status = TrackFrames(inputs, &outputs, &summary);
  if (!status.ok()) {
    const int code = ReportError(status);
    if (!outputs.PartialNote().empty())
      std::fprintf(stderr, "lineloc:%s\n", outputs.PartialNote().c_str());
    return code;
  }
  status = outputs.Finish();
  if (!status.ok()) return ReportError(status);
  PrintSummary(inputs, summary);
  if (!args.out.empty()) {
    std::printf("wrote %s (body in map, %s)\n", args.out.c_str(), args.format.c_str());
  }
  if (!args.json.empty()) {
    status = WriteSummaryJson(args.json, inputs, summary);
    if (!status.ok()) return ReportError(status);
    std::printf("wrote %s\n", args.json.c_str());
  }
  if (!args.stats.empty()) std::printf("wrote %s\n", args.stats.c_str());
  return kExitOk;
}

std::function<int()> SetupTrack(CLI::App* sub) {
  auto args = std::make_shared<TrackArgs>();
  AddTrackInputOptions(sub, args.get(), true);
  sub->add_option("--out", args->out, "write the trajectory here (body in map)");
  sub->add_option("--format", args->format,
                  "format of --out: tum (default) | euroc (csv, ns) | kitti (3x4, no stamps)")
      ->check(CLI::IsMember({"tum", "euroc", "kitti"}));
  sub->add_option("--json", args->json, "write the run's summary as JSON here (docs/json.md)");
  sub->add_option("--stats", args->stats, "write per-frame statistics here (CSV)");
  return [args] { return RunTrack(*args); };
}

const bool kRegistered = RegisterCommand(
    {"track", "run the tracker over a sequence; write the trajectory and per-frame stats", 20,
     &SetupTrack});

}  // namespace
}  // namespace lineloc::app
