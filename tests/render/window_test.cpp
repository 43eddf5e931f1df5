// A GLFW window for three frames: scene, blit to the window, ImGui on top, swap. Without a
// display the test re-runs itself under `xvfb-run -a` (a real X server, llvmpipe GLX); when
// xvfb-run is missing it is skipped with that reason.
#include "lineloc/render/context.h"
#include "lineloc/render/imgui_renderer.h"
#include "lineloc/render/renderer.h"

#include <gtest/gtest.h>
#include <imgui.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace lineloc::render {
namespace {

bool HasDisplay() {
  const char* display = std::getenv("DISPLAY");
  return display != nullptr && *display != '\0';
}

// Runs this test binary again, filtered to the current test, under xvfb-run.
void RerunUnderXvfb() {
  const std::string xvfb_run = LINELOC_XVFB_RUN;
  if (xvfb_run.empty() || !std::filesystem::exists(xvfb_run)) {
    GTEST_SKIP() << "no DISPLAY and xvfb-run not found (install xvfb): window test skipped";
  }
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string command = "LINELOC_UNDER_XVFB=1 " + xvfb_run + " -a '" + self +
                              "' --gtest_filter=" + info->test_suite_name() + "." + info->name() +
                              " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr) << command;
  std::string output;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), n);
  const int status = pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command << "\n" << output;
  EXPECT_NE(output.find("[  PASSED  ] 1 test"), std::string::npos) << output;
}

struct WindowCounts {
  int background = 0;    // the scene's clear colour (10, 20, 200)
  int red_line = 0;      // the 5 px line (255, 0, 0), blended at its edges
  int imgui_corner = 0;  // non-background pixels where the ImGui window is (top right)
};

// `rgba` as GL reads it (bottom row first).
WindowCounts CountWindowPixels(const std::vector<std::uint8_t>& rgba, int width, int height) {
  WindowCounts counts;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* p = &rgba[(static_cast<size_t>(y) * width + x) * 4];
      const bool background = p[0] == 10 && p[1] == 20 && p[2] == 200;
      counts.background += background;
      counts.red_line += p[0] > 200 && p[1] < 60 && p[2] < 60;
      const int top = height - 1 - y;
      counts.imgui_corner +=
          !background && x >= width - 105 && x < width - 15 && top >= 8 && top < 50;
    }
  }
  return counts;
}

TEST(GlfwWindow, ThreeFramesWithSceneAndImGui) {
  if (!HasDisplay()) {
    ASSERT_EQ(std::getenv("LINELOC_UNDER_XVFB"), nullptr) << "xvfb-run gave no DISPLAY";
    RerunUnderXvfb();
    return;
  }
  ContextOptions options;
  options.backend = "glfw";
  options.width = 320;
  options.height = 240;
  options.title = "lineloc window test";
  std::string error;
  auto context = CreateContext(options, &error);
  ASSERT_NE(context, nullptr) << error;
  ASSERT_NE(context->NativeWindow(), nullptr);
  int width = 0, height = 0;
  context->FramebufferSize(&width, &height);
  ASSERT_GT(width, 0);
  auto renderer = Renderer::Create(width, height, &error);
  ASSERT_NE(renderer, nullptr) << error;
  Scene scene;
  scene.background = {10, 20, 200, 255};
  Segments3d line;
  line.endpoints = {{-1, 0, 0}, {1, 0, 0}};
  line.color = {255, 0, 0, 255};
  line.width_px = 5;
  scene.segments.push_back(line);
  renderer->SetScene(scene);
  ImGui::CreateContext();
  HeadlessImGuiPlatform platform(width, height);
  auto imgui = ImGuiRenderer::Create(&error);
  ASSERT_NE(imgui, nullptr) << error;
  OrbitCamera orbit;
  orbit.distance_m = 3;
  for (int frame = 0; frame < 3; ++frame) {
    orbit.Rotate(10, 0);
    renderer->Render(orbit.View(width, height));
    renderer->PresentToDefaultFramebuffer(width, height);
    platform.NewFrame({});
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(width - 110.0f, 4));
    ImGui::SetNextWindowSize(ImVec2(100, 50));
    ImGui::Begin("w", nullptr, ImGuiWindowFlags_NoSavedSettings);
    ImGui::Text("frame %d", frame);
    ImGui::End();
    ImGui::Render();
    imgui->RenderDrawData(ImGui::GetDrawData(), width, height);
    // The whole back buffer: the blitted scene (background, the red line across the middle) and
    // the ImGui window in the top-right corner (one corner pixel let a blank present pass).
    std::vector<std::uint8_t> rgba(static_cast<size_t>(width) * height * 4);
    gl.ReadBuffer(GL_BACK);
    gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    const WindowCounts counts = CountWindowPixels(rgba, width, height);
    EXPECT_GT(counts.background, width * height / 2) << "frame " << frame;
    EXPECT_GT(counts.red_line, 3 * width / 2) << "frame " << frame;  // 5 px wide, ~half across
    EXPECT_GT(counts.imgui_corner, 500) << "frame " << frame;
    EXPECT_EQ(GlErrorString("window frame"), "");
    context->SwapBuffers();
    context->PollEvents();
    EXPECT_FALSE(context->ShouldClose());
  }
  imgui.reset();
  ImGui::DestroyContext();
}

}  // namespace
}  // namespace lineloc::render
