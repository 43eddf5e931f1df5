// Contract tests on the null context: no GPU, no display.
#include "lineloc/render/context.h"
#include "lineloc/render/program.h"
#include "lineloc/render/renderer.h"
#include "lineloc/shaders/embedded.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <string>

namespace lineloc::render {
namespace {

std::unique_ptr<Context> NullContext() {
  ContextOptions options;
  options.backend = "null";
  std::string error;
  auto context = CreateContext(options, &error);
  EXPECT_NE(context, nullptr) << error;
  return context;
}

TEST(NullContext, LoadsEveryFunctionOfTheTable) {
  auto context = NullContext();
  ASSERT_NE(context, nullptr);
  EXPECT_STREQ(context->backend(), "null");
  int count = 0;
  const char* const* names = GlFunctionNames(&count);
  ASSERT_GT(count, 50);
  for (int i = 0; i < count; ++i) {
    EXPECT_NE(context->ProcAddress()(names[i]), nullptr) << names[i];
  }
  EXPECT_EQ(context->ProcAddress()("glNotAFunction"), nullptr);
}

TEST(NullContext, EveryDeclaredUniformIsDeclaredInItsShaders) {
  auto context = NullContext();
  for (const ProgramSpec& spec : BuiltinProgramSpecs()) {
    std::string error;
    EXPECT_NE(Program::Create(spec, &error), nullptr) << spec.name << ": " << error;
  }
}

TEST(NullContext, AMisspeltUniformFailsWithItsName) {
  auto context = NullContext();
  ProgramSpec spec = BuiltinProgramSpec("lines");
  spec.uniforms.push_back("u_widht_px");
  std::string error;
  EXPECT_EQ(Program::Create(spec, &error), nullptr);
  EXPECT_NE(error.find("u_widht_px"), std::string::npos) << error;
  EXPECT_NE(error.find("lines"), std::string::npos) << error;
}

TEST(NullContext, AMissingShaderFileFails) {
  auto context = NullContext();
  ProgramSpec spec = BuiltinProgramSpec("flat");
  spec.fragment = "missing.frag";
  std::string error;
  EXPECT_EQ(Program::Create(spec, &error), nullptr);
  EXPECT_NE(error.find("missing.frag"), std::string::npos) << error;
}

TEST(NullContext, EveryEmbeddedShaderBelongsToAProgram) {
  std::set<std::string> used;
  for (const ProgramSpec& spec : BuiltinProgramSpecs()) {
    used.insert({spec.vertex, spec.geometry, spec.fragment});
  }
  const auto names = shaders::Names();
  EXPECT_GE(names.size(), 11u);
  for (std::string_view name : names) {
    EXPECT_TRUE(used.count(std::string(name))) << name << " is embedded but no program uses it";
  }
}

TEST(NullContext, RendererRunsAFrameWithoutAGpu) {
  auto context = NullContext();
  std::string error;
  auto renderer = Renderer::Create(64, 48, &error);
  ASSERT_NE(renderer, nullptr) << error;
  Scene scene;
  Segments3d lines;
  lines.endpoints = {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0, 1, 0}};
  scene.segments.push_back(lines);
  PointCloud cloud;
  cloud.points = {{0, 0, 0}, {0.5f, 0.5f, 0.0f}};
  scene.clouds.push_back(cloud);
  renderer->SetScene(scene);
  OrbitCamera orbit;
  orbit.distance_m = 3.0;
  renderer->Render(orbit.View(64, 48));
  // grid 2 x 21 segments + 3 axes + 2 segments, two vertices each
  EXPECT_EQ(renderer->stats().line_vertices, 2 * (42 + 3 + 2));
  EXPECT_EQ(renderer->stats().points, 2u);
  EXPECT_EQ(renderer->stats().points_drawn, 2u);
  EXPECT_EQ(renderer->ReadColor().width, 64);
  EXPECT_NE(renderer->ColorTexture(), 0u);
  EXPECT_FALSE(renderer->Pick(10, 10).has_value());  // the null GL reads back zeros
}

TEST(Contexts, UnknownBackendAndBadSizeAreErrors) {
  ContextOptions options;
  options.backend = "vulkan";
  std::string error;
  EXPECT_EQ(CreateContext(options, &error), nullptr);
  EXPECT_NE(error.find("vulkan"), std::string::npos);
  options.backend = "null";
  options.width = 0;
  EXPECT_EQ(CreateContext(options, &error), nullptr);
  EXPECT_NE(error.find("0x480"), std::string::npos) << error;
}

TEST(Contexts, GlfwWithoutADisplayIsAnErrorNotACrash) {
  const char* display = std::getenv("DISPLAY");
  const std::string saved = display ? display : "";
  unsetenv("DISPLAY");
  ContextOptions options;
  options.backend = "glfw";
  std::string error;
  EXPECT_EQ(CreateContext(options, &error), nullptr);
  EXPECT_NE(error.find("no display"), std::string::npos) << error;
  if (display) setenv("DISPLAY", saved.c_str(), 1);
}

TEST(PickId, EncodesKindPartAndIndex) {
  const std::uint32_t encoded = EncodePickId(PickKind::kMapLine, 890) | (2u << 26);
  const PickId id = DecodePickId(encoded);
  EXPECT_EQ(id.kind, PickKind::kMapLine);
  EXPECT_EQ(id.part, PickPart::kEnd);
  EXPECT_EQ(id.index, 890u);
  EXPECT_EQ(EncodePickId(PickKind::kNone, 5), 0u);
  EXPECT_EQ(DecodePickId(EncodePickId(PickKind::kPoint, 1u << 30)).index, kMaxPickIndex);
}

TEST(ColorMap, RunsFromDarkPurpleToYellow) {
  const Rgba low = ColorMap(0.0f), high = ColorMap(1.0f), clamped = ColorMap(7.0f);
  EXPECT_EQ(low.r, 68);
  EXPECT_EQ(low.b, 84);
  EXPECT_EQ(high.r, 253);
  EXPECT_EQ(high.g, 231);
  EXPECT_EQ(clamped.r, high.r);
  EXPECT_EQ(ColorMap(std::nanf("")).r, low.r);
}

}  // namespace
}  // namespace lineloc::render
