// `lineloc-bench extract`: protocol P3. Seconds per million points of ExtractLines on generated
// building clouds (same area density, the building grows with the point count) of 1M and 5M
// points, peak memory, recall and precision at 5 cm / 2 degrees against the true edges. The
// baseline is the figure measured for Lu et al.'s code on a 2-core machine like this one
// (protocol P3, bench/README.md): it cannot run in this process, so it is quoted.
#include "lineloc/core/extraction/line_extraction.h"
#include "lineloc/core/extraction/synthetic_cloud.h"
#include "lineloc/core/io.h"

#include "bench.h"
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <thread>

namespace lineloc::bench {
namespace {

constexpr double kLuSecondsPerMpts = 13.7;

// Resets VmHWM to the current RSS so that each size reports its own peak.
void ResetPeakRss() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
}

struct SizeResult {
  size_t points = 0;
  double area_m2 = 0.0;
  int true_edges = 0;
  std::vector<double> seconds;
  core::LineExtractionSummary summary;
  core::LineMapAccuracy accuracy;
  double peak_rss_mb = 0.0;
};

bool RunSize(size_t points, int repeats, double density, SizeResult* result) {
  const core::SyntheticScene scene = core::MakeBuildingSceneForPoints(points, density);
  const core::PointCloud cloud = core::SampleScene(scene, points, {});
  result->points = points;
  result->area_m2 = core::SceneArea(scene);
  result->true_edges = static_cast<int>(scene.true_edges.size());
  ResetPeakRss();
  for (int r = 0; r < repeats; ++r) {
    core::LineMap lines;
    Stopwatch watch;
    const core::Status status =
        core::ExtractLines(cloud, core::LineExtractionOptions(), &lines, &result->summary);
    result->seconds.push_back(watch.ElapsedMs() / 1000.0);
    if (!status.ok()) {
      std::fprintf(stderr, "lineloc-bench: error: %s\n", status.message().c_str());
      return false;
    }
    if (r == 0) result->accuracy = core::EvaluateLineMap(lines, scene.true_edges, 0.05, 2.0);
  }
  result->peak_rss_mb = PeakRssMb();
  return true;
}

nlohmann::json SizeJson(const SizeResult& r) {
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& stage : r.summary.stages) stages[stage.name] = stage.seconds;
  const double median = Percentile(r.seconds, 50);
  return {{"points", r.points},
          {"area_m2", r.area_m2},
          {"points_per_m2", r.points / r.area_m2},
          {"true_edges", r.true_edges},
          {"seconds_p50", median},
          {"seconds_p99", Percentile(r.seconds, 99)},
          {"sec_per_mpts", median / (r.points * 1e-6)},
          {"cpu_sec_per_mpts", r.summary.TotalCpuSeconds() / (r.points * 1e-6)},
          {"voxels", r.summary.voxels},
          {"planes", r.summary.planes},
          {"segments", r.summary.segments_out},
          {"stage_seconds", stages},
          {"recall", r.accuracy.recall},
          {"precision", r.accuracy.precision},
          {"precision_by_length", r.accuracy.precision_by_length},
          {"peak_rss_mb", r.peak_rss_mb}};
}

void PrintTable(const std::vector<SizeResult>& results) {
  std::printf("%-9s %8s %9s %8s %8s %9s %9s %8s %7s\n", "points", "area m2", "median s", "s/Mpts",
              "planes", "segments", "recall", "precis.", "RSS MB");
  for (const SizeResult& r : results) {
    const double median = Percentile(r.seconds, 50);
    std::printf("%-9zu %8.0f %9.2f %8.2f %8d %9d %9.3f %8.3f %7.0f\n", r.points, r.area_m2, median,
                median / (r.points * 1e-6), r.summary.planes, r.summary.segments_out,
                r.accuracy.recall, r.accuracy.precision, r.peak_rss_mb);
    std::printf("          %s", r.summary.BriefReport().c_str());
  }
}

