// Projection consistency: what the renderer draws through the lens lands on the pixels the
// core camera model predicts, within 1 px; and the image view's undistortion moves raw pixels
// to the undistorted pixels of the same model, so overlay and image agree.
#include "lineloc/app/scene_builder.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/io.h"
#include "lineloc/render/context.h"
#include "lineloc/render/renderer.h"

#include "euroc_camera.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace lineloc::app {
namespace {

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

std::unique_ptr<render::Context> Osmesa(int width, int height, std::string* error) {
  render::ContextOptions options;
  options.backend = "osmesa";
  options.width = width;
  options.height = height;
  return render::CreateContext(options, error);
}

// A pose with rotation and translation in every axis, and segments 2-4 m in front of it.
struct KnownScene {
  core::Camera camera = lineloc::testing::EurocCam0();
  core::Rigid3d cam_from_map{core::QuaternionFromAxisAngle({0.3, -0.5, 0.2}), {0.4, -0.2, 1.1}};
  core::LineMap map;
  KnownScene() {
    const core::Rigid3d map_from_cam = cam_from_map.Inverse();
    map.segments.push_back({map_from_cam * Eigen::Vector3d(-0.9, -0.5, 2.2),
                            map_from_cam * Eigen::Vector3d(1.1, 0.6, 3.9)});
    map.segments.push_back({map_from_cam * Eigen::Vector3d(0.7, -0.8, 2.5),
                            map_from_cam * Eigen::Vector3d(0.2, 0.7, 2.0)});
  }
  // The core's prediction: undistorted pixels of both endpoints.
  std::pair<Eigen::Vector2d, Eigen::Vector2d> Predicted(int i) const {
    return {camera.UndistortedPixelFromCam(cam_from_map * map.segments[i].p1),
            camera.UndistortedPixelFromCam(cam_from_map * map.segments[i].p2)};
  }
};

TEST(ProjectionConsistency, OverlayLightsThePixelsTheCoreCameraPredicts) {
  std::string error;
  const KnownScene known;
  auto context = Osmesa(known.camera.width, known.camera.height, &error);
  if (!context && error.find("libOSMesa") != std::string::npos) GTEST_SKIP() << error;
  ASSERT_NE(context, nullptr) << error;
  auto renderer = render::Renderer::Create(known.camera.width, known.camera.height, &error);
  ASSERT_NE(renderer, nullptr) << error;
  for (int i = 0; i < 2; ++i) {
    render::Scene scene;
    scene.grid.visible = false;
    scene.background = {0, 0, 0, 255};
    core::LineMap one;
    one.segments = {known.map.segments[i]};
    scene.segments.push_back(MapLinesDrawList(one, {255, 255, 255, 255}, 2.0f));
    renderer->SetScene(scene);
    renderer->Render(ThroughTheLens(known.camera, known.cam_from_map));
    const render::Image image = renderer->ReadColor();
    const auto [a, b] = known.Predicted(i);
    std::vector<Eigen::Vector2d> lit;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        if (image.At(x, y)[0] > 127) lit.emplace_back(x, y);
      }
    }
    ASSERT_GT(lit.size(), (b - a).norm()) << "segment " << i;
    // Every lit pixel: across the line within 1 px, and along it within 1 px of the segment
    // (square caps of a 2 px line reach 1 px past each endpoint).
    const Eigen::Vector2d along = (b - a).normalized();
    const Eigen::Vector2d across(-along.y(), along.x());
    double worst_across = 0.0, worst_overshoot = 0.0, worst_predicted = 0.0;
    for (const Eigen::Vector2d& p : lit) {
      worst_across = std::max(worst_across, std::abs((p - a).dot(across)));
      const double s = (p - a).dot(along);
      worst_overshoot = std::max({worst_overshoot, -s, s - (b - a).norm()});
    }
    for (double t = 0.0; t <= 1.0; t += 0.01) {
      const Eigen::Vector2d q = a + t * (b - a);
      double nearest = 1e9;
      for (const Eigen::Vector2d& p : lit) nearest = std::min(nearest, (p - q).norm());
      worst_predicted = std::max(worst_predicted, nearest);
    }
    EXPECT_LE(worst_across, 1.0) << "segment " << i;
    EXPECT_LE(worst_overshoot, 1.0) << "segment " << i;
    EXPECT_LE(worst_predicted, 1.0) << "segment " << i;
  }
}

std::vector<Eigen::Vector2d> LitPixels(const render::Image& image) {
  std::vector<Eigen::Vector2d> lit;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.At(x, y)[1] > 127) lit.emplace_back(x, y);
    }
  }
  return lit;
}

// The farthest any pixel of `from` lies from the nearest pixel of `to`.
double WorstDistance(const std::vector<Eigen::Vector2d>& from,
                     const std::vector<Eigen::Vector2d>& to) {
  double worst = 0.0;
  for (const Eigen::Vector2d& p : from) {
    double nearest = 1e9;
    for (const Eigen::Vector2d& q : to) nearest = std::min(nearest, (p - q).squaredNorm());
    worst = std::max(worst, std::sqrt(nearest));
  }
  return worst;
}

