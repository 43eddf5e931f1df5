// `lineloc-bench track` (protocol P1, bench/README.md): per-keyframe tracking latency (visibility +
// matching + window optimisation + refinement, window 10, up to 440 pairs) of the fast mode against
// the reference mode (the original configuration) on identical inputs in one run: every frame is
// tracked by both modes from the same tracker state.
#include "lineloc/core/io.h"
#include "lineloc/core/tracking/synthetic_scene.h"
#include "lineloc/core/tracking/tracker.h"

#include "bench.h"
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>

namespace lineloc::bench {
namespace {

namespace fs = std::filesystem;

// The real V1 map from $LINELOC_DATA, else from a shared/data folder above the executable.
fs::path FindV1Map() {
  const fs::path relative = fs::path("euroc") / "V1_room" / "line_3d.txt";
  std::error_code ec;
  if (const char* data = std::getenv("LINELOC_DATA"); data && *data) {
    return fs::exists(fs::path(data) / relative, ec) ? fs::path(data) / relative : fs::path();
  }
  fs::path dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (int up = 0; up < 6 && !dir.empty(); ++up, dir = dir.parent_path()) {
    if (fs::exists(dir / "shared" / "data" / relative, ec))
      return dir / "shared" / "data" / relative;
    if (dir == dir.parent_path()) break;
  }
  return {};
}

struct Scenario {
  const char* name;
  double noise_px;
  double drift_m;
  bool perturb_last;  // start each frame from a last estimate off by 3 cm / 0.5 degree
};

struct ScenarioResult {
  std::vector<double> fast_ms, reference_ms;
  std::vector<double> reference_1thread_ms;                   // the same with 1 Ceres thread
  std::vector<double> fast_cpu_ms, reference_1thread_cpu_ms;  // thread CPU time
  double pose_diff_m = 0.0, pose_diff_deg = 0.0;
  double mean_pairs = 0.0;
  int max_pairs = 0, fallbacks = 0;
};

ScenarioResult RunScenario(const core::LineMap& map, const core::Trajectory& trajectory,
                           const Scenario& scenario, int warmup) {
  const core::Camera camera = core::MakeSyntheticCamera();
  const core::Rigid3d body_from_cam = core::MakeSyntheticBodyFromCam();
  core::SyntheticSequenceOptions sequence_options;
  sequence_options.noise_px = scenario.noise_px;
  sequence_options.drift_m = scenario.drift_m;
  sequence_options.drift_yaw_rad = scenario.drift_m > 0 ? 0.0005 : 0.0;
  const std::vector<core::FrameInput> frames =
      core::MakeSyntheticFrames(map, camera, body_from_cam, trajectory, sequence_options);
  core::TrackerOptions fast_options;
  fast_options.record_candidates = false;  // the GUI's trace of every pair, off in both modes
  core::TrackerOptions reference_options = fast_options;
  reference_options.solver = core::SolverMode::kReference;
  core::TrackerOptions reference_1thread_options = reference_options;
  reference_1thread_options.optimizer.num_threads = 1;
  core::Tracker tracker(map, camera, body_from_cam, fast_options);
  tracker.Initialize(frames[0].time_s, trajectory.poses[0].pose, frames[0].prior_map_from_body);
  ScenarioResult result;
  int timed = 0;
  for (size_t k = 1; k < frames.size(); ++k) {
    core::TrackerState before = tracker.SaveState();
    if (scenario.perturb_last) {
      core::Rigid3d& last = before.window.back().map_from_body;
      last = core::Rigid3d(
          core::QuaternionFromAxisAngle({0, 0.5 * core::kDegToRad, 0}) * last.rotation,
          last.translation + Eigen::Vector3d(0.02, -0.02, 0.01));
    }
    tracker.RestoreState(before);
    tracker.set_options(fast_options);
    Stopwatch fast_watch;
    ThreadCpuStopwatch fast_cpu_watch;
    const core::FrameResult fast = tracker.Track(frames[k]);
    const double fast_ms = fast_watch.ElapsedMs();
    const double fast_cpu_ms = fast_cpu_watch.ElapsedMs();
    const core::TrackerState after_fast = tracker.SaveState();
    tracker.RestoreState(before);
    tracker.set_options(reference_options);
    Stopwatch reference_watch;
    const core::FrameResult reference = tracker.Track(frames[k]);
    const double reference_ms = reference_watch.ElapsedMs();
    tracker.RestoreState(before);
    tracker.set_options(reference_1thread_options);
    Stopwatch reference_1thread_watch;
    ThreadCpuStopwatch reference_1thread_cpu_watch;
    tracker.Track(frames[k]);
    const double reference_1thread_ms = reference_1thread_watch.ElapsedMs();
    const double reference_1thread_cpu_ms = reference_1thread_cpu_watch.ElapsedMs();
    tracker.RestoreState(after_fast);
    if (static_cast<int>(k) <= warmup) continue;  // the window fills first
    result.fast_ms.push_back(fast_ms);
    result.reference_ms.push_back(reference_ms);
    result.reference_1thread_ms.push_back(reference_1thread_ms);
    result.fast_cpu_ms.push_back(fast_cpu_ms);
    result.reference_1thread_cpu_ms.push_back(reference_1thread_cpu_ms);
    result.pose_diff_m = std::max(
        result.pose_diff_m, core::TranslationDistance(fast.map_from_body, reference.map_from_body));
    result.pose_diff_deg =
        std::max(result.pose_diff_deg,
                 core::RotationDistanceDeg(fast.map_from_body, reference.map_from_body));
    const int pairs = fast.trace.rounds.empty() ? 0 : fast.trace.rounds.back().window_pairs;
    result.mean_pairs += pairs;
    result.max_pairs = std::max(result.max_pairs, pairs);
    result.fallbacks += fast.is_fallback() || reference.is_fallback();
    ++timed;
  }
  if (timed > 0) result.mean_pairs /= timed;
  return result;
}

void PrintRow(const char* name, const ScenarioResult& r) {
  const double speedup = Percentile(r.reference_ms, 50) / std::max(1e-9, Percentile(r.fast_ms, 50));
  std::printf("%-12s %8.3f %8.3f %8.3f %8.3f %7.1fx %10.2e %10.2e %6.0f %4d %3d\n", name,
              Percentile(r.fast_ms, 50), Percentile(r.fast_ms, 99), Percentile(r.reference_ms, 50),
              Percentile(r.reference_ms, 99), speedup, r.pose_diff_m, r.pose_diff_deg, r.mean_pairs,
              r.max_pairs, r.fallbacks);
}

int RunTrack(int argc, char** argv) {
  CLI::App app{"per-keyframe tracking latency, fast vs reference mode (P1)", "lineloc-bench track"};
  std::string json_path, map_path;
  int frames = 80;
  app.add_option("--json", json_path, "write the named fields here");
  app.add_option("--map", map_path, "line map (default: the real V1 map, else a synthetic room)");
  app.add_option("--frames", frames, "keyframes per scenario (the first 11 fill the window)")
      ->check(CLI::Range(12, 100000));
  CLI11_PARSE(app, argc, argv);
  if (map_path.empty()) map_path = FindV1Map().string();
  core::LineMap map = core::MakeSyntheticRoomMap(1, 20);
  Eigen::Vector3d center(0, 0, 1.5);
  std::string map_name = "synthetic room (LINELOC_DATA not found)";
  if (!map_path.empty()) {
    const core::Status status = core::ReadLineMap(map_path, &map);
    if (!status.ok()) {
      std::fprintf(stderr, "lineloc-bench: error: %s\n", status.message().c_str());
      return 2;
    }
    map_name = map_path;
    const Eigen::AlignedBox3d box = map.Bounds();
    center = box.center();
    center.z() = box.min().z() + 1.4;
  }
  const core::Trajectory trajectory = core::MakeSyntheticTrajectory(frames, center, 0.5);
  const Scenario consistent{"consistent", 0.0, 0.0, true};
  const Scenario noisy{"noisy", 0.5, 0.002, false};
  const ScenarioResult a = RunScenario(map, trajectory, consistent, 11);
  const ScenarioResult b = RunScenario(map, trajectory, noisy, 11);
  const double load = LoadAverage();
  std::printf("map: %s (%zu lines), %d keyframes, window 10, load average %.2f\n", map_name.c_str(),
              map.size(), frames, load);
  std::printf("%-12s %8s %8s %8s %8s %8s %10s %10s %6s %4s %3s\n", "scenario", "fast50", "fast99",
              "ref50", "ref99", "speedup", "diff_m", "diff_deg", "pairs", "max", "fb");
  PrintRow(consistent.name, a);
  PrintRow(noisy.name, b);
  std::printf("reference with 1 Ceres thread (consistent): p50 %.3f ms, speedup %.1fx\n",
              Percentile(a.reference_1thread_ms, 50),
              Percentile(a.reference_1thread_ms, 50) / std::max(1e-9, Percentile(a.fast_ms, 50)));
  std::printf(
      "thread CPU time (consistent): fast p50 %.3f ms, reference 1 thread p50 %.3f ms, "
      "speedup %.1fx\n",
      Percentile(a.fast_cpu_ms, 50), Percentile(a.reference_1thread_cpu_ms, 50),
      Percentile(a.reference_1thread_cpu_ms, 50) / std::max(1e-9, Percentile(a.fast_cpu_ms, 50)));
  const nlohmann::json json = {
      {"map", map_name},
      {"keyframes", frames},
      {"load_average_1m", load},
      {"fast_ms_p50", Percentile(a.fast_ms, 50)},
      {"fast_ms_p99", Percentile(a.fast_ms, 99)},
      {"reference_ms_p50", Percentile(a.reference_ms, 50)},
      {"reference_ms_p99", Percentile(a.reference_ms, 99)},
      {"speedup_p50", Percentile(a.reference_ms, 50) / std::max(1e-9, Percentile(a.fast_ms, 50))},
      {"pose_diff_m", a.pose_diff_m},
      {"pose_diff_deg", a.pose_diff_deg},
      {"mean_window_pairs", a.mean_pairs},
      {"max_window_pairs", a.max_pairs},
      {"reference_1thread_ms_p50", Percentile(a.reference_1thread_ms, 50)},
      {"speedup_1thread_p50",
       Percentile(a.reference_1thread_ms, 50) / std::max(1e-9, Percentile(a.fast_ms, 50))},
      {"fast_cpu_ms_p50", Percentile(a.fast_cpu_ms, 50)},
      {"reference_1thread_cpu_ms_p50", Percentile(a.reference_1thread_cpu_ms, 50)},
      {"speedup_1thread_cpu_p50",
       Percentile(a.reference_1thread_cpu_ms, 50) / std::max(1e-9, Percentile(a.fast_cpu_ms, 50))},
      {"noisy_fast_ms_p50", Percentile(b.fast_ms, 50)},
      {"noisy_reference_ms_p50", Percentile(b.reference_ms, 50)},
      {"noisy_speedup_p50",
       Percentile(b.reference_ms, 50) / std::max(1e-9, Percentile(b.fast_ms, 50))},
      {"noisy_pose_diff_m", b.pose_diff_m},
      {"noisy_pose_diff_deg", b.pose_diff_deg},
  };
  if (!json_path.empty() && !WriteJson(json_path, json)) return 1;
  return 0;
}

const bool kRegistered = RegisterBench(
    {"track", "per-keyframe tracking latency, fast vs reference mode (P1)", &RunTrack});

}  // namespace
}  // namespace lineloc::bench
