// `lineloc pnp`: the initial pose from labelled 2D-3D point pairs (EPnP + refinement).
#include "lineloc/app/command.h"
#include "lineloc/core/config.h"
#include "lineloc/core/io.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/projection.h"
#include "lineloc/core/sensor_yaml.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>

namespace lineloc::app {
namespace {

struct PnpArgs {
  std::string pairs, camera, map, out, config;
  double time_s = 0.0;
  std::optional<double> max_rms_px;  // --max-rms over pnp.max_rms_px
  bool no_refine = false;            // --no-refine over pnp.refine
  core::PnpOptions options;          // the config's section pnp with the flags on top
};

// --config's section pnp, then --max-rms / --no-refine on top.
core::Status LoadPnpOptions(PnpArgs* args) {
  core::LinelocConfig config;
  if (!args->config.empty()) LINELOC_RETURN_IF_ERROR(config.Load(args->config));
  args->options = config.pnp;
  if (args->max_rms_px) args->options.max_rms_px = *args->max_rms_px;
  if (args->no_refine) args->options.refine = false;
  std::string error;
  if (!args->options.IsValid(&error)) return core::Status::InvalidArgument(error);
  return core::Status::Ok();
}

int CountLinesFullyInView(const core::LineMap& map, const core::Camera& camera,
                          const core::Rigid3d& cam_from_map) {
  int count = 0;
  for (const core::Segment3d& s : map.segments) {
    const auto p = core::ProjectSegmentClipped(camera, cam_from_map, s);
    if (p && !p->clipped && camera.InImage(p->pixels.p1) && camera.InImage(p->pixels.p2)) ++count;
  }
  return count;
}

int RunPnp(PnpArgs args) {
  core::Status status = LoadPnpOptions(&args);
  if (!status.ok()) return ReportError(status);
  core::CameraCalibration calibration;
  status = core::ReadCameraCalibration(args.camera, &calibration);
  if (!status.ok()) return ReportError(status);
  core::PointPairSet pairs;
  status = core::ReadPointPairs(args.pairs, &pairs);
  if (!status.ok()) return ReportError(status);
  core::LineMap map;
  if (!args.map.empty()) {
    status = core::ReadLineMap(args.map, &map);
    if (status.ok()) status = core::CheckPairsAgainstMap(pairs, map, args.pairs, args.options);
    if (!status.ok()) return ReportError(status);
  }
  core::Rigid3d cam_from_map;
  core::PnpSummary summary;
  status = core::SolvePnp(pairs, calibration.camera, args.options, &cam_from_map, &summary);
  if (!status.ok()) return ReportError(args.pairs + ": " + status.message());
  std::printf("%s\n", summary.BriefReport().c_str());
  for (size_t i = 0; i < summary.errors_px.size(); ++i) {
    std::printf("  pair %zu: %.2f px\n", i + 1, summary.errors_px[i]);
  }
  const core::Rigid3d map_from_cam = cam_from_map.Inverse();
  const Eigen::Quaterniond& q = map_from_cam.rotation;
  std::printf("map_from_cam: t %.4f %.4f %.4f  q(xyzw) %.6f %.6f %.6f %.6f\n",
              map_from_cam.translation.x(), map_from_cam.translation.y(),
              map_from_cam.translation.z(), q.x(), q.y(), q.z(), q.w());
  if (!map.empty()) {
    std::printf("map lines fully in view: %d of %zu\n",
                CountLinesFullyInView(map, calibration.camera, cam_from_map), map.size());
  }
  if (!args.out.empty()) {
    // Body in map: the camera pose composed with the calibration's body_from_cam.
    core::Trajectory trajectory;
    trajectory.poses.push_back(
        {args.time_s, core::MapFromBody(cam_from_map, calibration.body_from_cam)});
    status = core::WriteTumTrajectory(args.out, trajectory);
    if (!status.ok()) return ReportError(status);
    std::printf("wrote %s (body in map)\n", args.out.c_str());
  }
  return kExitOk;
}

std::function<int()> SetupPnp(CLI::App* sub) {
  auto args = std::make_shared<PnpArgs>();
  sub->add_option("--pairs", args->pairs,
                  "2D-3D point pairs: `X Y Z u v` text (raw pixels) or lineloc pairs JSON")
      ->required();
  sub->add_option("--camera", args->camera, "camera file (Kalibr or the paper's sensor.yaml)")
      ->required();
  sub->add_option("--map", args->map,
                  "line map: checks the pairs belong to it, counts lines in view");
  sub->add_option("--out", args->out, "write the pose as a one-line TUM file (body in map)");
  sub->add_option("--time", args->time_s, "timestamp for --out, seconds");
  sub->add_option("--config", args->config, "lineloc config file (section `pnp`)");
  sub->add_option("--max-rms", args->max_rms_px,
                  "largest accepted RMS error, pixels (default: pnp.max_rms_px)");
  sub->add_flag("--no-refine", args->no_refine,
                "skip the iterative refinement after EPnP (pnp.refine: false)");
  return [args] { return RunPnp(*args); };
}

const bool kRegistered = RegisterCommand(
    {"pnp", "initial pose from labelled 2D-3D point pairs (EPnP + refinement)", 60, &SetupPnp});

}  // namespace
}  // namespace lineloc::app
