// Golden images: small scenes rendered under OSMesa and compared in RGB with goldens in
// tests/render/golden/. Regenerate (only on request) with LINELOC_UPDATE_GOLDEN=1.
//
// Tolerance, measured: llvmpipe renders these scenes bit-identically run to run (max channel
// difference 0 over 5 runs); a test fails when more than 0.5 % of pixels differ by more than
// 24 levels or the mean difference exceeds 1 level, which leaves room for rasterisation
// differences between Mesa versions but catches a moved line, a wrong colour or a lost layer.
#include "lineloc/render/imgui_renderer.h"

#include "render_fixture.h"
#include "test_support.h"
#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>
#include <cstdlib>
#include <string>

namespace lineloc::render {
namespace {

using testing::OsmesaTest;

constexpr int kThreshold = 24;
constexpr double kMaxFractionOver = 0.005;
constexpr double kMaxMeanAbs = 1.0;

void ExpectMatchesGolden(const Image& actual, const std::string& name) {
  const std::filesystem::path golden_path =
      std::filesystem::path(LINELOC_RENDER_GOLDEN_DIR) / (name + ".png");
  std::string error;
  const char* update = std::getenv("LINELOC_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    ASSERT_TRUE(WritePng(golden_path, actual, &error)) << error;
    std::printf("updated golden %s\n", golden_path.c_str());
    return;
  }
  Image golden;
  ASSERT_TRUE(ReadImageFile(golden_path, &golden, &error))
      << error << " (create it with LINELOC_UPDATE_GOLDEN=1)";
  const ImageDifference diff = CompareRgb(actual, golden, kThreshold);
  ASSERT_TRUE(diff.same_size) << name << ": " << actual.width << "x" << actual.height
                              << " vs golden " << golden.width << "x" << golden.height;
  if (diff.fraction_over <= kMaxFractionOver && diff.mean_abs <= kMaxMeanAbs) return;
  const std::filesystem::path dir = lineloc::testing::TempDir("golden_" + name);
  EXPECT_TRUE(WritePng(dir / (name + "_actual.png"), actual, &error)) << error;
  EXPECT_TRUE(WritePng(dir / (name + "_diff.png"), diff.diff, &error)) << error;
  ADD_FAILURE() << name << " differs from its golden: " << 100.0 * diff.fraction_over
                << " % of pixels over " << kThreshold << ", mean " << diff.mean_abs << ", max "
                << diff.max_abs << "; see " << dir.string();
}

Scene MapScene() {
  Scene scene;
  scene.grid.half_count = 3;
  Segments3d cube;
  const float s = 0.6f;
  const Eigen::Vector3f corners[8] = {{-s, -s, 0},   {s, -s, 0},      {s, s, 0},
                                      {-s, s, 0},    {-s, -s, 2 * s}, {s, -s, 2 * s},
                                      {s, s, 2 * s}, {-s, s, 2 * s}};
  const int edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                            {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const auto& edge : edges) {
    cube.endpoints.push_back(corners[edge[0]]);
    cube.endpoints.push_back(corners[edge[1]]);
    cube.colors.push_back(ColorMap(edge[0] / 7.0f));
  }
  cube.width_px = 3.0f;
  scene.segments.push_back(cube);
  Polyline path;
  for (int i = 0; i <= 40; ++i) {
    const float a = i * 0.157f;
    path.points.push_back({1.8f * std::cos(a), 1.8f * std::sin(a), 0.3f});
    path.scalars.push_back(static_cast<float>(i));
  }
  scene.polylines.push_back(path);
  Frustum frustum;
  frustum.intrinsics = IntrinsicsFromFov(60, 64, 48);
  frustum.world_from_cam =
      CvCamFromWorldLookAt({1.8f, 0, 0.8f}, {0, 0, 0.6f}, Eigen::Vector3d::UnitZ()).inverse();
  frustum.depth_m = 0.5f;
  scene.frustums.push_back(frustum);
  PointCloud cloud;
  for (int i = 0; i < 400; ++i) {
    const float t = i * 0.0157f, p = i * 0.61f;
    cloud.points.push_back({0.4f * std::sin(t * 2) * std::cos(p),
                            0.4f * std::sin(t * 2) * std::sin(p), 0.6f + 0.4f * std::cos(t * 2)});
  }
  cloud.color = {255, 255, 255, 255};
  cloud.size_px = 2;
  scene.clouds.push_back(cloud);
  return scene;
}

ViewCamera MapView(int width, int height) {
  OrbitCamera orbit;
  orbit.target = {0, 0, 0.5};
  orbit.distance_m = 5.5;
  return orbit.View(width, height);
}

TEST_F(OsmesaTest, GoldenMapScene) {
  auto renderer = MakeRenderer();
  renderer->SetScene(MapScene());
  renderer->Render(MapView(kWidth, kHeight));
  ExpectMatchesGolden(renderer->ReadColor(), "map_scene");
}

// The tolerance must not hide real changes: the scene seen from 1 degree further round fails.
TEST_F(OsmesaTest, ToleranceRejectsASlightlyMovedView) {
  auto renderer = MakeRenderer();
  renderer->SetScene(MapScene());
  renderer->Render(MapView(kWidth, kHeight));
  const Image reference = renderer->ReadColor();
  OrbitCamera moved;
  moved.target = {0, 0, 0.5};
  moved.distance_m = 5.5;
  moved.yaw_deg += 1.0;
  renderer->Render(moved.View(kWidth, kHeight));
  const ImageDifference diff = CompareRgb(renderer->ReadColor(), reference, kThreshold);
  EXPECT_GT(diff.fraction_over, kMaxFractionOver);
  renderer->Render(MapView(kWidth, kHeight));
  EXPECT_EQ(CompareRgb(renderer->ReadColor(), reference, 0).max_abs, 0) << "not deterministic";
}

TEST_F(OsmesaTest, GoldenImageWithOverlays) {
  Scene scene;
  scene.grid.visible = false;
  scene.image = {kWidth, kHeight, 3, {}};
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      scene.image.pixels.insert(scene.image.pixels.end(),
                                {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y * 2),
                                 static_cast<std::uint8_t>(((x / 20 + y / 20) % 2) * 120)});
    }
  }
  scene.overlay.segments.push_back({{10, 100}, {150, 20}, {255, 60, 60, 255}, 0});
  scene.overlay.segments.push_back({{20, 20}, {20, 110}, {60, 255, 60, 255}, 1});
  scene.overlay.points.push_back({{80, 60}, {255, 255, 0, 255}, 6, 0});
  scene.overlay.labels.push_back({{30, 8}, "frame 40", {255, 255, 255, 255}, 1.0f, {0, 0, 0, 255}});
  auto renderer = MakeRenderer();
  renderer->SetScene(scene);
  renderer->Render(
      ThroughTheLensView(IntrinsicsFromFov(60, kWidth, kHeight), Eigen::Isometry3d::Identity()));
  ExpectMatchesGolden(renderer->ReadColor(), "image_overlay");
}

