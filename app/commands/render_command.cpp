// `lineloc render`: headless screenshots through OSMesa (no display needed) of the map view
// (orbit, top-down or follow) or the image view (the undistorted camera image with the map
// lines drawn through the lens of the frame's pose).
#include "lineloc/app/command.h"
#include "lineloc/app/png_output.h"
#include "lineloc/app/scene_builder.h"
#include "lineloc/core/config.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/io.h"
#include "lineloc/core/limits.h"
#include "lineloc/core/projection.h"
#include "lineloc/render/context.h"
#include "lineloc/render/renderer.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace lineloc::app {
namespace {

struct RenderArgs {
  std::string view = "map";
  std::string map_path, dataset_path, pose_from = "gt", camera_path, size, out_path, lines2d_path;
  std::string config_path;
  std::vector<std::string> trajectory_paths;
  int frame = 0;
  double yaw_deg = -60.0, pitch_deg = 35.0, zoom = 0.0;
};

bool ParseSize(const std::string& text, int* width, int* height, std::string* error) {
  const core::Status status = core::limits::ParseImageSize(text, 16, 8192, width, height);
  if (!status.ok()) *error = "--size " + status.message();
  return status.ok();
}

// The camera's pose in the map at the frame: `gt` uses the dataset's ground truth (body in
// map at the frame time by core::GroundTruthAt, identity bias) times body_from_cam; FILE is a
// trajectory of the body (or, when its header says so, of the camera) in the map.
core::Status FramePose(const RenderArgs& args, const core::Dataset& dataset,
                       const core::DatasetFrame& frame, core::Rigid3d* map_from_cam) {
  core::Trajectory trajectory;
  if (args.pose_from == "gt") {
    if (!dataset.groundtruth) {
      return core::Status::NotFound(dataset.root.string() + ": the dataset has no ground truth");
    }
    trajectory = *dataset.groundtruth;
  } else {
    LINELOC_RETURN_IF_ERROR(core::ReadTrajectory(args.pose_from, &trajectory));
  }
  const std::optional<core::Rigid3d> pose = core::GroundTruthAt(trajectory, frame.time_s);
  if (!pose) {
    return core::Status::OutOfRange(
        (args.pose_from == "gt" ? dataset.root.string() : args.pose_from) +
        ": no pose within 50 ms of (or interpolable at) frame " + std::to_string(frame.index) +
        " (t = " + std::to_string(frame.time_s) + " s)");
  }
  const bool camera_poses = trajectory.source_frame == "cam" || trajectory.source_frame == "camera";
  *map_from_cam = camera_poses ? *pose : *pose * dataset.body_from_cam();
  return core::Status::Ok();
}

bool RenderToPng(const render::Scene& scene, const render::ViewCamera& view, int width, int height,
                 const std::string& out_path, std::string* error) {
  render::ContextOptions options;
  options.backend = "osmesa";
  options.width = width;
  options.height = height;
  std::unique_ptr<render::Context> context = render::CreateContext(options, error);
  if (!context) return false;
  std::unique_ptr<render::Renderer> renderer = render::Renderer::Create(width, height, error);
  if (!renderer) return false;
  renderer->SetScene(scene);
  renderer->Render(view);
  const core::Status status = WritePngAtomic(out_path, renderer->ReadColor());
  if (!status.ok()) *error = status.message();
  return status.ok();
}

int RunImageView(const RenderArgs& args, const core::LineMap& map) {
  if (args.dataset_path.empty()) return ReportError("--view image needs --dataset DIR");
  core::LinelocConfig config;
  core::Status status =
      args.config_path.empty() ? core::Status::Ok() : config.Load(args.config_path);
  core::Dataset dataset;
  if (status.ok()) status = core::LoadDataset(args.dataset_path, &dataset, config.dataset);
  if (!status.ok()) return ReportError(status);
  if (args.frame < 0 || args.frame >= static_cast<int>(dataset.frames.size())) {
    return ReportError(args.dataset_path + ": --frame " + std::to_string(args.frame) +
                       " is outside 0.." + std::to_string(dataset.frames.size() - 1));
  }
  const core::DatasetFrame& frame = dataset.frames[args.frame];
  if (frame.image_path.empty())
    return ReportError(args.dataset_path + ": the frames have no images");
  core::Rigid3d map_from_cam;
  if (status = FramePose(args, dataset, frame, &map_from_cam); !status.ok()) {
    return ReportError(status);
  }
  render::Image image;
  if (status = LoadUndistortedImage(frame.image_path, dataset.camera(), &image); !status.ok()) {
    return ReportError(status);
  }
  int width = image.width, height = image.height;
  std::string error;
  if (!args.size.empty() && !ParseSize(args.size, &width, &height, &error))
    return ReportError(error);
  const std::string caption = std::filesystem::path(frame.image_path).filename().string() +
                              "  frame " + std::to_string(args.frame) + "  pose " + args.pose_from +
                              "  " + std::to_string(map.size()) + " map lines";
  const core::Rigid3d cam_from_map = map_from_cam.Inverse();
  render::Scene scene = BuildImageScene(map, dataset.camera(), cam_from_map, image, caption);
  // 2D lines (undistorted pixels): --lines2d, else the frame's own lines file if it has one.
  const std::filesystem::path lines2d = !args.lines2d_path.empty()
                                            ? std::filesystem::path(args.lines2d_path)
                                            : std::filesystem::path(frame.lines_path);
  if (!lines2d.empty()) {
    std::vector<core::Segment2d> segments;
    if (status = core::ReadLines2d(lines2d, &segments); !status.ok()) {
      return ReportError(status);
    }
    for (size_t i = 0; i < segments.size(); ++i) {
      scene.overlay.segments.push_back({segments[i].p1.cast<float>(),
                                        segments[i].p2.cast<float>(),
                                        {255, 60, 220, 255},
                                        static_cast<std::uint32_t>(i)});
    }
  }
  if (!RenderToPng(scene, render::ViewCamera(), width, height, args.out_path, &error)) {
    return ReportError(error);
  }
  std::printf("wrote %s (%dx%d, image view of frame %d)\n", args.out_path.c_str(), width, height,
              args.frame);
  return kExitOk;
}

int RunMapView(const RenderArgs& args, const core::LineMap& map) {
  std::vector<core::Trajectory> trajectories(args.trajectory_paths.size());
  for (size_t i = 0; i < trajectories.size(); ++i) {
    const core::Status status = core::ReadTrajectory(args.trajectory_paths[i], &trajectories[i]);
    if (!status.ok()) return ReportError(status);
  }
  int width = 1280, height = 720;
  std::string error;
  if (!args.size.empty() && !ParseSize(args.size, &width, &height, &error))
    return ReportError(error);
  MapScene map_scene = BuildMapScene(map, trajectories);
  core::CameraCalibration calibration;
  const bool has_camera = !args.camera_path.empty();
  if (has_camera) {
    const core::Status status = core::ReadCameraCalibration(args.camera_path, &calibration);
    if (!status.ok()) return ReportError(status);
  }
  if (has_camera && !trajectories.empty()) {
    const std::vector<core::StampedPose>& poses = trajectories.front().poses;
    for (size_t i = 0; i < poses.size(); i += std::max<size_t>(poses.size() / 8, 1)) {
      map_scene.scene.frustums.push_back(FrustumDrawList(
          calibration.camera, poses[i].pose * calibration.body_from_cam, {255, 255, 255, 255}));
    }
  }
  render::OrbitCamera& orbit = map_scene.orbit;
  orbit.yaw_deg = args.yaw_deg;
  orbit.pitch_deg = args.pitch_deg;
  orbit.Zoom(args.zoom);
  if (args.view == "top") orbit.SetTopDown();
  render::ViewCamera view = orbit.View(width, height);
  if (args.view == "follow") {
    if (trajectories.empty() || trajectories.front().empty()) {
      return ReportError("--view follow needs --trajectory FILE (it follows its pose at --frame)");
    }
    // The camera of the pose: body pose * body_from_cam with --camera, else the pose itself.
    const auto& poses = trajectories.front().poses;
    const size_t index = std::min<size_t>(std::max(args.frame, 0), poses.size() - 1);
    const core::Rigid3d map_from_cam =
        has_camera ? poses[index].pose * calibration.body_from_cam : poses[index].pose;
    view = render::FollowView(ToIsometry(map_from_cam), 2.5, 1.2, width, height);
    if (has_camera) {
      map_scene.scene.frustums.push_back(
          FrustumDrawList(calibration.camera, map_from_cam, {255, 230, 60, 255}, 0.5f));
    }
  }
  if (!RenderToPng(map_scene.scene, view, width, height, args.out_path, &error)) {
    return ReportError(error);
  }
  std::printf("wrote %s (%dx%d, %s view, %zu lines, %zu trajectories)\n", args.out_path.c_str(),
              width, height, args.view.c_str(), map.size(), trajectories.size());
  return kExitOk;
}

std::function<int()> SetupRender(CLI::App* sub) {
  auto args = std::make_shared<RenderArgs>();
  sub->add_option("--view", args->view,
                  "map (orbit), top (top-down), follow, image (through the lens)")
      ->check(CLI::IsMember({"map", "top", "follow", "image"}));
  sub->add_option("--map", args->map_path, "3D line map (line_3d.txt)")->required();
  sub->add_option("--trajectory", args->trajectory_paths, "trajectories to draw (TUM / EuRoC csv)");
  sub->add_option("--camera", args->camera_path,
                  "camera yaml (body_from_cam, K): frustums along the first trajectory; the follow "
                  "view follows that camera");
  sub->add_option("--dataset", args->dataset_path,
                  "EuRoC or simulated dataset folder (image view)");
  sub->add_option("--config", args->config_path, "lineloc config file (section `dataset`)");
  sub->add_option("--frame", args->frame, "frame index (image view) or pose index (follow view)");
  sub->add_option("--lines2d", args->lines2d_path,
                  "2D lines (x1 y1 x2 y2, undistorted pixels) drawn over the image view");
  sub->add_option(
      "--pose-from", args->pose_from,
      "gt (dataset ground truth) or a trajectory FILE of the body (or camera) in the map");
  sub->add_option("--size", args->size, "WxH pixels (map: 1280x720, image: the image's size)");
  sub->add_option("--yaw", args->yaw_deg, "orbit azimuth, degrees");
  sub->add_option("--pitch", args->pitch_deg, "orbit elevation, degrees");
  sub->add_option("--zoom", args->zoom, "wheel steps (+ closer, - farther)");
  sub->add_option("--out", args->out_path, "PNG file to write")->required();
  return [args] {
    core::LineMap map;
    const core::Status status = core::ReadLineMap(args->map_path, &map);
    if (!status.ok()) return ReportError(status);
    return args->view == "image" ? RunImageView(*args, map) : RunMapView(*args, map);
  };
}

const bool kRegistered = RegisterCommand(
    {"render", "headless screenshots (OSMesa) of the map view or a camera image with the map", 90,
     &SetupRender});

}  // namespace
}  // namespace lineloc::app
