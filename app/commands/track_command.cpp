// `lineloc track`: runs the tracker over a sequence headless; writes the trajectory (body in map)
// and per-frame statistics.
#include "lineloc/app/command.h"
#include "lineloc/app/sequence_runner.h"
#include "lineloc/app/track_inputs.h"
#include "lineloc/core/io.h"
#include "lineloc/core/tracking/tracker.h"

#include <CLI/CLI.hpp>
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
    const auto truth = inputs.groundtruth_in_map->Interpolated(inputs.frames[k].time_s, 0.5);
    if (!truth) continue;
    sum += (stats[k].result.map_from_body.translation - truth->translation).squaredNorm();
    ++*n;
  }
  return *n > 0 ? std::sqrt(sum / *n) : -1.0;
}

void PrintSummary(const TrackInputs& inputs, const std::vector<SequenceStep>& stats) {
  int fallbacks = 0, few = 0, jumps = 0, failed = 0, weak = 0, lost = 0, attempts = 0,
      recovered = 0;
  double total_ms = 0.0;
  for (const SequenceStep& f : stats) {
    total_ms += f.track_ms;
    fallbacks += f.result.is_fallback();
    few += f.result.fallback == core::Fallback::kTooFewPairs;
    jumps += f.result.fallback == core::Fallback::kJumpGuard;
    failed += f.result.fallback == core::Fallback::kSolverFailed;
    weak += f.result.trace.confidence == core::Confidence::kWeak;
    lost += f.result.trace.confidence == core::Confidence::kLost;
    attempts += f.result.trace.recovery.attempted;
    recovered += f.result.trace.recovery.accepted;
  }
  std::printf("tracked %zu frames (%s solver, start: %s, prior: %s)\n", stats.size(),
              inputs.options.solver.c_str(), inputs.init_description.c_str(),
              inputs.prior ? inputs.prior_source.c_str() : "none, constant velocity");
  std::printf(
      "  %.2f ms per frame; fallbacks %d (too few pairs %d, jump guard %d, solver failed "
      "%d)\n",
      stats.empty() ? 0.0 : total_ms / stats.size(), fallbacks, few, jumps, failed);
  std::printf("  confidence: %zu tracked, %d weak, %d lost; recoveries %d of %d attempts%s\n",
              stats.size() - weak - lost, weak, lost, recovered, attempts,
              !stats.empty() && stats.back().result.trace.confidence == core::Confidence::kLost
                  ? "; the run ENDS LOST"
                  : "");
  int n = 0;
  const double rmse = TranslationRmse(inputs, stats, &n);
  if (rmse >= 0) {
    std::printf("  translation RMSE vs ground truth (map frame, unaligned, %d frames): %.4f m\n", n,
                rmse);
  }
}

int RunTrack(const TrackArgs& args) {
  TrackInputs inputs;
  core::Status status = LoadTrackInputs(args, &inputs);
  if (!status.ok()) return ReportError(status.message());
  std::vector<SequenceStep> stats;
  status = TrackFrames(inputs, &stats);
  if (!status.ok()) return ReportError(status.message());
  PrintSummary(inputs, stats);
  if (!args.out.empty()) {
    core::Trajectory trajectory;
    trajectory.target_frame = "map";
    trajectory.source_frame = "body";
    for (size_t k = 0; k < stats.size(); ++k) {
      trajectory.poses.push_back({inputs.frames[k].time_s, stats[k].result.map_from_body});
    }
    status = core::WriteTumTrajectory(args.out, trajectory);
    if (!status.ok()) return ReportError(status.message());
    std::printf("wrote %s (body in map)\n", args.out.c_str());
  }
  if (!args.stats.empty()) {
    status = WriteStats(inputs, args.stats, stats);
    if (!status.ok()) return ReportError(status.message());
    std::printf("wrote %s\n", args.stats.c_str());
  }
  return kExitOk;
}

std::function<int()> SetupTrack(CLI::App* sub) {
  auto args = std::make_shared<TrackArgs>();
  AddTrackInputOptions(sub, args.get(), true);
  sub->add_option("--out", args->out, "write the trajectory here (TUM, body in map)");
  sub->add_option("--stats", args->stats, "write per-frame statistics here (CSV)");
  return [args] { return RunTrack(*args); };
}

const bool kRegistered = RegisterCommand(
    {"track", "run the tracker over a sequence; write the trajectory and per-frame stats", 20,
     &SetupTrack});

}  // namespace
}  // namespace lineloc::app