TEST_F(OsmesaTest, GoldenImGuiOverTheScene) {
  ImGui::CreateContext();
  ImGui::StyleColorsDark();
  HeadlessImGuiPlatform platform(kWidth, kHeight);
  std::string error;
  auto imgui = ImGuiRenderer::Create(&error);
  ASSERT_NE(imgui, nullptr) << error;
  auto renderer = MakeRenderer();
  renderer->SetScene(MapScene());
  bool clicked = false;
  float threshold = 25.0f;
  // Frame 0 lays out; the mouse then hovers and presses the button on frames 1-2.
  for (int frame = 0; frame < 4; ++frame) {
    ScriptedInput input;
    input.mouse_px = {30, 52};
    input.mouse_down[0] = frame == 2;
    platform.NewFrame(input);
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(4, 4));
    ImGui::SetNextWindowSize(ImVec2(150, 86));
    ImGui::Begin("lineloc", nullptr, ImGuiWindowFlags_NoSavedSettings);
    ImGui::Text("frame %d", frame);
    if (ImGui::Button("step")) clicked = true;
    ImGui::SliderFloat("d0", &threshold, 5.0f, 50.0f);
    ImGui::End();
    ImGui::Render();
    renderer->Render(MapView(kWidth, kHeight));
    renderer->BindColorTarget();
    imgui->RenderDrawData(ImGui::GetDrawData(), kWidth, kHeight);
  }
  EXPECT_TRUE(clicked) << "the scripted click on the button did not register";
  ExpectMatchesGolden(renderer->ReadColor(), "imgui_frame");
  imgui.reset();
  ImGui::DestroyContext();
}

}  // namespace
}  // namespace lineloc::render
