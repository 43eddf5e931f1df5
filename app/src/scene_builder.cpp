#include "lineloc/app/scene_builder.h"

#include "lineloc/core/projection.h"

#include <algorithm>
#include <cmath>

namespace lineloc::app {

render::Intrinsics RenderIntrinsics(const core::Camera& camera) {
  render::Intrinsics k;
  k.fx = camera.fx;
  k.fy = camera.fy;
  k.cx = camera.cx;
  k.cy = camera.cy;
  k.width = camera.width;
  k.height = camera.height;
  return k;
}

Eigen::Isometry3d ToIsometry(const core::Rigid3d& target_from_source) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = target_from_source.RotationMatrix();
  out.translation() = target_from_source.translation;
  return out;
}

render::Segments3d MapLinesDrawList(const core::LineMap& map, render::Rgba color, float width_px) {
  render::Segments3d set;
  set.endpoints.reserve(2 * map.size());
  for (const core::Segment3d& segment : map.segments) {
    set.endpoints.push_back(segment.p1.cast<float>());
    set.endpoints.push_back(segment.p2.cast<float>());
  }
  set.color = color;
  set.width_px = width_px;
  set.pick = render::PickKind::kMapLine;
  return set;
}

render::Segments3d MapLinesDrawList(const core::LineMap& map, float width_px) {
  render::Segments3d set = MapLinesDrawList(map, render::Rgba{}, width_px);
  set.colors.reserve(map.size());
  for (const core::Segment3d& segment : map.segments) {
    const Eigen::Vector3d d = segment.Direction().cwiseAbs();
    auto channel = [](double c) { return static_cast<std::uint8_t>(std::lround(90 + 165 * c)); };
    set.colors.push_back({channel(d.x()), channel(d.y()), channel(d.z()), 255});
  }
  return set;
}

render::Polyline TrajectoryDrawList(const core::Trajectory& trajectory, render::Rgba color,
                                    const std::vector<float>& scalars) {
  render::Polyline line;
  line.points.reserve(trajectory.size());
  for (const core::StampedPose& pose : trajectory.poses) {
    line.points.push_back(pose.pose.translation.cast<float>());
  }
  line.scalars = scalars;
  line.color = color;
  line.width_px = 3.0f;
  return line;
}

render::Frustum FrustumDrawList(const core::Camera& camera, const core::Rigid3d& map_from_cam,
                                render::Rgba color, float depth_m) {
  render::Frustum frustum;
  frustum.world_from_cam = ToIsometry(map_from_cam);
  frustum.intrinsics = RenderIntrinsics(camera);
  frustum.depth_m = depth_m;
  frustum.color = color;
  frustum.width_px = 2.0f;
  return frustum;
}

render::ViewCamera ThroughTheLens(const core::Camera& camera, const core::Rigid3d& cam_from_map) {
  return render::ThroughTheLensView(RenderIntrinsics(camera), ToIsometry(cam_from_map));
}

render::Image UndistortImage(const render::Image& raw, const core::Camera& camera) {
  render::Image out{raw.width, raw.height, raw.channels, {}};
  out.pixels.assign(raw.pixels.size(), 0);
  const int c = raw.channels;
  for (int v = 0; v < raw.height; ++v) {
    for (int u = 0; u < raw.width; ++u) {
      const Eigen::Vector2d source = camera.DistortPixel(Eigen::Vector2d(u, v));
      const int x0 = static_cast<int>(std::floor(source.x()));
      const int y0 = static_cast<int>(std::floor(source.y()));
      if (x0 < 0 || y0 < 0 || x0 + 1 >= raw.width || y0 + 1 >= raw.height) continue;
      const double fx = source.x() - x0, fy = source.y() - y0;
      std::uint8_t* dst = out.pixels.data() + (static_cast<size_t>(v) * raw.width + u) * c;
      for (int k = 0; k < c; ++k) {
        const double top = (1 - fx) * raw.At(x0, y0)[k] + fx * raw.At(x0 + 1, y0)[k];
        const double bottom = (1 - fx) * raw.At(x0, y0 + 1)[k] + fx * raw.At(x0 + 1, y0 + 1)[k];
        dst[k] = static_cast<std::uint8_t>(std::lround((1 - fy) * top + fy * bottom));
      }
    }
  }
  return out;
}

