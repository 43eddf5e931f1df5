// `lineloc pnp`: the initial pose from labelled 2D-3D point and line pairs (EPnP / RANSAC or
// the multi-start solver, then the joint refinement), with inlier flags, a degeneracy warning
// and, given the frame's detected lines, a verification.
#include "lineloc/app/command.h"
#include "lineloc/core/config.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/io.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/projection.h"
#include "lineloc/core/sensor_yaml.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <optional>

namespace lineloc::app {
namespace {

struct PnpArgs {
  std::string pairs, camera, map, out, json, lines, image, config;
  double time_s = 0.0;
  std::optional<double> max_rms_px;    // --max-rms over pnp.max_rms_px
  bool no_refine = false;              // --no-refine over pnp.refine
  bool polish = false;                 // --polish: PolishPoseWithLines against the frame's lines
  core::PnpOptions options;            // the config's section pnp with the flags on top
  core::LineDetectorOptions detector;  // the config's section detector (--image)
};

// --config's section pnp, then --max-rms / --no-refine on top.
core::Status LoadPnpOptions(PnpArgs* args) {
  core::LinelocConfig config;
  if (!args->config.empty()) LINELOC_RETURN_IF_ERROR(config.Load(args->config));
  args->options = config.pnp;
  args->detector = config.detector;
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

nlohmann::json SummaryJson(const core::PnpSummary& summary, const core::Rigid3d& cam_from_map) {
  const Eigen::Quaterniond& q = cam_from_map.rotation;
  const Eigen::Vector3d& t = cam_from_map.translation;
  const Eigen::Vector3d& c = summary.camera_center_in_map;
  nlohmann::json matrix = nlohmann::json::array();
  const Eigen::Matrix4d m = cam_from_map.Matrix();
  for (int r = 0; r < 4; ++r) matrix.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return {{"rms_px", summary.rms_px_refined},
          {"rms_px_start", summary.rms_px_start},
          {"per_pair_px", summary.errors_px},
          {"inliers", summary.inliers},
          {"num_point_pairs", summary.num_point_pairs},
          {"num_line_pairs", summary.num_line_pairs},
          {"start", core::PnpStartName(summary.start)},
          {"degeneracy", core::PnpDegeneracyName(summary.degeneracy)},
          {"degeneracy_detail", summary.degeneracy_detail},
          {"termination", core::PnpTerminationName(summary.termination)},
          {"message", summary.message},
          {"cam_from_map",
           {{"rotation_xyzw", {q.x(), q.y(), q.z(), q.w()}},
            {"translation", {t.x(), t.y(), t.z()}},
            {"matrix", matrix}}},
          {"camera_center_in_map", {c.x(), c.y(), c.z()}}};
}

void PrintSummary(const core::PnpSummary& summary, const core::Rigid3d& cam_from_map) {
  std::printf("%s\n", summary.BriefReport().c_str());
  for (size_t i = 0; i < summary.errors_px.size(); ++i) {
    const bool line = static_cast<int>(i) >= summary.num_point_pairs;
    std::printf("  pair %zu (%s): %.2f px%s\n", i + 1, line ? "line" : "point",
                summary.errors_px[i], summary.inliers[i] ? "" : "  OUTLIER");
  }
  const core::Rigid3d map_from_cam = cam_from_map.Inverse();
  const Eigen::Quaterniond& q = map_from_cam.rotation;
  std::printf("map_from_cam: t %.4f %.4f %.4f  q(xyzw) %.6f %.6f %.6f %.6f\n",
              map_from_cam.translation.x(), map_from_cam.translation.y(),
              map_from_cam.translation.z(), q.x(), q.y(), q.z(), q.w());
}

nlohmann::json PoseJson(const core::Rigid3d& cam_from_map) {
  const Eigen::Quaterniond& q = cam_from_map.rotation;
  const Eigen::Vector3d& t = cam_from_map.translation;
  const Eigen::Vector3d c = cam_from_map.Inverse().translation;
  return {{"rotation_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"translation", {t.x(), t.y(), t.z()}},
          {"camera_center_in_map", {c.x(), c.y(), c.z()}}};
}

nlohmann::json VerificationJson(const core::PoseVerification& v) {
  return {{"verified", v.verified},
          {"visible_lines", v.visible_lines},
          {"supported_lines", v.supported_lines},
          {"supported_ratio", v.supported_ratio},
          {"rms_px", v.rms_px}};
}

// The polish's before (the pairs' own pose, as at the top level) and after, and its verdict.
nlohmann::json PolishJson(const core::PnpPolish& polish) {
  nlohmann::json lines = nlohmann::json::array();
  for (const core::PolishedLine& l : polish.lines) {
    lines.push_back({{"map_id", l.map_id},
                     {"line2d_index", l.line2d_index},
                     {"before_px", l.before_px},
                     {"after_px", l.after_px}});
  }
  return {
      {"attempted", polish.attempted},
      {"accepted", polish.accepted},
      {"message", polish.message},
      {"rounds", polish.rounds},
      {"matches", polish.matches},
      {"lines_rms_px",
       {{"before", polish.lines_rms_px_before}, {"after", polish.lines_rms_px_after}}},
      {"pairs_rms_px",
       {{"before", polish.pairs_rms_px_before}, {"after", polish.pairs_rms_px_after}}},
      {"per_pair_px_after", polish.pair_errors_px},
      {"verification",
       {{"before", VerificationJson(polish.before)}, {"after", VerificationJson(polish.after)}}},
      {"rotation_deg", polish.rotation_deg},
      {"translation_m", polish.translation_m},
      {"cam_from_map_after", PoseJson(polish.cam_from_map)},
      {"lines", lines}};
}

// The frame's detected lines (undistorted px): --lines, or detected on --image with the config's
// detector; nullopt when neither is given.
core::Status FrameLines(const PnpArgs& args, const core::Camera& camera,
                        std::optional<std::vector<core::Segment2d>>* lines) {
  lines->reset();
  if (!args.lines.empty() && !args.image.empty()) {
    return core::Status::InvalidArgument("give --lines or --image, not both");
  }
  std::vector<core::Segment2d> found;
  if (!args.lines.empty()) {
    LINELOC_RETURN_IF_ERROR(core::ReadLines2d(args.lines, &found));
  } else if (!args.image.empty()) {
    core::GrayImage image;
    LINELOC_RETURN_IF_ERROR(core::ReadGrayImage(args.image, &image));
    if (image.width != camera.width || image.height != camera.height) {
      return core::Status::InvalidArgument(
          args.image + ": the image is " + std::to_string(image.width) + "x" +
          std::to_string(image.height) + ", expected the camera's " + std::to_string(camera.width) +
          "x" + std::to_string(camera.height));
    }
    std::unique_ptr<core::LineDetector> detector;
    LINELOC_RETURN_IF_ERROR(core::LineDetector::Create(args.detector, &camera, &detector));
    LINELOC_RETURN_IF_ERROR(detector->Detect(image.View(), &found));
    std::printf("%zu lines detected on %s (%s)\n", found.size(), args.image.c_str(),
                core::DetectorName(args.detector.detector));
  } else {
    return core::Status::Ok();
  }
  *lines = std::move(found);
  return core::Status::Ok();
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
  PrintSummary(summary, cam_from_map);
  nlohmann::json json = SummaryJson(summary, cam_from_map);
  if (!map.empty()) {
    const int in_view = CountLinesFullyInView(map, calibration.camera, cam_from_map);
    std::printf("map lines fully in view: %d of %zu\n", in_view, map.size());
    json["map_lines_in_view"] = in_view;
  }
  std::optional<std::vector<core::Segment2d>> lines;
  status = FrameLines(args, calibration.camera, &lines);
  if (!status.ok()) return ReportError(status);
  if (lines && map.empty()) {
    return ReportError("--lines / --image need --map (the lines verify the map's pose)");
  }
  if (args.polish && !lines) return ReportError("--polish needs the frame's --lines or --image");
  if (lines) {
    const core::PoseVerification v =
        core::VerifyPoseWithLines(map, calibration.camera, *lines, cam_from_map, args.options);
    std::printf("%s\n", v.BriefReport().c_str());
    json["verification"] = VerificationJson(v);
  }
  if (args.polish) {
    core::PnpOptions options = args.options;
    options.polish = true;
    const core::PnpPolish polish = core::PolishPoseWithLines(
        pairs, summary, map, calibration.camera, *lines, cam_from_map, options);
    std::printf("%s\n", polish.BriefReport().c_str());
    json["polish"] = PolishJson(polish);
    if (polish.accepted) cam_from_map = polish.cam_from_map;  // what --out writes
  }
  if (!args.json.empty()) {
    status = core::WriteFileAtomic(args.json, json.dump(2) + "\n");
    if (!status.ok()) return ReportError(status);
    std::printf("wrote %s\n", args.json.c_str());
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
                  "2D-3D pairs: `X Y Z u v` text (raw pixels) or lineloc pairs JSON (point "
                  "and line pairs)")
      ->required();
  sub->add_option("--camera", args->camera, "camera file (Kalibr or the paper's sensor.yaml)")
      ->required();
  sub->add_option("--map", args->map,
                  "line map: checks the pairs belong to it, counts lines in view");
  sub->add_option("--json", args->json,
                  "write rms_px, per_pair_px, inliers, cam_from_map, camera_center_in_map");
  sub->add_option("--lines", args->lines,
                  "the frame's detected 2D lines (undistorted px): verify the pose with --map");
  sub->add_option("--image", args->image,
                  "the frame's raw image: its lines are detected (config section detector) and "
                  "verify the pose like --lines");
  sub->add_flag("--polish", args->polish,
                "polish the pose against the frame's lines (--lines or --image; as the GUI's "
                "labelling): before / after in --json, --out writes the polished pose when "
                "accepted");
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
    {"pnp", "initial pose from labelled 2D-3D point and line pairs (EPnP/RANSAC + refinement)", 60,
     &SetupPnp});

}  // namespace
}  // namespace lineloc::app
