// `lineloc-bench detect`: P2 (bench/README.md). Per-frame time of every detector plus the
// post-processing on the real 752x480 frames, one thread, against OpenCV LSD
// (cv::createLineSegmentDetector, default refinement) run in the same process on the same frames.
#include "lineloc/core/config.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"

#include "bench.h"
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <map>

namespace lineloc::bench {
namespace {

struct Variant {
  std::string name;  // JSON field prefix
  core::LineDetectorOptions options;
  std::unique_ptr<core::LineDetector> detector;
  std::vector<double> total_ms, detect_ms, post_ms;
  double segments = 0, raw_segments = 0;
  int runs = 0;
};

// Each detector with the default post-processing, the default one also with image
// undistortion, and the LSD baseline: no undistortion, no post-processing.
std::vector<Variant> MakeVariants(const core::LineDetectorOptions& defaults) {
  std::vector<Variant> variants;
  for (core::DetectorKind kind : core::AllDetectorKinds()) {
    Variant v;
    v.name = core::DetectorName(kind);
    v.options = defaults;
    v.options.detector = kind;
    variants.push_back(std::move(v));
  }
  Variant image_mode;
  image_mode.name = std::string(core::DetectorName(defaults.detector)) + "_image_undistortion";
  image_mode.options = defaults;
  image_mode.options.undistortion = core::UndistortionMode::kImage;
  variants.push_back(std::move(image_mode));
  Variant lsd_raw;
  lsd_raw.name = "lsd_raw";
  lsd_raw.options.detector = core::DetectorKind::kLsd;
  lsd_raw.options.undistortion = core::UndistortionMode::kNone;
  lsd_raw.options.postprocess.merge_fragments = false;
  lsd_raw.options.postprocess.min_length_px = 0.0;
  variants.push_back(std::move(lsd_raw));
  return variants;
}

bool RunVariant(const core::GrayImage& image, Variant* v) {
  std::vector<core::Segment2d> lines;
  core::DetectionSummary summary;
  Stopwatch watch;
  const core::Status status = v->detector->Detect(image.View(), &lines, &summary);
  const double ms = watch.ElapsedMs();
  if (!status.ok()) {
    std::fprintf(stderr, "lineloc-bench: error: %s\n", status.message().c_str());
    return false;
  }
  v->total_ms.push_back(ms);
  v->detect_ms.push_back(summary.detect_ms);
  v->post_ms.push_back(summary.postprocess_ms);
  v->segments += summary.final_segments;
  v->raw_segments += summary.raw_segments;
  ++v->runs;
  return true;
}

void AddFields(const Variant& v, nlohmann::json* json) {
  (*json)[v.name + "_ms_p50"] = Percentile(v.total_ms, 50);
  (*json)[v.name + "_ms_p99"] = Percentile(v.total_ms, 99);
  (*json)[v.name + "_detect_ms_p50"] = Percentile(v.detect_ms, 50);
  (*json)[v.name + "_postprocess_ms_p50"] = Percentile(v.post_ms, 50);
  (*json)[v.name + "_segments_per_frame"] = v.runs ? v.segments / v.runs : 0.0;
  (*json)[v.name + "_raw_segments_per_frame"] = v.runs ? v.raw_segments / v.runs : 0.0;
}

int RunDetect(int argc, char** argv) {
  CLI::App app{"P2: 2D line detection per frame, one thread, vs OpenCV LSD",
               "lineloc-bench detect"};
  std::string dataset_path, json_path, config_path;
  int repeats = 3;
  app.add_option("--dataset", dataset_path, "EuRoC folder (e.g. euroc_v101_micro)")->required();
  app.add_option("--repeats", repeats, "passes over all frames")->check(CLI::PositiveNumber);
  app.add_option("--config", config_path, "lineloc config (its detector section is the default)");
  app.add_option("--json", json_path, "write the named fields here");
  CLI11_PARSE(app, argc, argv);
  core::SetOpenCvThreads(1);
  core::Dataset dataset;
  core::Status status = core::LoadDataset(dataset_path, &dataset);
  std::vector<core::GrayImage> images(dataset.frames.size());
  for (size_t i = 0; status.ok() && i < images.size(); ++i) {
    status = core::ReadGrayImage(dataset.frames[i].image_path, &images[i]);
  }
  core::LinelocConfig config;
  if (status.ok() && !config_path.empty()) status = config.Load(config_path);
  const core::LineDetectorOptions defaults = config.detector;
  std::vector<Variant> variants = MakeVariants(defaults);
  for (Variant& v : variants) {
    if (status.ok()) status = core::LineDetector::Create(v.options, &dataset.camera(), &v.detector);
  }
  if (!status.ok()) {
    std::fprintf(stderr, "lineloc-bench: error: %s\n", status.message().c_str());
    return 2;
  }
  // Interleaved: every variant on a frame before the next frame, so load changes hit all alike.
  for (int pass = 0; pass < repeats; ++pass) {
    for (const core::GrayImage& image : images) {
      for (Variant& v : variants) {
        if (!RunVariant(image, &v)) return 2;
      }
    }
  }
  nlohmann::json json = {{"frames", images.size()},
                         {"repeats", repeats},
                         {"threads", 1},
                         {"width", dataset.camera().width},
                         {"height", dataset.camera().height},
                         {"default_detector", core::DetectorName(defaults.detector)}};
  std::printf("%-32s %9s %9s %9s %9s %8s\n", "detector (+post-processing)", "p50 ms", "p99 ms",
              "detect", "post", "lines");
  for (const Variant& v : variants) {
    AddFields(v, &json);
    std::printf("%-32s %9.2f %9.2f %9.2f %9.3f %8.1f\n", v.name.c_str(), Percentile(v.total_ms, 50),
                Percentile(v.total_ms, 99), Percentile(v.detect_ms, 50), Percentile(v.post_ms, 50),
                v.runs ? v.segments / v.runs : 0.0);
  }
  const Variant& lsd = variants.back();
  const Variant& chosen = *std::find_if(variants.begin(), variants.end(), [&](const Variant& v) {
    return v.name == core::DetectorName(defaults.detector);
  });
  json["speedup_vs_lsd"] =
      Percentile(lsd.total_ms, 50) / std::max(1e-9, Percentile(chosen.total_ms, 50));
  json["speedup_vs_lsd_p99"] =
      Percentile(lsd.total_ms, 99) / std::max(1e-9, Percentile(chosen.total_ms, 99));
  std::printf("speedup_vs_lsd (%s + post-processing vs raw LSD, p50): %.2f\n",
              core::DetectorName(defaults.detector), json["speedup_vs_lsd"].get<double>());
  if (!json_path.empty() && !WriteJson(json_path, json)) return 1;
  return 0;
}

const bool kRegistered =
    RegisterBench({"detect", "P2: 2D line detection per frame vs OpenCV LSD", &RunDetect});

}  // namespace
}  // namespace lineloc::bench
