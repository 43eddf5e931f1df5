#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace lineloc::bench {

// A `lineloc-bench NAME` subcommand: parses its own argv (argv[0] = NAME) and returns the exit
// code. Each benchmark prints a short table and writes its named fields with --json FILE.
struct BenchSpec {
  std::string name;
  std::string summary;
  std::function<int(int argc, char** argv)> run;
};
bool RegisterBench(BenchSpec spec);

// Percentile q in [0, 100] of samples (linear interpolation); 0 for none.
double Percentile(std::vector<double> samples, double q);

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double ElapsedMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Thread CPU time (CLOCK_THREAD_CPUTIME_ID): insensitive to the load of the shared machine,
// exact for single-threaded work.
class ThreadCpuStopwatch {
 public:
  ThreadCpuStopwatch() : start_(Now()) {}
  double ElapsedMs() const { return Now() - start_; }

 private:
  static double Now();
  double start_;
};

// The 1-minute load average (/proc/loadavg); -1 when it cannot be read.
double LoadAverage();

// Writes the JSON atomically; prints an error and returns false on failure.
bool WriteJson(const std::string& path, const nlohmann::json& json);
// Peak resident set size of this process, MiB (from /proc/self/status VmHWM).
double PeakRssMb();

}  // namespace lineloc::bench
