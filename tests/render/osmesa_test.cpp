// Headless GL through OSMesa: shader compilation, depth, picking, orientation of read-back.
#include "lineloc/render/program.h"

#include "render_fixture.h"
#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace lineloc::render {
namespace {

using testing::OsmesaTest;

// A camera at the origin looking along +z of the world (world = OpenCV camera frame).
ViewCamera StraightView(int width, int height) {
  Intrinsics k;
  k.fx = k.fy = 100.0;
  k.cx = 0.5 * width - 0.5;
  k.cy = 0.5 * height - 0.5;
  k.width = width;
  k.height = height;
  return ThroughTheLensView(k, Eigen::Isometry3d::Identity());
}

Scene EmptyScene() {
  Scene scene;
  scene.grid.visible = false;
  scene.background = {0, 0, 0, 255};
  return scene;
}

Segments3d Segment(const Eigen::Vector3f& a, const Eigen::Vector3f& b, Rgba color, float width,
                   PickKind pick = PickKind::kMapLine) {
  Segments3d set;
  set.endpoints = {a, b};
  set.color = color;
  set.width_px = width;
  set.pick = pick;
  return set;
}

TEST_F(OsmesaTest, EveryProgramCompilesAndLinks) {
  const char* version = reinterpret_cast<const char*>(gl.GetString(GL_VERSION));
  ASSERT_NE(version, nullptr);
  EXPECT_GE(std::atof(version), 3.3) << version;
  for (const ProgramSpec& spec : BuiltinProgramSpecs()) {
    std::string error;
    EXPECT_NE(Program::Create(spec, &error), nullptr) << error;
  }
  EXPECT_EQ(GlErrorString("linking every program"), "");
}

TEST_F(OsmesaTest, NearerGeometryWinsTheDepthTest) {
  auto renderer = MakeRenderer();
  Scene scene = EmptyScene();
  scene.segments.push_back(Segment({-1, 0, 4}, {1, 0, 4}, {0, 0, 255, 255}, 9));  // far, blue
  scene.segments.push_back(Segment({0, -1, 2}, {0, 1, 2}, {255, 0, 0, 255}, 9));  // near, red
  PointCloud behind;
  behind.points = {{0.0f, 0.0f, 6.0f}};
  behind.color = {0, 255, 0, 255};
  behind.size_px = 15;
  scene.clouds.push_back(behind);
  renderer->SetScene(scene);
  renderer->Render(StraightView(kWidth, kHeight));
  const Image image = renderer->ReadColor();
  const std::uint8_t* centre = image.At(kWidth / 2, kHeight / 2);
  EXPECT_EQ(centre[0], 255);
  EXPECT_EQ(centre[2], 0);
  const std::uint8_t* on_blue = image.At(kWidth / 2 + 20, kHeight / 2);
  EXPECT_EQ(on_blue[2], 255);
  const std::uint8_t* green_corner = image.At(kWidth / 2 + 6, kHeight / 2 + 6);
  EXPECT_EQ(green_corner[1], 255);  // the splatted point behind shows where nothing covers it
  EXPECT_EQ(GlErrorString("render"), "");
}

TEST_F(OsmesaTest, ThickLineHasTheRequestedWidthInPixels) {
  auto renderer = MakeRenderer();
  Scene scene = EmptyScene();
  scene.segments.push_back(Segment({-1, 0, 2}, {1, 0, 2}, {255, 255, 255, 255}, 6));
  renderer->SetScene(scene);
  renderer->Render(StraightView(kWidth, kHeight));
  const Image image = renderer->ReadColor();
  int lit = 0;
  for (int y = 0; y < kHeight; ++y) lit += image.At(40, y)[0] > 128;
  EXPECT_EQ(lit, 6);
}

TEST_F(OsmesaTest, PickingNamesTheLineTheEndpointAndThePoint) {
  auto renderer = MakeRenderer();
  Scene scene = EmptyScene();
  Segments3d lines = Segment({-0.5f, -0.3f, 2}, {0.5f, -0.3f, 2}, {255, 255, 0, 255}, 5);
  lines.endpoints.push_back({-0.5f, 0.3f, 2});
  lines.endpoints.push_back({0.5f, 0.3f, 2});
  lines.pick_indices = {17, 42};
  scene.segments.push_back(lines);
  PointCloud cloud;
  cloud.points = {{0.0f, 0.0f, 2.0f}, {0.7f, 0.0f, 2.0f}};
  cloud.size_px = 3;
  scene.clouds.push_back(cloud);
  renderer->SetScene(scene);
  renderer->Render(StraightView(kWidth, kHeight));
  const Image before_picking = renderer->ReadColor();
  // Segment 1 (index 42) runs at v = cy + 100 * 0.3 / 2 = 74.5, u = 54.5 ... 104.5.
  const auto body = renderer->Pick(80, 74, 2);
  ASSERT_TRUE(body.has_value());
  EXPECT_EQ(body->kind, PickKind::kMapLine);
  EXPECT_EQ(body->index, 42u);
  EXPECT_EQ(body->part, PickPart::kBody);
  const auto start = renderer->Pick(56, 74, 2);
  ASSERT_TRUE(start.has_value());
  EXPECT_EQ(start->part, PickPart::kStart);
  const auto end = renderer->Pick(103, 44, 2);
  ASSERT_TRUE(end.has_value());
  EXPECT_EQ(end->index, 17u);
  EXPECT_EQ(end->part, PickPart::kEnd);
  const auto point = renderer->Pick(80 + 35, 60, 2);
  ASSERT_TRUE(point.has_value());
  EXPECT_EQ(point->kind, PickKind::kPoint);
  EXPECT_EQ(point->index, 1u);
  EXPECT_FALSE(renderer->Pick(5, 5, 2).has_value());
  // The ID pass draws into the id attachment only: the colour image is untouched.
  EXPECT_EQ(CompareRgb(renderer->ReadColor(), before_picking, 0).max_abs, 0);
}

TEST_F(OsmesaTest, OverlayPixelsAndReadBackRowsAreTopDown) {
  auto renderer = MakeRenderer();
  Scene scene = EmptyScene();
  scene.overlay.width = kWidth;
  scene.overlay.height = kHeight;
  Overlay2d::Point point;
  point.position = {10, 5};
  point.size_px = 3;
  point.color = {255, 0, 255, 255};
  scene.overlay.points.push_back(point);
  renderer->SetScene(scene);
  renderer->Render(StraightView(kWidth, kHeight));
  const Image image = renderer->ReadColor();
  for (int y = 4; y <= 6; ++y) {
    for (int x = 9; x <= 11; ++x) EXPECT_EQ(image.At(x, y)[0], 255) << x << "," << y;
  }
  EXPECT_EQ(image.At(12, 5)[0], 0);
  EXPECT_EQ(image.At(10, 7)[0], 0);
  const auto picked = renderer->Pick(10, 5, 0);
  ASSERT_TRUE(picked.has_value());
  EXPECT_EQ(picked->kind, PickKind::kOverlayPoint);
}

TEST_F(OsmesaTest, ANewSceneReplacesTheOldPoints) {
  auto renderer = MakeRenderer();
  Scene scene = EmptyScene();
  PointCloud cloud;
  cloud.points = {{0.0f, 0.0f, 2.0f}};
  cloud.size_px = 3;
  scene.clouds.push_back(cloud);
  renderer->SetScene(scene);
  renderer->Render(StraightView(kWidth, kHeight));
  EXPECT_EQ(renderer->ReadColor().At(80, 60)[0], 255);
  scene.clouds[0].points[0].x() = 0.4f;  // 20 px to the right
  renderer->SetScene(scene);
  renderer->Render(StraightView(kWidth, kHeight));
  const Image moved = renderer->ReadColor();
  EXPECT_EQ(moved.At(80, 60)[0], 0);
  EXPECT_EQ(moved.At(100, 60)[0], 255);
  scene.clouds.clear();
  renderer->SetScene(scene);
  renderer->Render(StraightView(kWidth, kHeight));
  EXPECT_EQ(renderer->ReadColor().At(100, 60)[0], 0);
  EXPECT_EQ(renderer->stats().points, 0u);
}

// 500k points on one ray, split over 2 splat threads: the nearest one wins its pixel.
TEST_F(OsmesaTest, TheNearestOfManyPointsOnOnePixelWins) {
  auto renderer = MakeRenderer();
  renderer->SetPointSplatThreads(2);
  Scene scene = EmptyScene();
  PointCloud cloud;
  const int count = 500000;
  const int nearest = 123457;
  for (int i = 0; i < count; ++i) {
    const float z = i == nearest ? 1.5f : 2.0f + 1e-5f * i;
    cloud.points.push_back({0.005f * z, 0.005f * z, z});  // pixel centre (80, 60)
    cloud.colors.push_back(i == nearest ? Rgba{255, 0, 0, 255} : Rgba{0, 0, 255, 255});
  }
  scene.clouds.push_back(cloud);
  renderer->SetScene(scene);
  renderer->Render(StraightView(kWidth, kHeight));
  EXPECT_EQ(renderer->stats().points_drawn, static_cast<size_t>(count));
  const Image color = renderer->ReadColor();  // kept: At() points into it (ASan found a temporary)
  const std::uint8_t* centre = color.At(80, 60);
  EXPECT_EQ(centre[0], 255);
  EXPECT_EQ(centre[2], 0);
  const auto picked = renderer->Pick(80, 60, 0);
  ASSERT_TRUE(picked.has_value());
  EXPECT_EQ(picked->index, static_cast<std::uint32_t>(nearest));
}

// The moving level of detail: a budget draws about that many points, spread over the whole
// cloud (every k-th in Morton order covers each region of a uniform grid); budget 0 draws all,
// and picking always sees every point.
TEST_F(OsmesaTest, APointBudgetDrawsAStratifiedSubsetAndZeroDrawsAll) {
  auto renderer = MakeRenderer();
  Scene scene = EmptyScene();
  PointCloud cloud;
  cloud.color = {255, 255, 255, 255};
  constexpr int kSide = 200;  // a 200 x 200 grid at depth 2 over pixels (5..155) x (5..115)
  for (int j = 0; j < kSide; ++j) {
    for (int i = 0; i < kSide; ++i) {
      cloud.points.push_back({(i - kSide / 2 + 0.5f) * 0.015f, (j - kSide / 2 + 0.5f) * 0.011f, 2});
    }
  }
  scene.clouds.push_back(cloud);
  renderer->SetScene(scene);
  renderer->SetPointBudget(4000);
  renderer->Render(StraightView(kWidth, kHeight));
  const size_t lod = renderer->stats().points_drawn;
  EXPECT_EQ(lod, 4000u);  // every 10th of 40000
  // Every 20 x 20 pixel block of the view has some of the subset's points.
  const Image image = renderer->ReadColor();
  for (int by = 0; by < kHeight; by += 20) {
    for (int bx = 0; bx < kWidth; bx += 20) {
      int lit = 0;
      for (int y = by; y < by + 20; ++y)
        for (int x = bx; x < bx + 20; ++x) lit += image.At(x, y)[0] > 128;
      EXPECT_GT(lit, 5) << "block " << bx << "," << by;
    }
  }
  const size_t all = static_cast<size_t>(kSide) * kSide;
  EXPECT_TRUE(renderer->Pick(80, 60, 2).has_value());
  renderer->SetPointBudget(0);
  renderer->Render(StraightView(kWidth, kHeight));
  EXPECT_EQ(renderer->stats().points_drawn, all);
}

// The lines' level of detail: a set of over 4096 segments under a budget draws that many, spread
// over the whole set (here 6000 short vertical segments side by side over the view's width:
// every 20-pixel column block keeps some); budget 0 draws them all.
TEST_F(OsmesaTest, ALineBudgetDrawsASpreadSubsetOfALargeSet) {
  auto renderer = MakeRenderer();
  Scene scene = EmptyScene();
  Segments3d set;
  set.color = {255, 255, 255, 255};
  set.width_px = 1.0f;
  constexpr int kCount = 6000;
  for (int i = 0; i < kCount; ++i) {
    const float x = (i + 0.5f) / kCount * 3.2f - 1.6f;  // pixels 0..160 at depth 2
    const float y = (i % 3 - 1) * 0.3f;                 // three rows, 15 px apart
    set.endpoints.push_back({x, y - 0.05f, 2.0f});
    set.endpoints.push_back({x, y + 0.05f, 2.0f});
  }
  scene.segments.push_back(set);
  renderer->SetScene(scene);
  auto lit_per_block = [&] {
    const Image image = renderer->ReadColor();
    std::vector<int> lit(kWidth / 20, 0);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) lit[x / 20] += image.At(x, y)[0] > 128;
    return lit;
  };
  renderer->SetLineBudget(40);  // about 5 per 20-pixel block
  renderer->Render(StraightView(kWidth, kHeight));
  const std::vector<int> lod = lit_per_block();
  renderer->SetLineBudget(0);
  renderer->Render(StraightView(kWidth, kHeight));
  const std::vector<int> all = lit_per_block();
  for (size_t b = 0; b < lod.size(); ++b) {
    EXPECT_GT(lod[b], 0) << "block " << b;           // the subset covers the whole width
    EXPECT_LT(lod[b], all[b] / 2) << "block " << b;  // and is a small part of the set
  }
}

TEST_F(OsmesaTest, ResizeChangesTheTargetAndRejectsNonsense) {
  auto renderer = MakeRenderer();
  std::string error;
  ASSERT_TRUE(renderer->Resize(64, 32, &error)) << error;
  renderer->SetScene(EmptyScene());
  renderer->Render(StraightView(64, 32));
  EXPECT_EQ(renderer->ReadColor().height, 32);
  EXPECT_FALSE(renderer->Resize(0, 10, &error));
  EXPECT_NE(error.find("0x10"), std::string::npos) << error;
}

}  // namespace
}  // namespace lineloc::render