namespace {
core::Status CheckAndUndistort(const render::Image& raw, const std::string& name,
                               const core::Camera& camera, render::Image* image) {
  if (raw.width != camera.width || raw.height != camera.height) {
    return core::Status::InvalidArgument(
        name + ": image is " + std::to_string(raw.width) + "x" + std::to_string(raw.height) +
        " but the camera calibration expects " + std::to_string(camera.width) + "x" +
        std::to_string(camera.height));
  }
  *image = camera.distortion == core::DistortionModel::kNone ? raw : UndistortImage(raw, camera);
  return core::Status::Ok();
}
}  // namespace

core::Status LoadUndistortedImage(const std::filesystem::path& path, const core::Camera& camera,
                                  render::Image* image) {
  render::Image raw;
  std::string error;
  if (!render::ReadImageFile(path, &raw, &error)) return core::Status::NotFound(error);
  return CheckAndUndistort(raw, path.string(), camera, image);
}

core::Status UndistortedImage(const core::GrayImage& grey, const std::string& name,
                              const core::Camera& camera, render::Image* image) {
  render::Image raw;
  raw.width = grey.width;
  raw.height = grey.height;
  raw.channels = 1;
  raw.pixels = grey.pixels;
  return CheckAndUndistort(raw, name, camera, image);
}

render::Rgba TrajectoryColor(int n) {
  static constexpr render::Rgba kColors[] = {
      {255, 140, 40, 255}, {60, 200, 255, 255}, {240, 80, 200, 255}, {140, 240, 90, 255}};
  return kColors[n % 4];
}

MapScene BuildMapScene(const core::LineMap& map,
                       const std::vector<core::Trajectory>& trajectories) {
  MapScene out;
  Eigen::AlignedBox3d bounds = map.empty() ? Eigen::AlignedBox3d() : map.Bounds();
  for (size_t i = 0; i < trajectories.size(); ++i) {
    out.scene.polylines.push_back(
        TrajectoryDrawList(trajectories[i], TrajectoryColor(static_cast<int>(i))));
    for (const core::StampedPose& pose : trajectories[i].poses)
      bounds.extend(pose.pose.translation);
  }
  if (bounds.isEmpty())
    bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1));
  out.scene.segments.push_back(MapLinesDrawList(map));
  const double extent = std::max(bounds.sizes().head<2>().maxCoeff(), 1.0);
  out.scene.grid.spacing_m = extent > 40 ? 5.0f : 1.0f;
  out.scene.grid.half_count =
      static_cast<int>(std::ceil(0.5 * extent / out.scene.grid.spacing_m)) + 2;
  out.scene.grid.z_m = static_cast<float>(std::min(bounds.min().z(), 0.0));
  out.orbit.Frame(bounds.min(), bounds.max());
  out.orbit.distance_m *= 0.95;
  return out;
}

bool AddProjectedSegment(const core::Camera& camera, const core::Rigid3d& cam_from_map,
                         const core::Segment3d& segment_in_map, render::Rgba color,
                         std::uint32_t pick_index, render::Overlay2d* overlay) {
  const auto projected = core::ProjectSegmentClipped(camera, cam_from_map, segment_in_map);
  if (!projected) return false;
  overlay->segments.push_back(
      {projected->pixels.p1.cast<float>(), projected->pixels.p2.cast<float>(), color, pick_index});
  return true;
}

render::Scene BuildImageScene(const core::LineMap& map, const core::Camera& camera,
                              const core::Rigid3d& cam_from_map, const render::Image& undistorted,
                              const std::string& caption) {
  render::Scene scene;
  scene.grid.visible = false;
  scene.image = undistorted;
  scene.overlay.width = camera.width;
  scene.overlay.height = camera.height;
  for (size_t i = 0; i < map.segments.size(); ++i) {
    AddProjectedSegment(camera, cam_from_map, map.segments[i], {40, 255, 90, 255},
                        static_cast<std::uint32_t>(i), &scene.overlay);
  }
  render::Overlay2d::Label label;
  label.position = {6, 6};
  label.text = caption;
  label.color = {255, 230, 60, 255};
  label.scale = std::max(1.0f, undistorted.width / 500.0f);
  label.background = {0, 0, 0, 255};
  scene.overlay.labels.push_back(label);
  return scene;
}

}  // namespace lineloc::app
