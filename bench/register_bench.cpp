// `lineloc-bench register`: protocol B (bench/README.md) on the real EuRoC micro frames. For every
// frame and detector: detect, register from ground truth (the frame's optimum) and from ground
// truth perturbed by a seeded random rotation / translation of fixed size; then the 95 frames as
// a sequence (identity motion prior) from one perturbed start.
#include "lineloc/core/config.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/io.h"
#include "lineloc/core/registration/registration.h"

#include "bench.h"
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <random>

namespace lineloc::bench {
namespace {

struct RegisterArgs {
  std::string dataset, map, json;
  std::vector<std::string> detectors = {"edlines", "lsd", "fld", "edgedrawing"};
  int seed = 1;
  double rot_deg = 3.0, trans_m = 0.1;
  int frame_step = 1;
  bool coarse = true;
  bool verbose = false;
  bool hypotheses = false;  // --hypotheses: each hypothesis run to the end (costly analysis)
  bool search = true, local = true, refine = true;
  double d0_px = 25.0;
  int rounds = 4;
  int max_pairs = 40;
  std::string config;
  double huber_px = 3.0;
  std::vector<int> only;  // frame indices (after --frame-step) to run; empty: all
};

struct Frame {
  core::Rigid3d cam_from_map_gt;
  core::GrayImage image;
};

// map_from_cam_gt rotated by exactly rot_deg about a random axis (about the camera centre) and
// its centre moved by exactly trans_m in a random direction; returned as cam_from_map.
core::Rigid3d Perturbed(const core::Rigid3d& cam_from_map, double rot_deg, double trans_m,
                        std::mt19937* rng) {
  std::normal_distribution<double> normal;
  const Eigen::Vector3d axis =
      Eigen::Vector3d(normal(*rng), normal(*rng), normal(*rng)).normalized();
  const Eigen::Vector3d shift =
      Eigen::Vector3d(normal(*rng), normal(*rng), normal(*rng)).normalized() * trans_m;
  const core::Rigid3d map_from_cam = cam_from_map.Inverse();
  const core::Rigid3d perturbed(
      core::QuaternionFromAxisAngle(axis * rot_deg * core::kDegToRad) * map_from_cam.rotation,
      map_from_cam.translation + shift);
  return perturbed.Inverse();
}

struct Errors {
  std::vector<double> t_m, r_deg, opt_t_m, opt_r_deg;
  int converged = 0, success = 0, runs = 0;
  std::vector<double> ms, cpu_ms;  // wall and thread CPU time of the perturbed registrations
};

void Score(const core::Rigid3d& result, const core::Rigid3d& optimum, const core::Rigid3d& gt,
           Errors* e) {
  const core::Rigid3d r = result.Inverse(), o = optimum.Inverse(), g = gt.Inverse();
  const double t = core::TranslationDistance(r, g), rd = core::RotationDistanceDeg(r, g);
  e->t_m.push_back(t);
  e->r_deg.push_back(rd);
  e->opt_t_m.push_back(core::TranslationDistance(o, g));
  e->opt_r_deg.push_back(core::RotationDistanceDeg(o, g));
  e->converged += core::TranslationDistance(r, o) < 0.01 && core::RotationDistanceDeg(r, o) < 0.2;
  e->success += t < 0.05 && rd < 1.0;
  ++e->runs;
}

nlohmann::json Fields(const Errors& e) {
  const double n = std::max(1, e.runs);
  return {{"converged_rate", e.converged / n},
          {"success_rate", e.success / n},
          {"t_err_median_m", Percentile(e.t_m, 50)},
          {"t_err_p90_m", Percentile(e.t_m, 90)},
          {"r_err_median_deg", Percentile(e.r_deg, 50)},
          {"r_err_p90_deg", Percentile(e.r_deg, 90)},
          {"optimum_t_err_median_m", Percentile(e.opt_t_m, 50)},
          {"optimum_r_err_median_deg", Percentile(e.opt_r_deg, 50)},
          {"register_ms_p50", Percentile(e.ms, 50)},
          {"register_ms_p99", Percentile(e.ms, 99)},
          {"register_cpu_ms_p50", Percentile(e.cpu_ms, 50)},
          {"register_cpu_ms_p99", Percentile(e.cpu_ms, 99)},
          {"frames", e.runs}};
}

core::Status LoadFrames(const RegisterArgs& args, core::Dataset* dataset, core::LineMap* map,
                        std::vector<Frame>* frames) {
  LINELOC_RETURN_IF_ERROR(core::LoadDataset(args.dataset, dataset));
  LINELOC_RETURN_IF_ERROR(core::ReadLineMap(args.map, map));
  if (!dataset->groundtruth) {
    return core::Status::InvalidArgument(args.dataset + ": no ground truth to register against");
  }
  for (size_t i = 0; i < dataset->frames.size(); i += args.frame_step) {
    const core::DatasetFrame& f = dataset->frames[i];
    // data/README.md: V1_01 vicon2gt ground truth with the identity bias is body in map.
    const auto map_from_body = dataset->groundtruth->AtOrBefore(f.time_s);
    if (!map_from_body) {
      return core::Status::OutOfRange(f.image_path + ": no ground truth at its time");
    }
    Frame frame;
    frame.cam_from_map_gt = (*map_from_body * dataset->body_from_cam()).Inverse();
    LINELOC_RETURN_IF_ERROR(core::ReadGrayImage(f.image_path, &frame.image));
    frames->push_back(std::move(frame));
  }
  return core::Status::Ok();
}

struct DetectorRun {
  Errors single, sequence;
  double lines_per_frame = 0;
};

// Analysis (--verbose): every translation hypothesis of a registration, its error against the
// optimum after its sparse alignment and after the rest of the pipeline run from it, with its
// truncated cost and line support at both points. One "hyp" line each, for scripts.
core::Status PrintHypotheses(size_t frame, const core::LineMap& map, const core::Camera& camera,
                             const std::vector<core::Segment2d>& lines,
                             const core::RegistrationOptions& options, const core::Rigid3d& optimum,
                             const core::RegistrationSummary& summary) {
  core::RegistrationOptions rest = options;
  rest.chamfer.rotation_search = false;
  rest.chamfer.hypothesis_shift_m = 0.0;
  const core::Rigid3d o = optimum.Inverse();
  for (size_t k = 0; k < summary.chamfer.hypothesis_reports.size(); ++k) {
    const core::HypothesisReport& h = summary.chamfer.hypothesis_reports[k];
    core::Rigid3d full = h.cam_from_map;
    LINELOC_RETURN_IF_ERROR(core::RegisterFrame(map, camera, lines, rest, &full));
    const double full_support =
        core::ScoreLineSupport(map, camera, lines, full, options.chamfer.support_distance_px,
                               options.chamfer.support_angle_deg)
            .Fraction();
    const core::Rigid3d a = h.cam_from_map.Inverse(), f = full.Inverse();
    std::printf("hyp %zu %zu %.3f %.2f %.1f %.4f %.3f %.2f %.4f%s\n", frame, k,
                core::TranslationDistance(a, o), core::RotationDistanceDeg(a, o), h.cost, h.support,
                core::TranslationDistance(f, o), core::RotationDistanceDeg(f, o), full_support,
                static_cast<int>(k) == summary.chamfer.hypothesis_chosen ? " *" : "");
  }
  return core::Status::Ok();
}

core::Status RunDetector(const RegisterArgs& args, const core::Camera& camera,
                         const core::LineMap& map, const std::vector<Frame>& frames,
                         const std::string& detector_name, DetectorRun* run) {
  core::LinelocConfig config;
  if (!args.config.empty()) LINELOC_RETURN_IF_ERROR(config.Load(args.config));
  LINELOC_RETURN_IF_ERROR(core::ParseDetectorKind(detector_name, &config.detector.detector));
  core::RegistrationOptions options = config.registration;
  options.chamfer.enabled &= args.coarse;
  options.chamfer.rotation_search &= args.search;
  options.chamfer.local_alignment &= args.local;
  options.refinement.enabled &= args.refine;
  if (args.d0_px >= 0) options.refinement.matcher.max_distance_px = args.d0_px;
  if (args.rounds >= 0) options.refinement.rounds = args.rounds;
  if (args.max_pairs >= 0) options.refinement.matcher.max_pairs = args.max_pairs;
  if (args.huber_px >= 0) options.refinement.optimizer.huber_px = args.huber_px;
  std::unique_ptr<core::LineDetector> detector;
  LINELOC_RETURN_IF_ERROR(core::LineDetector::Create(config.detector, &camera, &detector));
  std::mt19937 rng(args.seed);
  core::Rigid3d sequence_pose;
  for (size_t i = 0; i < frames.size(); ++i) {
    const bool selected =
        args.only.empty() || std::find(args.only.begin(), args.only.end(), i) != args.only.end();
    if (!selected) {  // the same start for every frame with and without --only
      Perturbed(frames[i].cam_from_map_gt, args.rot_deg, args.trans_m, &rng);
      continue;
    }
    std::vector<core::Segment2d> lines;
    LINELOC_RETURN_IF_ERROR(detector->Detect(frames[i].image.View(), &lines));
    run->lines_per_frame += static_cast<double>(lines.size()) / frames.size();
    const core::Rigid3d& gt = frames[i].cam_from_map_gt;
    core::Rigid3d optimum = gt;
    core::RegistrationSummary summary;
    LINELOC_RETURN_IF_ERROR(core::RegisterFrame(map, camera, lines, options, &optimum, &summary));
    if (args.verbose) std::printf("frame %zu from gt: %s\n", i, summary.BriefReport().c_str());
    core::Rigid3d result = Perturbed(gt, args.rot_deg, args.trans_m, &rng);
    if (i == 0) sequence_pose = result;
    if (args.verbose) {
      // Analysis: the error against the optimum after each stage from this start.
      const core::Rigid3d start = result;
      auto err = [&](const core::Rigid3d& p) {
        const core::Rigid3d a = p.Inverse(), o = optimum.Inverse();
        std::printf(" %.3f m %.2f deg |", core::TranslationDistance(a, o),
                    core::RotationDistanceDeg(a, o));
      };
      std::printf("frame %zu stages:", i);
      err(start);
      core::RegistrationOptions staged = options;
      staged.refinement.enabled = false;
      staged.chamfer.local_alignment = false;
      core::Rigid3d p = start;
      LINELOC_RETURN_IF_ERROR(core::RegisterFrame(map, camera, lines, staged, &p));
      err(p);
      staged.chamfer.local_alignment = true;
      p = start;
      LINELOC_RETURN_IF_ERROR(core::RegisterFrame(map, camera, lines, staged, &p));
      err(p);
      std::printf("\n");
    }
    Stopwatch watch;
    ThreadCpuStopwatch cpu_watch;
    core::RegistrationSummary perturbed_summary;
    LINELOC_RETURN_IF_ERROR(
        core::RegisterFrame(map, camera, lines, options, &result, &perturbed_summary));
    run->single.cpu_ms.push_back(cpu_watch.ElapsedMs());
    run->single.ms.push_back(watch.ElapsedMs());
    if (args.verbose) {
      const core::Rigid3d a = result.Inverse(), o = optimum.Inverse();
      std::printf("frame %zu perturbed: final %.3f m %.2f deg: %s\n", i,
                  core::TranslationDistance(a, o), core::RotationDistanceDeg(a, o),
                  perturbed_summary.BriefReport().c_str());
      if (args.hypotheses) {
        LINELOC_RETURN_IF_ERROR(
            PrintHypotheses(i, map, camera, lines, options, optimum, perturbed_summary));
      }
    }
    Score(result, optimum, gt, &run->single);
    // The sequence: identity motion prior, each frame starts from the previous result.
    if (!args.only.empty()) continue;
    core::RegistrationSummary sequence_summary;
    LINELOC_RETURN_IF_ERROR(
        core::RegisterFrame(map, camera, lines, options, &sequence_pose, &sequence_summary));
    Score(sequence_pose, optimum, gt, &run->sequence);
    if (args.verbose) {
      std::printf("frame %zu sequence: %.3f m %.2f deg from ground truth: %s\n", i,
                  run->sequence.t_m.back(), run->sequence.r_deg.back(),
                  sequence_summary.BriefReport().c_str());
    }
  }
  return core::Status::Ok();
}

void PrintRow(const std::string& name, const nlohmann::json& f) {
  auto get = [&f](const char* key) { return f[key].get<double>(); };
  std::printf(
      "%-12s %6.3f %6.3f %8.4f %8.4f %8.3f %8.3f %8.4f %8.3f %7.3f %7.1f %8.0f/%8.0f %8.0f/%8.0f\n",
      name.c_str(), get("converged_rate"), get("success_rate"), get("t_err_median_m"),
      get("t_err_p90_m"), get("r_err_median_deg"), get("r_err_p90_deg"),
      get("optimum_t_err_median_m"), get("optimum_r_err_median_deg"),
      f["sequence"]["success_rate"].get<double>(), get("lines_per_frame"), get("register_ms_p50"),
      get("register_ms_p99"), get("register_cpu_ms_p50"), get("register_cpu_ms_p99"));
}

int RunRegister(int argc, char** argv) {
  CLI::App app{"protocol B: registration on the real EuRoC frames", "lineloc-bench register"};
  RegisterArgs args;
  app.add_option("--dataset", args.dataset, "EuRoC folder with ground truth")->required();
  app.add_option("--map", args.map, "line map (line_3d.txt)")->required();
  app.add_option("--seed", args.seed, "seed of the perturbations");
  app.add_option("--rot-deg", args.rot_deg, "perturbation rotation, degrees");
  app.add_option("--trans-m", args.trans_m, "perturbation translation, metres");
  app.add_option("--detectors", args.detectors, "detectors to run (default: all)")->delimiter(',');
  app.add_option("--frame-step", args.frame_step, "every n-th frame")->check(CLI::PositiveNumber);
  app.add_flag("!--no-coarse", args.coarse, "skip the chamfer alignment (the paper's scheme)");
  app.add_flag("!--no-search", args.search, "skip the rotation search");
  app.add_flag("!--no-local", args.local, "skip the chamfer Levenberg-Marquardt");
  app.add_flag("!--no-refine", args.refine, "skip the point-to-line refinement");
  app.add_option("--d0", args.d0_px, "refinement: first distance gate, px");
  app.add_option("--rounds", args.rounds, "refinement rounds");
  app.add_option("--config", args.config, "lineloc config (its detector section is used)");
  app.add_option("--max-pairs", args.max_pairs, "refinement: pairs kept per round (M0)");
  app.add_option("--huber", args.huber_px, "refinement: Huber width, px");
  app.add_option("--only", args.only, "frame indices to run (no sequence), e.g. 7,21")
      ->delimiter(',');
  app.add_flag("--verbose", args.verbose, "print each frame's registration summary");
  app.add_flag("--hypotheses", args.hypotheses,
               "with --verbose: one 'hyp' line per translation hypothesis, run to the end");
  app.add_option("--json", args.json, "write the named fields here");
  CLI11_PARSE(app, argc, argv);
  core::SetOpenCvThreads(1);
  core::Dataset dataset;
  core::LineMap map;
  std::vector<Frame> frames;
  core::Status status = LoadFrames(args, &dataset, &map, &frames);
  nlohmann::json json = {{"seed", args.seed},
                         {"rot_deg", args.rot_deg},
                         {"trans_m", args.trans_m},
                         {"frames", frames.size()},
                         {"coarse_alignment", args.coarse}};
  std::printf("%-12s %6s %6s %8s %8s %8s %8s %8s %8s %7s %7s %17s %17s\n", "detector", "conv",
              "succ", "t_med_m", "t_p90_m", "r_med", "r_p90", "opt_t_m", "opt_r", "seq_ok", "lines",
              "wall_ms_p50/p99", "cpu_ms_p50/p99");
  for (const std::string& name : args.detectors) {
    DetectorRun run;
    if (status.ok()) status = RunDetector(args, dataset.camera(), map, frames, name, &run);
    if (!status.ok()) {
      std::fprintf(stderr, "lineloc-bench: error: %s\n", status.message().c_str());
      return 2;
    }
    nlohmann::json fields = Fields(run.single);
    fields["lines_per_frame"] = run.lines_per_frame;
    fields["sequence"] = Fields(run.sequence);
    if (run.sequence.runs > 0) {
      fields["sequence"]["final_t_err_m"] = run.sequence.t_m.back();
      fields["sequence"]["final_r_err_deg"] = run.sequence.r_deg.back();
    }
    json[name] = fields;
    PrintRow(name, fields);
  }
  json["load_average_1min"] = LoadAverage();
  std::printf("load average %.2f (wall times depend on it; the CPU times far less)\n",
              json["load_average_1min"].get<double>());
  if (!args.json.empty() && !WriteJson(args.json, json)) return 1;
  return 0;
}

const bool kRegistered =
    RegisterBench({"register", "protocol B: registration from perturbed poses", &RunRegister});

}  // namespace
}  // namespace lineloc::bench
