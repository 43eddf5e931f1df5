// The lit, textured mesh painter (TexturedMesh) under OSMesa: the shading formula, the texture
// layers, the exposure and the depth test against lines.
#include "lineloc/render/renderer.h"

#include "render_fixture.h"

#include <cmath>

namespace lineloc::render {
namespace {

using testing::OsmesaTest;

// A quad at z = 2 m in front of a camera at the origin looking along +z (OpenCV axes = world),
// filling the left half with texture layer 0 and the right half with layer 1.
TexturedMesh TwoQuads(std::uint8_t left, std::uint8_t right) {
  TexturedMesh mesh;
  for (int side = 0; side < 2; ++side) {
    const float x0 = side == 0 ? -3.0f : 0.0f, x1 = side == 0 ? 0.0f : 3.0f;
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (const auto& [x, y] : {std::pair{x0, -3.0f}, {x1, -3.0f}, {x1, 3.0f}, {x0, 3.0f}}) {
      mesh.positions.emplace_back(x, y, 2.0f);
      mesh.normals.emplace_back(0.0f, 0.0f, -1.0f);
      mesh.uvs.emplace_back(x, y);
      mesh.layers.push_back(static_cast<float>(side));
    }
    for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(base + i);
  }
  for (std::uint8_t value : {left, right}) {
    mesh.textures.push_back({8, 8, 1, std::vector<std::uint8_t>(64, value)});
  }
  mesh.ambient = 0.5f;  // no lights: albedo * ambient * (0.25 + 1.5 h) * exposure
  return mesh;
}

double Expected(double albedo, double ambient, double exposure) {
  const Eigen::Vector3d sky = Eigen::Vector3d(0.45, 0.25, 0.85).normalized();
  const double h = 0.5 + 0.5 * Eigen::Vector3d(0, 0, -1).dot(sky);  // n turned to the eye
  const double radiance = std::min(1.0, albedo * ambient * (0.25 + 1.5 * h) * exposure);
  return 255.0 * std::pow(radiance, 1.0 / 2.2);
}

TEST_F(OsmesaTest, MeshShadesEachLayerByTheFormulaAndTheExposure) {
  auto renderer = MakeRenderer();
  ASSERT_NE(renderer, nullptr);
  Scene scene;
  scene.grid.visible = false;
  scene.mesh = TwoQuads(200, 60);
  renderer->SetScene(scene);
  const ViewCamera view =
      ThroughTheLensView(IntrinsicsFromFov(60, kWidth, kHeight), Eigen::Isometry3d::Identity());
  for (float exposure : {1.0f, 0.5f}) {
    renderer->SetMeshExposure(exposure);
    renderer->Render(view);
    const Image grey = renderer->ReadRed();
    ASSERT_EQ(grey.channels, 1);
    EXPECT_NEAR(grey.At(30, 60)[0], Expected(200 / 255.0, 0.5, exposure), 2.0);
    EXPECT_NEAR(grey.At(130, 60)[0], Expected(60 / 255.0, 0.5, exposure), 2.0);
    const Image rgb = renderer->ReadColor();
    EXPECT_EQ(rgb.At(30, 60)[0], grey.At(30, 60)[0]);
  }
}

TEST_F(OsmesaTest, MeshHidesLinesBehindItAndNotInFront) {
  auto renderer = MakeRenderer();
  ASSERT_NE(renderer, nullptr);
  Scene scene;
  scene.grid.visible = false;
  scene.background = {0, 0, 0, 255};
  scene.mesh = TwoQuads(10, 10);
  Segments3d lines;
  lines.endpoints = {{-1, -0.3f, 3}, {1, -0.3f, 3}, {-1, 0.3f, 1.5f}, {1, 0.3f, 1.5f}};
  lines.color = {255, 0, 0, 255};
  lines.width_px = 3;
  scene.segments.push_back(lines);
  renderer->SetScene(scene);
  renderer->Render(
      ThroughTheLensView(IntrinsicsFromFov(60, kWidth, kHeight), Eigen::Isometry3d::Identity()));
  const Image rgb = renderer->ReadColor();
  // Row of the far line (behind the mesh) and of the near one (in front of it).
  const Intrinsics k = IntrinsicsFromFov(60, kWidth, kHeight);
  const int far_row = static_cast<int>(std::lround(k.cy - 0.3 * k.fy / 3.0));
  const int near_row = static_cast<int>(std::lround(k.cy + 0.3 * k.fy / 1.5));
  EXPECT_LT(rgb.At(80, far_row)[0], 60);
  EXPECT_EQ(rgb.At(80, near_row)[0], 255);
}

}  // namespace
}  // namespace lineloc::render
