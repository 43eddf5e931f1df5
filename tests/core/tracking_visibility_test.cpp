// Frustum clipping, on hand-made segments with known answers.
#include "lineloc/core/tracking/synthetic_scene.h"
#include "lineloc/core/tracking/visibility.h"

#include "hand_made_view.h"
#include <gtest/gtest.h>

namespace lineloc::core {
namespace {

using testing::MapOf;
using testing::Visible;

TEST(Visibility, KeptClippedAndCulled) {
  const Camera camera = MakeSyntheticCamera();
  const LineMap map = MapOf({
      {{-0.2, 0, 3}, {0.2, 0.1, 3}},  // 0: inside
      {{0, 0, 3}, {20, 0, 3}},        // 1: leaves the right border
      {{-20, 0.1, 3}, {20, 0.1, 3}},  // 2: both endpoints outside, crosses the image
      {{0, 0.01, 2}, {0, 0.01, -2}},  // 3: crosses the near plane
      {{10, 10, 3}, {12, 10, 3}},     // 4: outside
      {{0, 0, -3}, {1, 0, -3}},       // 5: behind
  });
  const std::vector<VisibleLine> lines = Visible(map);
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[0].state, VisibleLine::kKept);
  EXPECT_TRUE(lines[0].clipped_in_map.p2.isApprox(map.segments[0].p2));
  EXPECT_EQ(lines[1].state, VisibleLine::kClipped);
  EXPECT_NEAR(lines[1].projected.p2.x(), camera.width, 1e-6);
  EXPECT_EQ(lines[2].state, VisibleLine::kClipped);
  EXPECT_NEAR(std::min(lines[2].projected.p1.x(), lines[2].projected.p2.x()), 0.0, 1e-6);
  EXPECT_NEAR(std::max(lines[2].projected.p1.x(), lines[2].projected.p2.x()), camera.width, 1e-6);
  EXPECT_EQ(lines[3].state, VisibleLine::kClipped);
  EXPECT_NEAR(lines[3].clipped_in_map.p2.z(), VisibilityOptions().near_plane_m, 1e-9);
  EXPECT_EQ(lines[4].state, VisibleLine::kCulled);
  EXPECT_EQ(lines[5].state, VisibleLine::kCulled);
  const VisibilityCounts counts = CountVisibility(lines);
  EXPECT_EQ(counts.kept, 1);
  EXPECT_EQ(counts.clipped, 3);
  EXPECT_EQ(counts.culled, 2);
}

TEST(Visibility, ClippedPartProjectsInsideTheImage) {
  const Camera camera = MakeSyntheticCamera();
  const LineMap map = MakeSyntheticRoomMap(3);
  const Rigid3d map_from_body(QuaternionFromAxisAngle({0, 0, 0.7}),
                              Eigen::Vector3d(0.3, -0.2, 1.4));
  const Rigid3d cam_from_map = MakeSyntheticBodyFromCam().Inverse() * map_from_body.Inverse();
  std::vector<VisibleLine> lines;
  ComputeVisibleLines(map, camera, cam_from_map, {}, &lines);
  int clipped = 0;
  for (const VisibleLine& line : lines) {
    if (line.state == VisibleLine::kCulled) continue;
    clipped += line.state == VisibleLine::kClipped;
    for (const Eigen::Vector3d& p : {line.clipped_in_map.p1, line.clipped_in_map.p2}) {
      const Eigen::Vector3d p_in_cam = cam_from_map * p;
      EXPECT_GT(p_in_cam.z(), 0.0999);
      EXPECT_TRUE(camera.InImage(camera.UndistortedPixelFromCam(p_in_cam), 1e-6));
    }
  }
  EXPECT_GT(clipped, 3);
}

// A vertical line through the image (top and bottom borders, which KeptClippedAndCulled never
// crosses) and a horizontal one, clipped exactly at the borders, then at the margin outside them.
TEST(Visibility, ClipsAtTheTopAndBottomBordersAndAtTheMargin) {
  const Camera camera = MakeSyntheticCamera();
  const LineMap map = MapOf({
      {{0.1, -20, 3}, {0.1, 20, 3}},  // 0: crosses the top and the bottom border
      {{-20, 0.2, 3}, {20, 0.2, 3}},  // 1: crosses the left and the right border
  });
  for (const double margin : {0.0, 25.0}) {
    VisibilityOptions options;
    options.image_margin_px = margin;
    const std::vector<VisibleLine> lines = Visible(map, options);
    ASSERT_EQ(lines.size(), 2u);
    for (const VisibleLine& line : lines) EXPECT_EQ(line.state, VisibleLine::kClipped);
    const Segment2d& v = lines[0].projected;
    EXPECT_NEAR(std::min(v.p1.y(), v.p2.y()), -margin, 1e-6) << margin;
    EXPECT_NEAR(std::max(v.p1.y(), v.p2.y()), camera.height + margin, 1e-6) << margin;
    EXPECT_NEAR(v.p1.x(), camera.cx + camera.fx * 0.1 / 3, 1e-6);  // u is unchanged
    EXPECT_NEAR(v.p2.x(), v.p1.x(), 1e-6);
    const Segment2d& h = lines[1].projected;
    EXPECT_NEAR(std::min(h.p1.x(), h.p2.x()), -margin, 1e-6) << margin;
    EXPECT_NEAR(std::max(h.p1.x(), h.p2.x()), camera.width + margin, 1e-6) << margin;
  }
}

TEST(Visibility, FixedStepClippingIsTheOriginalRule) {
  VisibilityOptions options;
  options.fixed_step_clipping = true;
  const LineMap map = MapOf({
      {{-0.2, 0, 3}, {0.2, 0.1, 3}},  // inside: kept
      {{0, 0, 3}, {20, 0, 3}},        // one endpoint in: stepped towards the other
      {{-20, 0.1, 3}, {20, 0.1, 3}},  // both out: dropped although it crosses the image
  });
  const std::vector<VisibleLine> lines = Visible(map, options);
  EXPECT_EQ(lines[0].state, VisibleLine::kKept);
  EXPECT_EQ(lines[1].state, VisibleLine::kClipped);
  // The right border is at x = (752 - 367.2) / 458.7 * 3 = 2.52 m: steps of 2 m reach 2.0.
  EXPECT_NEAR(lines[1].clipped_in_map.p2.x(), 2.0, 1e-9);
  EXPECT_EQ(lines[2].state, VisibleLine::kCulled);
}

TEST(Visibility, OptionsValidate) {
  VisibilityOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.near_plane_m = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("near_plane_m"), std::string::npos);
}

}  // namespace
}  // namespace lineloc::core
