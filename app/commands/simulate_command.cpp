// `lineloc simulate`: a tracking problem from a real line map and a real ground truth
// (protocol A, bench/README.md): per-frame 2D lines, VIO prior, ground truth in the map frame.
#include "lineloc/app/command.h"
#include "lineloc/app/option_flags.h"
#include "lineloc/core/io.h"
#include "lineloc/core/simulation/simulation.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

namespace lineloc::app {
namespace {

struct SimulateArgs {
  core::SimulationSources sources;
  std::string out;
  core::SimulationOptions options;
};

core::Status ReadInputs(const SimulateArgs& args, core::LineMap* map,
                        core::CameraCalibration* calibration, core::Trajectory* groundtruth,
                        core::Rigid3d* map_from_gt_world) {
  LINELOC_RETURN_IF_ERROR(core::ReadLineMap(args.sources.map, map));
  LINELOC_RETURN_IF_ERROR(core::ReadCameraCalibration(args.sources.camera, calibration));
  if (!calibration->has_image_size) {
    return core::Status::InvalidArgument(args.sources.camera +
                                         ": gives no image size; expected a Kalibr camera file "
                                         "with `resolution` (e.g. EuRoC cam0 sensor.yaml)");
  }
  LINELOC_RETURN_IF_ERROR(core::ReadTrajectory(args.sources.groundtruth, groundtruth));
  *map_from_gt_world = core::Rigid3d();
  if (!args.sources.bias.empty()) {
    core::CameraCalibration unused;
    core::PaperSettings settings;
    LINELOC_RETURN_IF_ERROR(core::ReadPaperSensorYaml(args.sources.bias, &unused, &settings));
    *map_from_gt_world = settings.map_from_gt_world;
  }
  return core::Status::Ok();
}

int RunSimulate(const SimulateArgs& args) {
  std::string error;
  if (!args.options.IsValid(&error)) return ReportError("lineloc simulate: " + error);
  core::LineMap map;
  core::CameraCalibration calibration;
  core::Trajectory groundtruth;
  core::Rigid3d map_from_gt_world;
  if (const core::Status s = ReadInputs(args, &map, &calibration, &groundtruth, &map_from_gt_world);
      !s.ok()) {
    return ReportError(s);
  }
  core::Simulation simulation;
  if (const core::Status s = core::Simulate(map, calibration, groundtruth, map_from_gt_world,
                                            args.options, &simulation);
      !s.ok()) {
    return ReportError(args.sources.groundtruth + ": " + s.message());
  }
  if (const core::Status s = core::WriteSimulation(args.out, simulation, args.options, args.sources,
                                                   map_from_gt_world);
      !s.ok()) {
    return ReportError(s);
  }
  const core::SimulationStatistics& st = simulation.statistics;
  std::printf("wrote %s: %d frames over %.1f s, path %.1f m (seed %d)\n", args.out.c_str(),
              st.frames, simulation.groundtruth.Duration(), st.path_length_m, args.options.seed);
  std::printf(
      "per frame: %.1f visible map lines, %.1f observed, %.1f segments (clutter %.0f %%); "
      "%d frames with < 8 true segments\n",
      st.mean_visible_lines, st.mean_observed_lines, st.mean_segments, 100.0 * st.clutter_fraction,
      st.frames_below_8_segments);
  std::printf("prior: ATE %.3f m (unaligned), final error %.3f m / %.2f deg\n", st.prior_ate_rmse_m,
              st.prior_final_error_m, st.prior_final_yaw_error_deg);
  std::printf("pnp pairs on the first keyframe: %zu\n", simulation.pnp_pairs.pairs.size());
  std::printf("note: occlusion is not modelled (lines behind walls are observed too)\n");
  return kExitOk;
}

std::function<int()> SetupSimulate(CLI::App* sub) {
  auto args = std::make_shared<SimulateArgs>();
  sub->add_option("--gt", args->sources.groundtruth,
                  "ground truth, body in world (EuRoC / OpenVINS csv or TUM)")
      ->required();
  sub->add_option("--map", args->sources.map, "line map (line_3d.txt)")->required();
  sub->add_option("--camera", args->sources.camera,
                  "camera file with image size and T_BS (Kalibr sensor.yaml)")
      ->required();
  sub->add_option("--bias", args->sources.bias,
                  "the paper's sensor.yaml: initialRotation/initialTranslation map the ground "
                  "truth into the map (default identity)");
  sub->add_option("--out", args->out, "output folder (lineloc simulated layout)")->required();
  FlagAdder flags(sub);
  args->options.VisitFields(&flags);
  return [args] { return RunSimulate(*args); };
}

const bool kRegistered = RegisterCommand(
    {"simulate", "simulated line observations and VIO prior from a real map and ground truth", 70,
     &SetupSimulate});

}  // namespace
}  // namespace lineloc::app
