#pragma once

// Core data -> render draw lists. The map frame (z up for the EuRoC rooms) is the renderer's
// world frame. Used by `lineloc render` and the GUI.

#include "lineloc/core/camera.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/rigid3.h"
#include "lineloc/core/status.h"
#include "lineloc/core/trajectory.h"
#include "lineloc/render/scene.h"
#include "lineloc/render/view.h"

#include <Eigen/Geometry>

#include <filesystem>
#include <string>
#include <vector>

namespace lineloc::app {

// Pinhole part of a core camera (distortion dropped: the renderer works in undistorted pixels).
render::Intrinsics RenderIntrinsics(const core::Camera& camera);
Eigen::Isometry3d ToIsometry(const core::Rigid3d& target_from_source);

// The line map, each segment coloured by its direction (|dx|, |dy|, |dz| towards white), so
// vertical and horizontal edges read apart; pickable as PickKind::kMapLine with the line's id.
render::Segments3d MapLinesDrawList(const core::LineMap& map, float width_px = 2.0f);
// Map lines in one colour (e.g. through the lens over the image).
render::Segments3d MapLinesDrawList(const core::LineMap& map, render::Rgba color, float width_px);
// A trajectory's positions; coloured by `scalars` (one per pose, e.g. error in m) when given.
render::Polyline TrajectoryDrawList(const core::Trajectory& trajectory, render::Rgba color,
                                    const std::vector<float>& scalars = {});
render::Frustum FrustumDrawList(const core::Camera& camera, const core::Rigid3d& map_from_cam,
                                render::Rgba color, float depth_m = 0.4f);

// The through-the-lens view of `camera` at cam_from_map: overlays the undistorted image.
render::ViewCamera ThroughTheLens(const core::Camera& camera, const core::Rigid3d& cam_from_map);

// Raw (distorted) image -> ideal pinhole image with the same K, by bilinear sampling at
// camera.DistortPixel(u, v) for every output pixel (the core camera model, nothing else), so
// lines projected with K land on the image's edges.
render::Image UndistortImage(const render::Image& raw, const core::Camera& camera);
// Reads an image file (PNG, JPEG...) and undistorts it; the message names the file.
[[nodiscard]] core::Status LoadUndistortedImage(const std::filesystem::path& path,
                                                const core::Camera& camera, render::Image* image);
// The same for a grey image in memory (a bag's frame); `name` names it in the message.
[[nodiscard]] core::Status UndistortedImage(const core::GrayImage& grey, const std::string& name,
                                            const core::Camera& camera, render::Image* image);

// A map scene: grid sized to the map, the line map, trajectories (distinct colours), and
// optional frustums; `view` is framed on the map's bounds.
struct MapScene {
  render::Scene scene;
  render::OrbitCamera orbit;
};
MapScene BuildMapScene(const core::LineMap& map, const std::vector<core::Trajectory>& trajectories);

// One map segment into an image view's overlay (undistorted pixels): clipped at the near plane
// and projected by core::ProjectSegmentClipped, the projection the GUI's image view and
// `lineloc render --view image` share. False (nothing added) when it lies behind the camera.
bool AddProjectedSegment(const core::Camera& camera, const core::Rigid3d& cam_from_map,
                         const core::Segment3d& segment_in_map, render::Rgba color,
                         std::uint32_t pick_index, render::Overlay2d* overlay);

// The image view: the undistorted image, the map lines projected at cam_from_map (green, pick
// index = line id) and a caption. Render it with a default ViewCamera (the overlay is 2D).
render::Scene BuildImageScene(const core::LineMap& map, const core::Camera& camera,
                              const core::Rigid3d& cam_from_map, const render::Image& undistorted,
                              const std::string& caption);

// Distinct colours for the n-th trajectory of a view.
render::Rgba TrajectoryColor(int n);

}  // namespace lineloc::app
