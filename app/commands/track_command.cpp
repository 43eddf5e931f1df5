// `lineloc track`: runs the tracker over a sequence headless; writes the trajectory (body in map)
// and per-frame statistics.
#include "lineloc/app/command.h"
#include "lineloc/app/sequence_runner.h"
#include "lineloc/app/track_inputs.h"
#include "lineloc/core/io.h"
#include "lineloc/core/projection.h"
#include "lineloc/core/tracking/tracker.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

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

core::Status WriteStats(const TrackInputs& inputs, const std::string& path,
                        const std::vector<SequenceStep>& frames) {
  std::string csv =
      "frame,timestamp_ns,pairs_before_refinement,pairs_after_refinement,window_frames,"
      "window_pairs,cost_px2,min_hessian_eigenvalue,jump_m,jump_deg,fallback,fallback_detail,"
      "confidence,match_ratio,inlier_ratio,residual_rms_px,recovery,time_ms\n";
  char row[512];
  for (const SequenceStep& f : frames) {
    const core::FrameTrace& trace = f.result.trace;
    const core::DatasetFrame& frame = inputs.frames[f.k];
    const int window_pairs = trace.rounds.empty() ? 0 : trace.rounds.back().window_pairs;
    const core::RecoveryAttempt& recovery = trace.recovery;
    std::snprintf(row, sizeof(row),
                  "%d,%lld,%d,%d,%d,%d,%.6g,%.6g,%.6f,%.5f,%s,%s,%s,%.3f,%.3f,%.3f,%s,%.3f\n",
                  frame.index, static_cast<long long>(frame.timestamp_ns),
                  trace.pairs_before_refinement, trace.pairs_after_refinement, trace.window_frames,
                  window_pairs, trace.final_cost, trace.degeneracy.min_eigenvalue, trace.jump_m,
                  trace.jump_deg, core::FallbackName(f.result.fallback),
                  CsvField(f.result.fallback_detail).c_str(),
                  core::ConfidenceName(trace.confidence), trace.evidence.match_ratio,
                  trace.evidence.inlier_ratio, trace.evidence.residual_rms_px,
                  !recovery.attempted ? "none"
                  : recovery.accepted ? "accepted"
                                      : "refused",
                  f.track_ms);
    csv += row;
  }
  return core::WriteFileAtomic(path, csv);
}

// Tracks every frame; the first one starts from the initial pose.
core::Status TrackFrames(const TrackInputs& inputs, std::vector<SequenceStep>* steps) {
  SequenceRunner runner(inputs);
  ProgressBar progress(runner.frame_count());
  int fallbacks = 0;
  while (runner.next() < runner.frame_count()) {
    SequenceStep& step = steps->emplace_back();
    LINELOC_RETURN_IF_ERROR(runner.Next(&step));
    if (!step.registration_report.empty()) {
      std::fprintf(stderr, "first frame registered: %s\n", step.registration_report.c_str());
    }
    fallbacks += step.result.is_fallback();
    progress.Update(runner.next(), fallbacks);
  }
  return core::Status::Ok();
}

// Translation RMSE against the ground truth in the map frame, no alignment; -1 without one.
double TranslationRmse(const TrackInputs& inputs, const std::vector<SequenceStep>& stats, int* n) {
  *n = 0;
  if (!inputs.groundtruth_in_map) return -1.0;
  double sum = 0.0;
  for (size_t k = 0; k < stats.size(); ++k) {
    const auto truth = core::GroundTruthAt(*inputs.groundtruth_in_map, inputs.frames[k].time_s);
    if (!truth) continue;
    sum += (stats[k].result.map_from_body.translation - truth->translation).squaredNorm();
    ++*n;
  }
  return *n > 0 ? std::sqrt(sum / *n) : -1.0;
}

// The numbers of a run: printed, and written by --json (field names: docs/json.md).
struct TrackSummary {
  int frames = 0, fallbacks = 0, fallbacks_too_few = 0, fallbacks_jump = 0, fallbacks_failed = 0;
  int weak = 0, lost = 0, recovery_attempts = 0, recoveries = 0;  // confidence, recovery
  bool ends_lost = false;
  double ms_per_frame = 0.0;
  double rmse_m = -1.0;  // -1: no ground truth
  int rmse_frames = 0;
};

