// `lineloc-bench e2e`: the whole chain on rendered synthetic sequences (docs/synth.md): synth ->
// scan.ply -> ExtractLines -> images -> detection -> tracking with the VIO prior -> ATE. Per
// scene and seed: prior and tracked ATE (no alignment) with the extracted map and with the true
// edges, extraction recall / precision against the true edges (5 cm / 2 deg), detection and
// tracking time per frame and the pipeline's frame rate on one thread (P6).
#include "lineloc/app/synth_sequence.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/evaluation/evaluation.h"
#include "lineloc/core/extraction/line_extraction.h"
#include "lineloc/core/io.h"
#include "lineloc/core/tracking/tracker.h"

#include "bench.h"
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

namespace lineloc::bench {
namespace {

namespace fs = std::filesystem;

struct E2eArgs {
  std::vector<std::string> scenes = {"office"};
  std::vector<int> seeds = {1, 2, 3};
  // 90 s at 20 Hz: a real EuRoC flight lasts 1.5-2.5 min. The prior's drift grows with time
  // (office seeds 1-6: 0.05-0.12 m ATE after 15 s, 0.22-0.30 m after 90 s), and "5x below the
  // prior" means something only once it has drifted as far as a real VIO does.
  int frames = 1800;
  bool reuse = false;  // keep a folder already rendered with the same options (synth.yaml)
  std::string detector = "fld";
  std::string out = "/tmp/lineloc_e2e";
  std::string json;
};

struct TrackRun {
  double ate_m = 0, ate_max_m = 0, rot_rmse_deg = 0, fallback_rate = 0;
  std::vector<double> track_ms;
};

struct E2eRun {
  std::string scene;
  int seed = 0, frames = 0, map_lines = 0, true_lines = 0;
  double synth_s = 0, extract_s = 0, path_m = 0, prior_ate_m = 0;
  core::LineMapAccuracy accuracy;  // against all true edges
  double scanned_recall = 0;       // of the parts of the true edges the scanner saw
  int scanned_lines = 0;
  std::vector<double> detect_ms;
  double mean_lines = 0;
  TrackRun extracted, truth;
};

core::Status DetectAll(const core::Dataset& dataset, const std::string& detector_name,
                       std::vector<std::vector<core::Segment2d>>* lines, E2eRun* run) {
  core::LineDetectorOptions options;
  LINELOC_RETURN_IF_ERROR(core::ParseDetectorKind(detector_name, &options.detector));
  std::unique_ptr<core::LineDetector> detector;
  LINELOC_RETURN_IF_ERROR(core::LineDetector::Create(options, &dataset.camera(), &detector));
  double total_lines = 0;
  for (const core::DatasetFrame& frame : dataset.frames) {
    core::GrayImage image;
    LINELOC_RETURN_IF_ERROR(core::ReadGrayImage(frame.image_path, &image));
    lines->emplace_back();
    const Stopwatch watch;
    LINELOC_RETURN_IF_ERROR(detector->Detect(image.View(), &lines->back()));
    run->detect_ms.push_back(watch.ElapsedMs());
    total_lines += lines->back().size();
  }
  run->mean_lines = total_lines / std::max<size_t>(1, dataset.frames.size());
  return core::Status::Ok();
}

core::Status Track(const core::Dataset& dataset, const core::LineMap& map,
                   const std::vector<std::vector<core::Segment2d>>& lines,
                   const core::Trajectory& prior, TrackRun* run) {
  core::TrackerOptions options;
  options.record_candidates = false;
  core::Tracker tracker(map, dataset.camera(), dataset.body_from_cam(), options);
  const core::Trajectory& gt = *dataset.groundtruth;
  tracker.Initialize(gt.poses.front().time_s, gt.poses.front().pose, prior.poses.front().pose);
  core::Trajectory tracked;
  tracked.poses.push_back(gt.poses.front());
  int fallbacks = 0;
  for (size_t k = 1; k < dataset.frames.size(); ++k) {
    core::FrameInput input;
    input.time_s = dataset.frames[k].time_s;
    input.lines = lines[k];
    input.prior_map_from_body = prior.Interpolated(input.time_s, 0.5);
    const Stopwatch watch;
    const core::FrameResult result = tracker.Track(input);
    run->track_ms.push_back(watch.ElapsedMs());
    fallbacks += result.is_fallback();
    tracked.poses.push_back({input.time_s, result.map_from_body});
  }
  core::EvaluationOptions eval;
  eval.max_time_diff_s = 1e-3;
  eval.rpe_lengths_m = {};
  const auto result = core::EvaluateTrajectory(tracked, gt, eval);
  LINELOC_RETURN_IF_ERROR(result.status());
  run->ate_m = result->ate_translation_m.rmse;
  run->ate_max_m = result->ate_translation_m.max;
  run->rot_rmse_deg = result->ate_rotation_deg.rmse;
  run->fallback_rate = static_cast<double>(fallbacks) / std::max<size_t>(1, tracked.size() - 1);
  return core::Status::Ok();
}

core::StatusOr<E2eRun> RunOne(const E2eArgs& args, const std::string& scene, int seed) {
  E2eRun run;
  run.scene = scene;
  run.seed = seed;
  const fs::path dir = fs::path(args.out) / (scene + "_seed" + std::to_string(seed));
  app::SynthOptions synth;
  synth.scene = scene;
  synth.seed = seed;
  synth.frames = args.frames;
  app::SynthSummary summary;
  const Stopwatch synth_watch;
  if (!args.reuse || !app::SynthFolderMatches(dir, synth)) {
    LINELOC_RETURN_IF_ERROR(app::WriteSynthSequence(dir, synth, &summary));
    run.synth_s = synth_watch.ElapsedMs() / 1e3;
  }
  // Everything below reads the files, as the command-line chain would.
  core::PointCloud cloud;
  LINELOC_RETURN_IF_ERROR(core::ReadPointCloud(dir / "scan.ply", &cloud));
  LINELOC_RETURN_IF_ERROR(core::ReadViewpoints(dir / "scan_viewpoints.txt", &cloud.viewpoints));
  core::LineMap extracted, truth;
  core::LineExtractionSummary extraction;
  const Stopwatch extract_watch;
  LINELOC_RETURN_IF_ERROR(
      core::ExtractLines(cloud, core::LineExtractionOptions(), &extracted, &extraction));
  run.extract_s = extract_watch.ElapsedMs() / 1e3;
  LINELOC_RETURN_IF_ERROR(core::WriteLineMap(dir / "extracted_lines.txt", extracted));
  LINELOC_RETURN_IF_ERROR(core::ReadLineMap(dir / "true_lines.txt", &truth));
  run.accuracy = core::EvaluateLineMap(extracted, truth, 0.05, 2.0);
  core::LineMap scanned;
  LINELOC_RETURN_IF_ERROR(core::ReadLineMap(dir / "scanned_lines.txt", &scanned));
  run.scanned_recall = core::EvaluateLineMap(extracted, scanned, 0.05, 2.0).recall;
  run.scanned_lines = static_cast<int>(scanned.size());
  run.map_lines = static_cast<int>(extracted.size());
  run.true_lines = static_cast<int>(truth.size());
  core::Dataset dataset;
  LINELOC_RETURN_IF_ERROR(core::LoadDataset(dir, &dataset));
  if (!dataset.groundtruth) return core::Status::Internal(dir.string() + ": no ground truth");
  core::Trajectory prior;
  LINELOC_RETURN_IF_ERROR(core::ReadTumTrajectory(dir / "prior.tum", &prior));
  run.frames = static_cast<int>(dataset.frames.size());
  run.path_m = dataset.groundtruth->PathLength();
  std::vector<std::vector<core::Segment2d>> lines;
  LINELOC_RETURN_IF_ERROR(DetectAll(dataset, args.detector, &lines, &run));
  LINELOC_RETURN_IF_ERROR(Track(dataset, extracted, lines, prior, &run.extracted));
  LINELOC_RETURN_IF_ERROR(Track(dataset, truth, lines, prior, &run.truth));
  core::EvaluationOptions eval;
  eval.max_time_diff_s = 1e-3;
  eval.rpe_lengths_m = {};
  const auto prior_eval = core::EvaluateTrajectory(prior, *dataset.groundtruth, eval);
  LINELOC_RETURN_IF_ERROR(prior_eval.status());
  run.prior_ate_m = prior_eval->ate_translation_m.rmse;
  return run;
}

nlohmann::json TrackJson(const TrackRun& t) {
  return {{"ate_m", t.ate_m},
          {"ate_max_m", t.ate_max_m},
          {"rot_rmse_deg", t.rot_rmse_deg},
          {"fallback_rate", t.fallback_rate},
          {"track_ms_median", Percentile(t.track_ms, 50)},
          {"track_ms_p99", Percentile(t.track_ms, 99)}};
}

// Frames per second of detection + tracking (extracted map), one thread, medians per frame.
double PipelineHz(const E2eRun& r) {
  const double ms = Percentile(r.detect_ms, 50) + Percentile(r.extracted.track_ms, 50);
  return ms > 0 ? 1e3 / ms : 0.0;
}

bool Pass(const E2eRun& r) {
  return r.extracted.ate_m <= 0.03 && r.extracted.ate_m * 5 <= r.prior_ate_m &&
         r.scanned_recall >= 0.9 && r.accuracy.precision >= 0.9;
}

nlohmann::json RunJson(const E2eRun& r) {
  return {{"scene", r.scene},
          {"seed", r.seed},
          {"frames", r.frames},
          {"duration_s", r.frames / app::SynthOptions().rate_hz},
          {"path_length_m", r.path_m},
          {"synth_s", r.synth_s},  // 0: reused (--reuse)
          {"extract_s", r.extract_s},
          {"map_lines", r.map_lines},
          {"true_lines", r.true_lines},
          {"extraction_recall", r.accuracy.recall},
          {"extraction_recall_scanned", r.scanned_recall},
          {"scanned_lines", r.scanned_lines},
          {"extraction_precision", r.accuracy.precision},
          {"prior_ate_m", r.prior_ate_m},
          {"tracked_extracted_map", TrackJson(r.extracted)},
          {"tracked_true_edges", TrackJson(r.truth)},
          {"mean_detected_lines", r.mean_lines},
          {"detect_ms_median", Percentile(r.detect_ms, 50)},
          {"detect_ms_p99", Percentile(r.detect_ms, 99)},
          {"pipeline_hz", PipelineHz(r)},
          {"pass", Pass(r)}};
}

void PrintRun(const E2eRun& r) {
  std::printf("%-8s %4d %6.3f %9.3f %9.3f %7.2f %7.2f %7.2f %6.2f %6.2f %6.2f %6.1f %4s\n",
              r.scene.c_str(), r.seed, r.prior_ate_m, r.extracted.ate_m, r.truth.ate_m,
              r.accuracy.recall, r.scanned_recall, r.accuracy.precision,
              Percentile(r.detect_ms, 50), Percentile(r.extracted.track_ms, 50),
              Percentile(r.extracted.track_ms, 99), PipelineHz(r), Pass(r) ? "yes" : "no");
}

int RunE2e(int argc, char** argv) {
  E2eArgs args;
  CLI::App app{"end to end on rendered synthetic sequences (docs/synth.md)", "lineloc-bench e2e"};
  app.add_option("--scenes", args.scenes, "office, room, corridor")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--seeds", args.seeds, "seeds per scene")->delimiter(',')->capture_default_str();
  app.add_option("--frames", args.frames, "frames per sequence")->capture_default_str();
  app.add_option("--detector", args.detector, "2D line detector")->capture_default_str();
  app.add_option("--out", args.out, "folder for the sequences")->capture_default_str();
  app.add_flag("--reuse", args.reuse,
               "keep a sequence already in --out rendered with the same options (its synth.yaml)");
  app.add_option("--json", args.json, "write the results here");
  CLI11_PARSE(app, argc, argv);
  const Stopwatch total;
  nlohmann::json runs = nlohmann::json::array();
  int failures = 0;
  std::printf("%-8s %4s %6s %9s %9s %7s %7s %7s %6s %6s %6s %6s %4s\n", "scene", "seed", "prior",
              "ate_map", "ate_true", "recall", "rec_scn", "precis", "det_ms", "trk_ms", "trk_99",
              "hz", "pass");
  for (const std::string& scene : args.scenes) {
    for (int seed : args.seeds) {
      const core::StatusOr<E2eRun> run = RunOne(args, scene, seed);
      if (!run.ok()) {
        std::fprintf(stderr, "lineloc-bench e2e: error: %s\n", run.status().message().c_str());
        return 2;
      }
      PrintRun(*run);
      failures += !Pass(*run);
      runs.push_back(RunJson(*run));
    }
  }
  std::printf("total %.1f s; machine shared with other jobs (timings are indicative)\n",
              total.ElapsedMs() / 1e3);
  if (!args.json.empty() &&
      !WriteJson(args.json,
                 {{"runs", runs}, {"total_s", total.ElapsedMs() / 1e3}, {"failures", failures}})) {
    return 2;
  }
  return 0;
}

const bool kRegistered = RegisterBench(
    {"e2e", "synth -> extract -> detect -> track on rendered scenes (docs/synth.md)", &RunE2e});

}  // namespace
}  // namespace lineloc::bench
