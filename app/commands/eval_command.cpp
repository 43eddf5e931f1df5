// `lineloc eval`: ATE / RPE of an estimated trajectory against a ground truth (evo's definitions).
#include "lineloc/app/command.h"
#include "lineloc/core/evaluation/evaluation.h"
#include "lineloc/core/io.h"
#include "lineloc/core/sensor_yaml.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <sstream>

namespace lineloc::app {
namespace {

struct EvalArgs {
  std::string estimate_path, reference_path, json_path, plot_path, title;
  std::string alignment = "none";
  std::string rpe_lengths = "7,15,22,30,37";
  std::string bias_path;  // paper sensor.yaml: ground-truth world -> map
  std::string estimate_frame = "body";
  std::string camera_path;  // body_from_cam, for --est-frame cam
  bool rpe_consecutive = false;
  core::EvaluationOptions options;
};

core::Status ParseLengths(const std::string& text, std::vector<double>* lengths) {
  lengths->clear();
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(v > 0)) {
      return core::Status::InvalidArgument(
          "--rpe: '" + item + "' is not a positive length; expected e.g. 7,15,22,30,37");
    }
    lengths->push_back(v);
  }
  return core::Status::Ok();
}

// Reads both trajectories and maps them into one frame: ground truth through --bias, the
// estimate from camera to body through --est-frame cam --camera.
core::Status ReadInputs(const EvalArgs& args, core::Trajectory* estimate,
                        core::Trajectory* reference) {
  LINELOC_RETURN_IF_ERROR(core::ReadTrajectory(args.estimate_path, estimate));
  LINELOC_RETURN_IF_ERROR(core::ReadTrajectory(args.reference_path, reference));
  if (!args.bias_path.empty()) {
    core::CameraCalibration unused;
    core::PaperSettings settings;
    LINELOC_RETURN_IF_ERROR(core::ReadPaperSensorYaml(args.bias_path, &unused, &settings));
    *reference = reference->Transformed(settings.map_from_gt_world, core::Rigid3d(), "map",
                                        reference->source_frame);
  }
  if (args.estimate_frame == "cam") {
    if (args.camera_path.empty()) {
      return core::Status::InvalidArgument("--est-frame cam needs --camera FILE (body_from_cam)");
    }
    core::CameraCalibration calibration;
    LINELOC_RETURN_IF_ERROR(core::ReadCameraCalibration(args.camera_path, &calibration));
    *estimate = estimate->Transformed(core::Rigid3d(), calibration.body_from_cam.Inverse(),
                                      estimate->target_frame, "body");
  }
  return core::Status::Ok();
}

int RunEval(EvalArgs args) {
  if (!core::ParseAlignmentMode(args.alignment, &args.options.alignment)) {
    return ReportError("--align '" + args.alignment + "': expected none, se3 or sim3");
  }
  if (const core::Status s = ParseLengths(args.rpe_lengths, &args.options.rpe_lengths_m); !s.ok()) {
    return ReportError(s);
  }
  args.options.rpe_all_pairs = !args.rpe_consecutive;
  core::Trajectory estimate, reference;
  if (const core::Status s = ReadInputs(args, &estimate, &reference); !s.ok()) {
    return ReportError(s);
  }
  const core::StatusOr<core::EvaluationResult> result =
      core::EvaluateTrajectory(estimate, reference, args.options);
  if (!result.ok()) {
    return ReportError(args.estimate_path + " vs " + args.reference_path + ": " +
                       result.status().message());
  }
  std::printf("%s vs %s\n%s", args.estimate_path.c_str(), args.reference_path.c_str(),
              core::FormatEvaluationTable(*result).c_str());
  for (const std::string& w : result->warnings)
    std::fprintf(stderr, "lineloc: warning: %s\n", w.c_str());
  if (!args.json_path.empty()) {
    if (const core::Status s = core::WriteFileAtomic(args.json_path, core::EvaluationJson(*result));
        !s.ok()) {
      return ReportError(s);
    }
  }
  if (!args.plot_path.empty()) {
    const std::string title =
        args.title.empty() ? args.estimate_path + "  vs  " + args.reference_path : args.title;
    if (const core::Status s = core::WriteEvaluationPlot(args.plot_path, *result, title); !s.ok()) {
      return ReportError(s);
    }
  }
  const bool mismatch =
      result->frame_check.mismatch && args.options.alignment == core::AlignmentMode::kNone;
  return mismatch ? kExitFailure : kExitOk;
}

std::function<int()> SetupEval(CLI::App* sub) {
  auto args = std::make_shared<EvalArgs>();
  sub->add_option("--est", args->estimate_path, "estimated trajectory (TUM or EuRoC csv)")
      ->required();
  sub->add_option("--gt", args->reference_path, "ground truth (TUM or EuRoC csv)")->required();
  sub->add_option("--align", args->alignment, "none | se3 | sim3 (Umeyama on positions)")
      ->capture_default_str();
  sub->add_option("--align-first", args->options.align_first,
                  "align on the first N matched poses (the paper used 200); 0 = all")
      ->capture_default_str();
  sub->add_option("--max-time-diff", args->options.max_time_diff_s,
                  "association tolerance between stamps, seconds")
      ->capture_default_str();
  sub->add_option("--rpe", args->rpe_lengths, "RPE segment lengths, metres travelled")
      ->capture_default_str();
  sub->add_flag("--rpe-consecutive", args->rpe_consecutive,
                "RPE on consecutive segments only (evo's default) instead of every start pose");
  sub->add_option("--bias", args->bias_path,
                  "paper sensor.yaml whose initialRotation/initialTranslation map the ground "
                  "truth's world into the map frame");
  sub->add_option(
         "--est-frame", args->estimate_frame,
         "body | cam: the estimate's source frame (cam is converted to body with --camera)")
      ->check(CLI::IsMember({"body", "cam"}))
      ->capture_default_str();
  sub->add_option("--camera", args->camera_path, "camera file giving body_from_cam (T_BS)");
  sub->add_option("--json", args->json_path, "write the named results here");
  sub->add_option("--plot", args->plot_path, "write a PNG plot here");
  sub->add_option("--title", args->title, "plot title");
  return [args] { return RunEval(*args); };
}

const bool kRegistered = RegisterCommand(
    {"eval", "ATE / RPE of a trajectory against ground truth: table, JSON, plot", 30, &SetupEval});

}  // namespace
}  // namespace lineloc::app
