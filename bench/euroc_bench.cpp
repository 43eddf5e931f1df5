// `lineloc-bench euroc`: protocol A (bench/README.md). For each EuRoC sequence, seed and start:
// simulate (lineloc simulate's core) -> track (core Tracker) -> evaluate (lineloc eval's core), and
// print prior vs tracked ATE (no alignment; SE3 on the first 200 poses), RPE, fallback rate.
// Occlusion is not modelled by the simulation.
#include "lineloc/core/config.h"

#include "bench.h"
#include "euroc_bench_internal.h"
#include <CLI/CLI.hpp>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

namespace lineloc::bench {
namespace {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

struct EurocArgs {
  std::string data_dir, json_path, config_path, out_dir, frames_dir;
  std::string sequences =
      "V1_01_easy,V1_02_medium,V1_03_difficult,V2_01_easy,V2_02_medium,V2_03_difficult";
  std::string seeds = "1,2,3";
  std::string starts = "gt,pnp";
  std::string simulation_config;  // a `simulation:` section, e.g. a written simulation.yaml
  std::string profile = "default";
  std::string compare;  // comma-separated variants: window0, paper
  int threads = 2;
};

// The goals of issue 11 per profile: tracked ATE at most this, and this many times below the
// prior (default: protocol A's 0.05 m / 5x, which the issue tightens to 0.02 m).
void ProfileGoal(core::SimulationProfile profile, double* max_ate_m, double* min_ratio) {
  *max_ate_m = profile == core::SimulationProfile::kHard ? 0.05 : 0.02;
  *min_ratio = profile == core::SimulationProfile::kDefault  ? 5.0
               : profile == core::SimulationProfile::kStress ? 20.0
                                                             : 10.0;
}

// window0: the same tracker without window; paper: the original method (VIO exact inside the
// window, no recovery) with the same solver.
core::Status MakeVariants(const std::string& names, const core::TrackerOptions& base,
                          std::vector<TrackerVariant>* variants) {
  for (const std::string& name : SplitList(names)) {
    TrackerVariant variant{name, base};
    if (name == "window0") {
      variant.options.window_size = 0;
    } else if (name == "paper") {
      variant.options.vio.in_window = false;
      variant.options.recovery.enabled = false;
      variant.options.matcher.collinear_px = 0.0;  // the paper's matcher and refinement
      variant.options.refinement_iterations = 2;
      variant.options.refinement_shrink = 0.8;
    } else {
      return core::Status::InvalidArgument("--compare: unknown variant '" + name +
                                           "'; expected window0 and/or paper");
    }
    variants->push_back(variant);
  }
  return core::Status::Ok();
}

core::Status LoadSimulationOptions(const std::string& path, core::SimulationOptions* options) {
  if (path.empty()) return core::Status::Ok();
  core::ConfigFile file;
  LINELOC_RETURN_IF_ERROR(file.Load(path));
  LINELOC_RETURN_IF_ERROR(file.Apply(core::MakeSection("simulation", "", options)));
  std::string error;
  if (!options->IsValid(&error)) return core::Status::InvalidArgument(path + ": " + error);
  return core::Status::Ok();
}

struct Job {
  const SequenceInputs* inputs = nullptr;
  int seed = 0;
  std::string start;
};

// Runs the jobs on `threads` threads (each run is independent); results in job order.
core::Status RunJobs(const std::vector<Job>& jobs, const core::SimulationOptions& base,
                     const core::TrackerOptions& tracker,
                     const std::vector<TrackerVariant>& variants, const std::string& out_dir,
                     const std::string& frames_dir, int threads, std::vector<RunResult>* runs) {
  runs->assign(jobs.size(), RunResult());
  std::vector<core::Status> statuses(jobs.size());
  std::atomic<size_t> next{0};
  std::mutex print;
  auto worker = [&] {
    for (size_t i; (i = next++) < jobs.size();) {
      core::SimulationOptions simulation = base;
      simulation.seed = jobs[i].seed;
      core::StatusOr<RunResult> run = RunSequence(*jobs[i].inputs, simulation, tracker, variants,
                                                  jobs[i].start, out_dir, frames_dir);
      std::lock_guard<std::mutex> lock(print);
      if (!run.ok()) {
        statuses[i] =
            run.status().WithContext(jobs[i].inputs->name + " seed " +
                                     std::to_string(jobs[i].seed) + " " + jobs[i].start + ": ");
        continue;
      }
      PrintRun(*run);
      (*runs)[i] = *run;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  for (const core::Status& s : statuses) LINELOC_RETURN_IF_ERROR(s);
  return core::Status::Ok();
}

void PrintTable(const std::vector<SequenceSummary>& rows, double max_ate_m, double min_ratio) {
  std::printf("\n%-16s %-5s %8s %8s | %8s %8s %8s %8s %7s %7s | %5s %5s %5s %6s | %6s %6s",
              "sequence", "start", "priorATE", "prior200", "ATE", "ATEworst", "ATE200", "RPE7m",
              "fallbk%", "prec%", "lost", "recov", "endL", "frRec", "p50ms", "p99ms");
  if (!rows.empty()) {
    for (const std::string& name : rows.front().variant_names)
      std::printf(" %10s", (name + "ATE").c_str());
  }
  std::printf(" | ATE<=%.2f m & %.0fx prior\n", max_ate_m, min_ratio);
  for (const SequenceSummary& r : rows) {
    std::printf(
        "%-16s %-5s %8.3f %8.3f | %8.4f %8.4f %8.4f %8.4f %7.2f %7.1f | %5d %5d %5d %6.1f | %6.2f "
        "%6.2f",
        r.sequence.c_str(), r.start.c_str(), r.prior_ate_m, r.prior_ate_se3_200_m, r.tracked_ate_m,
        r.tracked_ate_worst_m, r.tracked_ate_se3_200_m, r.tracked_rpe7_m, 100.0 * r.fallback_rate,
        100.0 * r.match_precision, r.lost_episodes, r.recovered_episodes, r.runs_ending_lost,
        r.frames_to_recover, r.ms_p50, r.ms_p99);
    for (double ate : r.variant_ate_m) std::printf(" %10.4f", ate);
    std::printf(" | %s\n", r.pass ? "pass" : "FAIL");
  }
  std::printf(
      "ATE columns: RMSE in metres, mean over seeds (ATEworst: worst seed); prior200 / "
      "ATE200: SE3 alignment on the first 200 poses (the paper's protocol); RPE: tracked "
      "translation RMSE over 7 m segments; prec: matches to the right map line; lost / recov / "
      "endL: lost episodes, recovered ones, runs ending lost (sums over seeds); frRec: frames to "
      "recover; p50/p99: per-frame Track() time, mean over seeds. Occlusion is not modelled.\n");
}

int RunEuroc(int argc, char** argv) {
  CLI::App app{
      "protocol A (bench/README.md): simulate -> track -> eval on the real EuRoC maps and ground "
      "truths",
      "lineloc-bench euroc"};
  EurocArgs args;
  const char* env = std::getenv("LINELOC_DATA");
  args.data_dir = env ? env : "/work/shared/data";
  app.add_option("--data", args.data_dir, "the shared data folder (LINELOC_DATA)")
      ->capture_default_str();
  app.add_option("--sequences", args.sequences, "comma-separated EuRoC sequences")
      ->capture_default_str();
  app.add_option("--seeds", args.seeds, "comma-separated simulation seeds")->capture_default_str();
  app.add_option("--starts", args.starts, "gt and/or pnp")->capture_default_str();
  app.add_option("--config", args.config_path, "lineloc config for the tracker's options");
  app.add_option("--out-dir", args.out_dir,
                 "also write each run's simulated sequence and tracked trajectory here");
  app.add_option("--frames-dir", args.frames_dir,
                 "write <sequence>_seed<N>_<start>_frames.csv here: per frame the error against "
                 "the ground truth, the evidence and confidence, the matches' truth, stage times");
  app.add_option("--sim-config", args.simulation_config,
                 "YAML with a `simulation:` section overriding the noise models (a simulation.yaml "
                 "written by lineloc simulate works); the seeds come from --seeds");
  app.add_option("--threads", args.threads, "runs in parallel")->capture_default_str();
  app.add_option("--profile", args.profile,
                 "inputs: default, stress (VIO drifting ~4x faster) or hard (stress + clutter 3, "
                 "observation 0.5, 1.5 px); --sim-config overrides on top")
      ->capture_default_str();
  app.add_option("--compare", args.compare,
                 "also track the same inputs with: window0 (no window) and/or paper (VIO exact in "
                 "the window, the original method), comma-separated");
  app.add_option("--json", args.json_path, "write the named fields here");
  CLI11_PARSE(app, argc, argv);
  core::LinelocConfig config;
  if (!args.config_path.empty()) {
    if (const core::Status s = config.Load(args.config_path); !s.ok()) {
      std::fprintf(stderr, "lineloc-bench: error: %s\n", s.message().c_str());
      return 2;
    }
  }
  config.tracker.record_candidates = false;
  core::SimulationOptions simulation;
  core::SimulationProfile profile;
  if (!core::ParseSimulationProfile(args.profile, &profile)) {
    std::fprintf(stderr, "lineloc-bench: error: --profile '%s': expected default, stress or hard\n",
                 args.profile.c_str());
    return 2;
  }
  core::ApplySimulationProfile(profile, &simulation);
  std::vector<TrackerVariant> variants;
  if (const core::Status s = MakeVariants(args.compare, config.tracker, &variants); !s.ok()) {
    std::fprintf(stderr, "lineloc-bench: error: %s\n", s.message().c_str());
    return 2;
  }
  if (const core::Status s = LoadSimulationOptions(args.simulation_config, &simulation); !s.ok()) {
    std::fprintf(stderr, "lineloc-bench: error: %s\n", s.message().c_str());
    return 2;
  }
  std::vector<int> seeds;
  for (const std::string& s : SplitList(args.seeds)) seeds.push_back(std::atoi(s.c_str()));
  Stopwatch total;
  std::vector<std::unique_ptr<SequenceInputs>> inputs;
  std::vector<Job> jobs;
  for (const std::string& sequence : SplitList(args.sequences)) {
    inputs.push_back(std::make_unique<SequenceInputs>());
    if (const core::Status s = LoadSequenceInputs(args.data_dir, sequence, inputs.back().get());
        !s.ok()) {
      std::fprintf(stderr, "lineloc-bench: error: %s\n", s.message().c_str());
      return 2;
    }
    for (int seed : seeds) {
      for (const std::string& start : SplitList(args.starts))
        jobs.push_back({inputs.back().get(), seed, start});
    }
  }
  std::vector<RunResult> runs;
  if (const core::Status s = RunJobs(jobs, simulation, config.tracker, variants, args.out_dir,
                                     args.frames_dir, args.threads, &runs);
      !s.ok()) {
    std::fprintf(stderr, "lineloc-bench: error: %s\n", s.message().c_str());
    return 2;
  }
  double max_ate_m = 0, min_ratio = 0;
  ProfileGoal(profile, &max_ate_m, &min_ratio);
  const std::vector<SequenceSummary> rows = Summarise(runs, max_ate_m, min_ratio);
  PrintTable(rows, max_ate_m, min_ratio);
  const double seconds = total.ElapsedMs() / 1000.0;
  std::printf("total %.1f s for %zu runs\n", seconds, runs.size());
  nlohmann::json json = ToJson(runs, rows, seconds);
  json["profile"] = args.profile;
  json["goal_max_ate_m"] = max_ate_m;
  json["goal_min_prior_ratio"] = min_ratio;
  if (!args.json_path.empty() && !WriteJson(args.json_path, json)) return 1;
  bool all_pass = true;
  for (const SequenceSummary& r : rows) all_pass &= r.pass;
  return all_pass ? 0 : 1;
}

const bool kRegistered = RegisterBench({"euroc",
                                        "protocol A (bench/README.md): tracking accuracy on "
                                        "simulated observations of the real EuRoC maps",
                                        &RunEuroc});

}  // namespace
}  // namespace lineloc::bench
