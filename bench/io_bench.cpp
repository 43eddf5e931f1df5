// `lineloc-bench io`: line-map parsing speed, our reader vs a plain iostream parse of the same
// file in the same run (both produce the same segments).
#include "lineloc/core/io.h"

#include "bench.h"
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>

namespace lineloc::bench {
namespace {

size_t IostreamParse(const std::string& path) {
  std::ifstream in(path);
  double v[6];
  size_t n = 0;
  while (in >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5]) ++n;
  return n;
}

int RunIo(int argc, char** argv) {
  CLI::App app{"line map parsing: lineloc reader vs a plain iostream parse", "lineloc-bench io"};
  std::string map_path, json_path;
  int repeats = 50;
  app.add_option("--map", map_path, "line_3d.txt to parse")->required();
  app.add_option("--repeats", repeats, "timed repetitions");
  app.add_option("--json", json_path, "write the named fields here");
  CLI11_PARSE(app, argc, argv);
  std::vector<double> ours, baseline;
  size_t segments = 0, baseline_segments = 0;
  for (int i = 0; i < repeats; ++i) {
    core::LineMap map;
    Stopwatch a;
    const core::Status status = core::ReadLineMap(map_path, &map);
    ours.push_back(a.ElapsedMs());
    if (!status.ok()) {
      std::fprintf(stderr, "lineloc-bench: error: %s\n", status.message().c_str());
      return 2;
    }
    segments = map.size();
    Stopwatch b;
    baseline_segments = IostreamParse(map_path);
    baseline.push_back(b.ElapsedMs());
  }
  const nlohmann::json json = {
      {"segments", segments},
      {"baseline_segments", baseline_segments},
      {"ours_ms_p50", Percentile(ours, 50)},
      {"ours_ms_p99", Percentile(ours, 99)},
      {"iostream_ms_p50", Percentile(baseline, 50)},
      {"iostream_ms_p99", Percentile(baseline, 99)},
      {"ratio_p50", Percentile(baseline, 50) / std::max(1e-9, Percentile(ours, 50))},
  };
  std::printf("%-10s %10s %10s\n", "parser", "p50 ms", "p99 ms");
  std::printf("%-10s %10.3f %10.3f\n", "lineloc", Percentile(ours, 50), Percentile(ours, 99));
  std::printf("%-10s %10.3f %10.3f\n", "iostream", Percentile(baseline, 50),
              Percentile(baseline, 99));
  std::printf("segments: %zu (iostream %zu)\n", segments, baseline_segments);
  if (!json_path.empty() && !WriteJson(json_path, json)) return 1;
  return 0;
}

const bool kRegistered = RegisterBench({"io", "line map parsing vs iostream", &RunIo});

}  // namespace
}  // namespace lineloc::bench
