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
    // The back buffer holds the blitted scene: its corner is the background colour.
    std::uint8_t corner[4] = {0, 0, 0, 0};
    gl.ReadBuffer(GL_BACK);
    gl.ReadPixels(2, 2, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, corner);
    EXPECT_EQ(corner[2], 200) << "frame " << frame;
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
