// `lineloc-bench euroc`: BENCHMARKS.md A. For each EuRoC sequence, seed and start: simulate
// (lineloc simulate's core) -> track (core Tracker) -> evaluate (lineloc eval's core), and print
// prior vs tracked ATE (no alignment; SE3 on the first 200 poses), RPE, fallback rate.
// Occlusion is not modelled by the simulation.
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <CLI/CLI.hpp>

#include "bench.h"
#include "euroc_bench_internal.h"
#include "lineloc/core/config.h"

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
  std::string data_dir, json_path, config_path, out_dir;
  std::string sequences = "V1_01_easy,V1_02_medium,V1_03_difficult,V2_01_easy,V2_02_medium,V2_03_difficult";
  std::string seeds = "1,2,3";
  std::string starts = "gt,pnp";
  core::SimulationOptions simulation;
};

void PrintTable(const std::vector<SequenceSummary>& rows) {
  std::printf("\n%-16s %-5s %8s %8s | %8s %8s %8s %8s %8s %7s %7s %7s | %s\n", "sequence", "start",
              "priorATE", "prior200", "ATE", "ATEworst", "ATE200", "RPE7m", "RPE37m", "fallbk%",
              "prec%", "clutt%", "ATE<=5cm & 5x prior");
  for (const SequenceSummary& r : rows) {
    std::printf("%-16s %-5s %8.3f %8.3f | %8.4f %8.4f %8.4f %8.4f %8.4f %7.2f %7.1f %7.1f | %s\n",
                r.sequence.c_str(), r.start.c_str(), r.prior_ate_m, r.prior_ate_se3_200_m,
                r.tracked_ate_m, r.tracked_ate_worst_m, r.tracked_ate_se3_200_m, r.tracked_rpe7_m,
                r.tracked_rpe37_m, 100.0 * r.fallback_rate, 100.0 * r.match_precision,
                100.0 * r.clutter_match_rate, r.pass ? "pass" : "FAIL");
  }
  std::printf("ATE columns: RMSE in metres, mean over seeds (ATEworst: worst seed); prior200 / "
              "ATE200: SE3 alignment on the first 200 poses (the paper's protocol); RPE: tracked "
              "translation RMSE over 7 / 37 m segments; prec: matches to the right map line; "
              "clutt: matches to clutter segments. Occlusion is not modelled.\n");
}

int RunEuroc(int argc, char** argv) {
  CLI::App app{"BENCHMARKS A: simulate -> track -> eval on the real EuRoC maps and ground truths",
               "lineloc-bench euroc"};
  EurocArgs args;
  const char* env = std::getenv("LINELOC_DATA");
  args.data_dir = env ? env : "/work/shared/data";
  app.add_option("--data", args.data_dir, "the shared data folder (LINELOC_DATA)")->capture_default_str();
  app.add_option("--sequences", args.sequences, "comma-separated EuRoC sequences")->capture_default_str();
  app.add_option("--seeds", args.seeds, "comma-separated simulation seeds")->capture_default_str();
  app.add_option("--starts", args.starts, "gt and/or pnp")->capture_default_str();
  app.add_option("--config", args.config_path, "lineloc config for the tracker's options");
  app.add_option("--out-dir", args.out_dir, "also write each run's simulated sequence and tracked trajectory here");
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
  std::vector<int> seeds;
  for (const std::string& s : SplitList(args.seeds)) seeds.push_back(std::atoi(s.c_str()));
  Stopwatch total;
  std::vector<RunResult> runs;
  for (const std::string& sequence : SplitList(args.sequences)) {
    SequenceInputs inputs;
    if (const core::Status s = LoadSequenceInputs(args.data_dir, sequence, &inputs); !s.ok()) {
      std::fprintf(stderr, "lineloc-bench: error: %s\n", s.message().c_str());
      return 2;
    }
    for (int seed : seeds) {
      for (const std::string& start : SplitList(args.starts)) {
        core::SimulationOptions simulation = args.simulation;
        simulation.seed = seed;
        const core::StatusOr<RunResult> run =
            RunSequence(inputs, simulation, config.tracker, start, args.out_dir);
        if (!run.ok()) {
          std::fprintf(stderr, "lineloc-bench: error: %s seed %d %s: %s\n", sequence.c_str(), seed,
                       start.c_str(), run.status().message().c_str());
          return 2;
        }
        PrintRun(*run);
        runs.push_back(*run);
      }
    }
  }
  const std::vector<SequenceSummary> rows = Summarise(runs);
  PrintTable(rows);
  const double seconds = total.ElapsedMs() / 1000.0;
  std::printf("total %.1f s for %zu runs\n", seconds, runs.size());
  if (!args.json_path.empty() && !WriteJson(args.json_path, ToJson(runs, rows, seconds))) return 1;
  bool all_pass = true;
  for (const SequenceSummary& r : rows) all_pass &= r.pass;
  return all_pass ? 0 : 1;
}

const bool kRegistered = RegisterBench(
    {"euroc", "BENCHMARKS A: tracking accuracy on simulated observations of the real EuRoC maps",
     &RunEuroc});

}  // namespace
}  // namespace lineloc::bench
