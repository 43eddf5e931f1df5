#include "lineloc/core/io.h"

#include "bench.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>

namespace lineloc::bench {
namespace {

std::map<std::string, BenchSpec>& Registry() {
  static std::map<std::string, BenchSpec> registry;
  return registry;
}

}  // namespace

bool RegisterBench(BenchSpec spec) {
  Registry()[spec.name] = std::move(spec);
  return true;
}

double Percentile(std::vector<double> samples, double q) {
  if (samples.empty()) return 0.0;
  std::sort(samples.begin(), samples.end());
  const double pos = q / 100.0 * (samples.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, samples.size() - 1);
  return samples[lo] + (pos - lo) * (samples[hi] - samples[lo]);
}

bool WriteJson(const std::string& path, const nlohmann::json& json) {
  const core::Status status = core::WriteFileAtomic(path, json.dump(2) + "\n");
  if (!status.ok()) std::fprintf(stderr, "lineloc-bench: error: %s\n", status.message().c_str());
  return status.ok();
}

double ThreadCpuStopwatch::Now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double LoadAverage() {
  double load = -1.0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = -1.0;
    std::fclose(f);
  }
  return load;
}

double PeakRssMb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      in >> kb;
      return kb / 1024.0;
    }
  }
  return 0.0;
}

}  // namespace lineloc::bench

int main(int argc, char** argv) {
  using lineloc::bench::Registry;
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::printf("lineloc-bench NAME [options]   (NAME --help for its options)\n\nbenchmarks:\n");
    for (const auto& [name, spec] : Registry()) {
      std::printf("  %-10s %s\n", name.c_str(), spec.summary.c_str());
    }
    return argc < 2 ? 2 : 0;
  }
  const auto it = Registry().find(argv[1]);
  if (it == Registry().end()) {
    std::fprintf(stderr, "lineloc-bench: error: unknown benchmark '%s' (see --help)\n", argv[1]);
    return 2;
  }
  return it->second.run(argc - 1, argv + 1);
}
