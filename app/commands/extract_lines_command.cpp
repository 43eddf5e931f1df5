// `lineloc extract-lines`: the 3D line map of a point cloud (PCD or PLY), written as line_3d.txt.
#include "lineloc/app/command.h"
#include "lineloc/core/config.h"
#include "lineloc/core/extraction/line_extraction.h"
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/io.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <optional>

namespace lineloc::app {
namespace {

struct ExtractArgs {
  std::string cloud, out, config, json, viewpoints;
  std::optional<double> voxel_size_m;
  std::optional<double> min_length_m;
  std::optional<int> threads;
  bool no_intersections = false;
  bool quiet = false;
};

// --config first, then the flags given on the command line on top.
core::Status ResolveOptions(const ExtractArgs& args, core::LineExtractionOptions* options) {
  core::LinelocConfig config;
  if (!args.config.empty()) LINELOC_RETURN_IF_ERROR(config.Load(args.config));
  *options = config.extraction;
  if (args.voxel_size_m) options->voxel_size_m = *args.voxel_size_m;
  if (args.min_length_m) options->min_segment_length_m = *args.min_length_m;
  if (args.threads) options->num_threads = *args.threads;
  if (args.no_intersections) options->intersect_planes = false;
  std::string error;
  if (!options->IsValid(&error))
    return core::Status::InvalidArgument("extraction options: " + error);
  return core::Status::Ok();
}

// One line per stage on stderr: "[3/7] normals ... done".
core::ProgressCallback StageProgress(bool quiet, int stage_count) {
  if (quiet) return {};
  auto stage = std::make_shared<int>(0);
  return [stage, stage_count](std::string_view name, double fraction) {
    if (fraction <= 0.0) {
      ++*stage;
      std::fprintf(stderr, "lineloc: extract-lines: [%d/%d] %.*s ...", *stage, stage_count,
                   static_cast<int>(name.size()), name.data());
    } else if (fraction >= 1.0) {
      std::fprintf(stderr, " done\n");
    }
  };
}

void PrintSummary(const core::LineExtractionSummary& summary, const std::string& out) {
  std::printf("points in:      %zu (%zu non-finite dropped)\n", summary.points_in,
              summary.points_dropped_nonfinite);
  std::printf("voxels:         %zu (%zu in planes)\n", summary.voxels, summary.voxels_in_planes);
  std::printf("planes:         %d\n", summary.planes);
  std::printf("segments out:   %d (from %d contour and %d intersection segments) -> %s\n",
              summary.segments_out, summary.contour_segments, summary.intersection_segments,
              out.c_str());
  if (summary.shadow_segments > 0) {
    std::printf("shadow edges:   %d contour segments dropped (occluded from every viewpoint)\n",
                summary.shadow_segments);
  }
  for (const auto& stage : summary.stages) {
    std::printf("  %-14s %8.3f s  (CPU %.3f s)\n", stage.name.c_str(), stage.seconds,
                stage.cpu_seconds);
  }
  std::printf("  %-14s %8.3f s  (CPU %.3f s)\n", "total", summary.TotalSeconds(),
              summary.TotalCpuSeconds());
}

// --json: the summary's fields by name (docs/json.md).
core::Status WriteSummaryJson(const ExtractArgs& args, const core::LineExtractionSummary& summary) {
  nlohmann::ordered_json stages = nlohmann::ordered_json::array();
  for (const auto& stage : summary.stages) {
    stages.push_back(
        {{"name", stage.name}, {"seconds", stage.seconds}, {"cpu_seconds", stage.cpu_seconds}});
  }
  const nlohmann::ordered_json json = {
      {"cloud", args.cloud},
      {"out", args.out},
      {"points_in", summary.points_in},
      {"points_dropped_nonfinite", summary.points_dropped_nonfinite},
      {"voxels", summary.voxels},
      {"voxels_in_planes", summary.voxels_in_planes},
      {"planes", summary.planes},
      {"contour_segments", summary.contour_segments},
      {"shadow_segments", summary.shadow_segments},
      {"intersection_segments", summary.intersection_segments},
      {"segments_out", summary.segments_out},
      {"extent_m", summary.extent_m},
      {"seconds", summary.TotalSeconds()},
      {"cpu_seconds", summary.TotalCpuSeconds()},
      {"stages", stages},
      {"warnings", summary.warnings}};
  return core::WriteFileAtomic(args.json, json.dump(2) + "\n");
}

int RunExtractLines(const ExtractArgs& args) {
  core::LineExtractionOptions options;
  core::Status status = ResolveOptions(args, &options);
  if (!status.ok()) return ReportError(status);
  core::PointCloud cloud;
  status = core::ReadPointCloud(args.cloud, &cloud);
  if (!status.ok()) return ReportError(status);
  if (!args.viewpoints.empty()) {
    status = core::ReadViewpoints(args.viewpoints, &cloud.viewpoints);
    if (!status.ok()) return ReportError(status);
  }
  core::LineMap lines;
  core::LineExtractionSummary summary;
  status = core::ExtractLines(cloud, options, &lines, &summary,
                              StageProgress(args.quiet, options.intersect_planes ? 7 : 6));
  for (const std::string& warning : summary.warnings) {
    std::fprintf(stderr, "lineloc: warning: %s: %s\n", args.cloud.c_str(), warning.c_str());
  }
  if (!status.ok()) return ReportError(args.cloud + ": " + status.message());
  if (lines.empty()) {
    std::fprintf(stderr,
                 "lineloc: error: %s: no line segments found (%d planes); is voxel_size_m (%.3f m) "
                 "at least the point spacing?\n",
                 args.cloud.c_str(), summary.planes, options.voxel_size_m);
    return kExitFailure;
  }
  status = core::WriteLineMap(args.out, lines);
  if (!status.ok()) return ReportError(status);
  PrintSummary(summary, args.out);
  if (!args.json.empty()) {
    status = WriteSummaryJson(args, summary);
    if (!status.ok()) return ReportError(status);
  }
  return kExitOk;
}

std::function<int()> SetupExtractLines(CLI::App* sub) {
  auto args = std::make_shared<ExtractArgs>();
  sub->add_option("--cloud", args->cloud, "point cloud in metres: .pcd (ascii/binary) or .ply")
      ->required();
  sub->add_option("--out", args->out, "line map to write (line_3d.txt: x1 y1 z1 x2 y2 z2)")
      ->required();
  sub->add_option("--config", args->config, "lineloc config file (its extraction section)");
  sub->add_option("--viewpoints", args->viewpoints,
                  "scanner stations, `x y z` per line (lineloc synth writes scan_viewpoints.txt): "
                  "contour lines that only edge an occlusion shadow are dropped");
  sub->add_option("--voxel", args->voxel_size_m,
                  "voxel size, metres (default 0.02; about the point spacing or larger)");
  sub->add_option("--min-length", args->min_length_m,
                  "shortest segment kept, metres (default 0.3)");
  sub->add_option("--threads", args->threads, "worker threads (0: all cores)");
  sub->add_flag("--no-intersections", args->no_intersections,
                "contour lines only (no plane-plane intersection lines)");
  sub->add_flag("--quiet", args->quiet, "no progress on stderr");
  sub->add_option("--json", args->json, "write the summary as JSON here (docs/json.md)");
  return [args] { return RunExtractLines(*args); };
}

const bool kRegistered = RegisterCommand(
    {"extract-lines", "3D line map from a point cloud (PCD/PLY): planes, contours, intersections",
     40, &SetupExtractLines});

}  // namespace
}  // namespace lineloc::app