TrackSummary Summarise(const TrackInputs& inputs, const std::vector<SequenceStep>& stats) {
  TrackSummary summary;
  summary.frames = static_cast<int>(stats.size());
  double total_ms = 0.0;
  for (const SequenceStep& f : stats) {
    total_ms += f.track_ms;
    summary.fallbacks += f.result.is_fallback();
    summary.fallbacks_too_few += f.result.fallback == core::Fallback::kTooFewPairs;
    summary.fallbacks_jump += f.result.fallback == core::Fallback::kJumpGuard;
    summary.fallbacks_failed += f.result.fallback == core::Fallback::kSolverFailed;
    summary.weak += f.result.trace.confidence == core::Confidence::kWeak;
    summary.lost += f.result.trace.confidence == core::Confidence::kLost;
    summary.recovery_attempts += f.result.trace.recovery.attempted;
    summary.recoveries += f.result.trace.recovery.accepted;
  }
  summary.ends_lost =
      !stats.empty() && stats.back().result.trace.confidence == core::Confidence::kLost;
  summary.ms_per_frame = stats.empty() ? 0.0 : total_ms / stats.size();
  summary.rmse_m = TranslationRmse(inputs, stats, &summary.rmse_frames);
  return summary;
}

void PrintSummary(const TrackInputs& inputs, const TrackSummary& summary) {
  std::printf("tracked %d frames (%s solver, start: %s, prior: %s)\n", summary.frames,
              core::SolverModeName(inputs.options.solver), inputs.init_description.c_str(),
              inputs.prior ? inputs.prior_source.c_str() : "none, constant velocity");
  std::printf(
      "  %.2f ms per frame; fallbacks %d (too few pairs %d, jump guard %d, solver failed %d)\n",
      summary.ms_per_frame, summary.fallbacks, summary.fallbacks_too_few, summary.fallbacks_jump,
      summary.fallbacks_failed);
  std::printf("  confidence: %d tracked, %d weak, %d lost; recoveries %d of %d attempts%s\n",
              summary.frames - summary.weak - summary.lost, summary.weak, summary.lost,
              summary.recoveries, summary.recovery_attempts,
              summary.ends_lost ? "; the run ENDS LOST" : "");
  if (summary.rmse_m >= 0) {
    std::printf("  translation RMSE vs ground truth (map frame, unaligned, %d frames): %.4f m\n",
                summary.rmse_frames, summary.rmse_m);
  }
}

core::Status WriteSummaryJson(const std::string& path, const TrackInputs& inputs,
                              const TrackSummary& summary) {
  nlohmann::ordered_json json = {
      {"frames", summary.frames},
      {"solver", core::SolverModeName(inputs.options.solver)},
      {"start", inputs.init_description},
      {"prior", inputs.prior ? nlohmann::ordered_json(inputs.prior_source) : nullptr},
      {"ms_per_frame", summary.ms_per_frame},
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
       summary.rmse_m >= 0 ? nlohmann::ordered_json(summary.rmse_m) : nullptr},
      {"rmse_frames", summary.rmse_frames}};
  return core::WriteFileAtomic(path, json.dump(2) + "\n");
}

core::Status WriteTrajectoryOut(const TrackArgs& args, const TrackInputs& inputs,
                                const std::vector<SequenceStep>& stats) {
  core::TrajectoryFormat format;
  if (!core::ParseTrajectoryFormat(args.format, &format)) {
    return core::Status::InvalidArgument("--format '" + args.format +
                                         "': expected tum, euroc or kitti");
  }
  core::Trajectory trajectory;
  trajectory.target_frame = "map";
  trajectory.source_frame = "body";
  for (size_t k = 0; k < stats.size(); ++k) {
    trajectory.poses.push_back({inputs.frames[k].time_s, stats[k].result.map_from_body});
  }
  return core::WriteTrajectory(args.out, trajectory, format);
}

int RunTrack(const TrackArgs& args) {
  TrackInputs inputs;
  core::Status status = LoadTrackInputs(args, &inputs);
  if (!status.ok()) return ReportError(status);
  std::vector<SequenceStep> stats;
  status = TrackFrames(inputs, &stats);
  if (!status.ok()) return ReportError(status);
  const TrackSummary summary = Summarise(inputs, stats);
  PrintSummary(inputs, summary);
  if (!args.out.empty()) {
    status = WriteTrajectoryOut(args, inputs, stats);
    if (!status.ok()) return ReportError(status);
    std::printf("wrote %s (body in map, %s)\n", args.out.c_str(), args.format.c_str());
  }
  if (!args.json.empty()) {
    status = WriteSummaryJson(args.json, inputs, summary);
    if (!status.ok()) return ReportError(status);
    std::printf("wrote %s\n", args.json.c_str());
  }
  if (!args.stats.empty()) {
    status = WriteStats(inputs, args.stats, stats);
    if (!status.ok()) return ReportError(status);
    std::printf("wrote %s\n", args.stats.c_str());
  }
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