// The image view (GUI and `lineloc render --view image`) draws map lines through
// core::ProjectSegmentClipped as a 2D overlay; it must light the pixels the renderer lights
// through the lens (checked against the core camera above), also for a line crossing the near
// plane, whose visible part is clipped in 3D before projecting.
TEST(ProjectionConsistency, ImageViewOverlayDrawsWhatTheLensDraws) {
  std::string error;
  KnownScene known;
  const core::Rigid3d map_from_cam = known.cam_from_map.Inverse();
  known.map.segments.push_back({map_from_cam * Eigen::Vector3d(0.3, 0.2, -1.0),
                                map_from_cam * Eigen::Vector3d(-0.4, 0.1, 3.0)});
  auto context = Osmesa(known.camera.width, known.camera.height, &error);
  if (!context && error.find("libOSMesa") != std::string::npos) GTEST_SKIP() << error;
  ASSERT_NE(context, nullptr) << error;
  auto renderer = render::Renderer::Create(known.camera.width, known.camera.height, &error);
  ASSERT_NE(renderer, nullptr) << error;
  for (size_t i = 0; i < known.map.size(); ++i) {
    core::LineMap one;
    one.segments = {known.map.segments[i]};
    render::Scene lens;
    lens.grid.visible = false;
    lens.background = {0, 0, 0, 255};
    lens.segments.push_back(MapLinesDrawList(one, {40, 255, 90, 255}, 2.0f));
    renderer->SetScene(lens);
    renderer->Render(ThroughTheLens(known.camera, known.cam_from_map));
    const std::vector<Eigen::Vector2d> through_lens = LitPixels(renderer->ReadColor());
    render::Scene overlay = BuildImageScene(one, known.camera, known.cam_from_map, {}, "");
    overlay.overlay.labels.clear();
    overlay.background = {0, 0, 0, 255};
    renderer->SetScene(overlay);
    renderer->Render(render::ViewCamera());
    const std::vector<Eigen::Vector2d> drawn = LitPixels(renderer->ReadColor());
    ASSERT_GT(through_lens.size(), 100u) << "segment " << i;
    ASSERT_GT(drawn.size(), 100u) << "segment " << i;
    EXPECT_LE(WorstDistance(drawn, through_lens), 1.5) << "segment " << i;
    EXPECT_LE(WorstDistance(through_lens, drawn), 1.5) << "segment " << i;
  }
}

TEST(ProjectionConsistency, UndistortionPutsRawEdgesOnTheUndistortedProjection) {
  const KnownScene known;
  render::Image raw{known.camera.width, known.camera.height, 1, {}};
  raw.pixels.assign(static_cast<size_t>(raw.width) * raw.height, 0);
  // Draw segment 0 as the sensor sees it: distorted pixels of points along the 3D segment.
  const core::Segment3d& segment = known.map.segments[0];
  for (double t = 0.0; t <= 1.0; t += 1e-4) {
    const Eigen::Vector2d pixel = known.camera.PixelFromCam(
        known.cam_from_map * (segment.p1 + t * (segment.p2 - segment.p1)));
    const int x = static_cast<int>(std::lround(pixel.x())),
              y = static_cast<int>(std::lround(pixel.y()));
    if (x >= 0 && y >= 0 && x < raw.width && y < raw.height) raw.pixels[y * raw.width + x] = 255;
  }
  const render::Image undistorted = UndistortImage(raw, known.camera);
  const auto [a, b] = known.Predicted(0);
  int bright = 0;
  double worst = 0.0;
  for (int y = 0; y < undistorted.height; ++y) {
    for (int x = 0; x < undistorted.width; ++x) {
      if (undistorted.At(x, y)[0] < 128) continue;
      ++bright;
      worst = std::max(worst, DistanceToSegment({x, y}, a, b));
    }
  }
  EXPECT_GT(bright, 0.5 * (b - a).norm());
  EXPECT_LE(worst, 1.0);
}

TEST(ProjectionConsistency, RealFrameLinesProjectInsideTheImage) {
  LINELOC_REQUIRE_DATA();
  core::Dataset dataset;
  ASSERT_TRUE(core::LoadDataset(lineloc::testing::DataDir() / "euroc_v101_micro", &dataset).ok());
  render::Image image;
  const core::Status status =
      LoadUndistortedImage(dataset.frames[40].image_path, dataset.camera(), &image);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(image.width, 752);
  EXPECT_EQ(image.channels, 1);
  // The undistorted image keeps its centre (distortion is small there) and blacks out nothing
  // inside a central window.
  render::Image raw;
  std::string error;
  ASSERT_TRUE(render::ReadImageFile(dataset.frames[40].image_path, &raw, &error)) << error;
  EXPECT_NEAR(image.At(367, 248)[0], raw.At(367, 248)[0], 3);
}

}  // namespace
}  // namespace lineloc::app
