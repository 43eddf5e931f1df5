// `lineloc track`: runs the tracker over a sequence headless; writes the trajectory (body in map)
// and per-frame statistics.
#include "lineloc/app/command.h"
#include "lineloc/app/track_inputs.h"
#include "lineloc/core/io.h"
#include "lineloc/core/tracking/tracker.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>

namespace lineloc::app {
namespace {

struct FrameStats {
  int index = 0;
  std::int64_t timestamp_ns = 0;
  double time_ms = 0.0;
  core::FrameResult result;  // the trace's candidates are not recorded headless
};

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

core::Status WriteStats(const std::string& path, const std::vector<FrameStats>& frames) {
  std::string csv =
      "frame,timestamp_ns,pairs_before_refinement,pairs_after_refinement,window_frames,"
      "window_pairs,cost_px2,min_hessian_eigenvalue,jump_m,jump_deg,fallback,fallback_reason,"
      "time_ms\n";
  char row[512];
  for (const FrameStats& f : frames) {
    const core::FrameTrace& trace = f.result.trace;
    const int window_pairs = trace.rounds.empty() ? 0 : trace.rounds.back().window_pairs;
    std::snprintf(row, sizeof(row), "%d,%lld,%d,%d,%d,%d,%.6g,%.6g,%.6f,%.5f,%d,%s,%.3f\n", f.index,
                  static_cast<long long>(f.timestamp_ns), trace.pairs_before_refinement,
                  trace.pairs_after_refinement, trace.window_frames, window_pairs, trace.final_cost,
                  trace.degeneracy.min_eigenvalue, trace.jump_m, trace.jump_deg,
                  f.result.fallback ? 1 : 0, CsvField(f.result.fallback_reason).c_str(), f.time_ms);
    csv += row;
  }
  return core::WriteFileAtomic(path, csv);
}

// Tracks every frame; the first one starts from the initial pose.
core::Status TrackFrames(const TrackInputs& inputs, std::vector<FrameStats>* stats) {
  core::Tracker tracker(inputs.map, inputs.dataset.camera(), inputs.dataset.body_from_cam(),
                        inputs.options);
  std::unique_ptr<core::LineDetector> detector;
  LINELOC_RETURN_IF_ERROR(MakeFrameDetector(inputs, &detector));
  ProgressBar progress(static_cast<int>(inputs.frames.size()));
  int fallbacks = 0;
  for (size_t k = 0; k < inputs.frames.size(); ++k) {
    const core::DatasetFrame& frame = inputs.frames[k];
    core::FrameInput input;
    LINELOC_RETURN_IF_ERROR(LoadFrameInput(inputs, k, detector.get(), &input));
    if (k == 0) {
      core::Rigid3d start = inputs.initial_map_from_body;
      if (inputs.register_first) {
        std::string report;
        LINELOC_RETURN_IF_ERROR(RegisterBodyPose(inputs, input, &start, &report)
                                    .WithContext("registering the first frame: "));
        std::fprintf(stderr, "first frame registered: %s\n", report.c_str());
      }
      tracker.Initialize(frame.time_s, start, input.prior_map_from_body);
    }
    const auto start = std::chrono::steady_clock::now();
    FrameStats frame_stats;
    frame_stats.result = tracker.Track(input);
    frame_stats.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    frame_stats.index = frame.index;
    frame_stats.timestamp_ns = frame.timestamp_ns;
    fallbacks += frame_stats.result.fallback;
    stats->push_back(std::move(frame_stats));
    progress.Update(static_cast<int>(k + 1), fallbacks);
  }
  return core::Status::Ok();
}

// Translation RMSE against the ground truth in the map frame, no alignment; -1 without one.
double TranslationRmse(const TrackInputs& inputs, const std::vector<FrameStats>& stats, int* n) {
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

// The numbers of a run: printed, and written by --json (field names: docs/json.md).
struct TrackSummary {
  int frames = 0, fallbacks = 0, fallbacks_too_few = 0, fallbacks_jump = 0;
  double ms_per_frame = 0.0;
  double rmse_m = -1.0;  // -1: no ground truth
  int rmse_frames = 0;
};

TrackSummary Summarise(const TrackInputs& inputs, const std::vector<FrameStats>& stats) {
  TrackSummary summary;
  summary.frames = static_cast<int>(stats.size());
  double total_ms = 0.0;
  for (const FrameStats& f : stats) {
    total_ms += f.time_ms;
    if (!f.result.fallback) continue;
    ++summary.fallbacks;
    summary.fallbacks_too_few += f.result.fallback_reason.rfind("too few", 0) == 0;
    summary.fallbacks_jump += f.result.fallback_reason.rfind("jump", 0) == 0;
  }
  summary.ms_per_frame = stats.empty() ? 0.0 : total_ms / stats.size();
  summary.rmse_m = TranslationRmse(inputs, stats, &summary.rmse_frames);
  return summary;
}

void PrintSummary(const TrackInputs& inputs, const TrackSummary& summary) {
  std::printf("tracked %d frames (%s solver, start: %s, prior: %s)\n", summary.frames,
              inputs.options.solver.c_str(), inputs.init_description.c_str(),
              inputs.prior ? inputs.prior_source.c_str() : "none, constant velocity");
  std::printf("  %.2f ms per frame; fallbacks %d (too few pairs %d, jump guard %d)\n",
              summary.ms_per_frame, summary.fallbacks, summary.fallbacks_too_few,
              summary.fallbacks_jump);
  if (summary.rmse_m >= 0) {
    std::printf("  translation RMSE vs ground truth (map frame, unaligned, %d frames): %.4f m\n",
                summary.rmse_frames, summary.rmse_m);
  }
}

core::Status WriteSummaryJson(const std::string& path, const TrackInputs& inputs,
                              const TrackSummary& summary) {
  nlohmann::ordered_json json = {
      {"frames", summary.frames},
      {"solver", inputs.options.solver},
      {"start", inputs.init_description},
      {"prior", inputs.prior ? nlohmann::ordered_json(inputs.prior_source) : nullptr},
      {"ms_per_frame", summary.ms_per_frame},
      {"fallbacks", summary.fallbacks},
      {"fallbacks_too_few_pairs", summary.fallbacks_too_few},
      {"fallbacks_jump_guard", summary.fallbacks_jump},
      {"translation_rmse_m",
       summary.rmse_m >= 0 ? nlohmann::ordered_json(summary.rmse_m) : nullptr},
      {"rmse_frames", summary.rmse_frames}};
  return core::WriteFileAtomic(path, json.dump(2) + "\n");
}

core::Status WriteTrajectoryOut(const TrackArgs& args, const TrackInputs& inputs,
                                const std::vector<FrameStats>& stats) {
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
  if (!status.ok()) return ReportError(status.message());
  std::vector<FrameStats> stats;
  status = TrackFrames(inputs, &stats);
  if (!status.ok()) return ReportError(status.message());
  const TrackSummary summary = Summarise(inputs, stats);
  PrintSummary(inputs, summary);
  if (!args.out.empty()) {
    status = WriteTrajectoryOut(args, inputs, stats);
    if (!status.ok()) return ReportError(status.message());
    std::printf("wrote %s (body in map, %s)\n", args.out.c_str(), args.format.c_str());
  }
  if (!args.json.empty()) {
    status = WriteSummaryJson(args.json, inputs, summary);
    if (!status.ok()) return ReportError(status.message());
    std::printf("wrote %s\n", args.json.c_str());
  }
  if (!args.stats.empty()) {
    status = WriteStats(args.stats, stats);
    if (!status.ok()) return ReportError(status.message());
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