int WriteCloud(size_t points, double density, const std::string& path) {
  const core::SyntheticScene scene = core::MakeBuildingSceneForPoints(points, density);
  core::Status status = core::WritePointCloud(path, core::SampleScene(scene, points, {}));
  if (status.ok()) status = core::WriteLineMap(path + ".edges.txt", scene.true_edges);
  if (!status.ok()) {
    std::fprintf(stderr, "lineloc-bench: error: %s\n", status.message().c_str());
    return 2;
  }
  std::printf("%s: %zu points, %zu true edges in %s.edges.txt\n", path.c_str(), points,
              scene.true_edges.size(), path.c_str());
  return 0;
}

int RunExtract(int argc, char** argv) {
  CLI::App app{"P3: 3D line extraction speed, memory and accuracy on building clouds",
               "lineloc-bench extract"};
  std::vector<size_t> sizes = {1000000, 5000000};
  int repeats = 1;
  double density = 3000.0;
  std::string json_path, cloud_path;
  app.add_option("--points", sizes, "cloud sizes, points");
  app.add_option("--write-cloud", cloud_path,
                 "only write the first size's cloud here (.pcd/.ply) and its true edges beside it "
                 "(<file>.edges.txt, line_3d.txt format), then exit");
  app.add_option("--repeats", repeats, "timed runs per size (median reported)")
      ->check(CLI::PositiveNumber);
  app.add_option("--density", density, "area density of the generated clouds, points per m^2");
  app.add_option("--json", json_path, "write the named fields here");
  CLI11_PARSE(app, argc, argv);
  if (!cloud_path.empty()) return WriteCloud(sizes.front(), density, cloud_path);
  std::vector<SizeResult> results(sizes.size());
  for (size_t i = 0; i < sizes.size(); ++i) {
    if (!RunSize(sizes[i], repeats, density, &results[i])) return 2;
  }
  PrintTable(results);
  nlohmann::json json;
  json["sizes"] = nlohmann::json::array();
  double worst_rate = 0.0, worst_recall = 1.0, worst_precision = 1.0, peak = 0.0;
  for (const SizeResult& r : results) {
    json["sizes"].push_back(SizeJson(r));
    worst_rate = std::max(worst_rate, Percentile(r.seconds, 50) / (r.points * 1e-6));
    worst_recall = std::min(worst_recall, r.accuracy.recall);
    worst_precision = std::min(worst_precision, r.accuracy.precision);
    peak = std::max(peak, r.peak_rss_mb);
  }
  // Linear when the rate (s per Mpts) of the largest cloud is within 25% of the smallest's.
  const double first_rate = json["sizes"].front()["sec_per_mpts"];
  const double last_rate = json["sizes"].back()["sec_per_mpts"];
  const double growth = last_rate / first_rate;
  json["sec_per_mpts"] = worst_rate;
  json["peak_rss_mb"] = peak;
  json["recall"] = worst_recall;
  json["precision"] = worst_precision;
  json["rate_growth_largest_vs_smallest"] = growth;
  json["linear"] = growth < 1.25;
  json["load_average_1min"] = LoadAverage();
  json["baseline_lu_sec_per_mpts"] = kLuSecondsPerMpts;
  json["speedup_vs_lu"] = kLuSecondsPerMpts / worst_rate;
  std::printf("sec_per_mpts %.2f (worst size), rate growth %.2fx from smallest to largest (%s)\n",
              worst_rate, growth, growth < 1.25 ? "linear" : "not linear");
  std::printf("Lu et al. 2019 code on this kind of machine: %.1f s/Mpts -> %.1fx faster\n",
              kLuSecondsPerMpts, kLuSecondsPerMpts / worst_rate);
  std::printf(
      "recall %.3f precision %.3f (worst size), peak RSS %.0f MB, load average %.1f on "
      "%u cores\n",
      worst_recall, worst_precision, peak, LoadAverage(), std::thread::hardware_concurrency());
  if (!json_path.empty() && !WriteJson(json_path, json)) return 1;
  return 0;
}

const bool kRegistered = RegisterBench(
    {"extract", "P3: 3D line extraction s/Mpts, memory, recall/precision", &RunExtract});

}  // namespace
}  // namespace lineloc::bench
