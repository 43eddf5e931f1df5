#pragma once

// Dear ImGui on the project's GL loader, so it works in the GLFW window and under OSMesa alike
// (Debian's prebuilt OpenGL3 backend loads GL through GLX and fails under OSMesa), and a fixed
// headless platform: fixed display size and time step, scripted mouse and keys, no ini file.

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

struct ImDrawData;

namespace lineloc::render {

struct PixelRect;

class ImGuiRenderer {
 public:
  // Needs a current context and an ImGui context (ImGui::CreateContext); uploads the font atlas.
  static std::unique_ptr<ImGuiRenderer> Create(std::string* error);
  ~ImGuiRenderer();
  ImGuiRenderer(const ImGuiRenderer&) = delete;
  ImGuiRenderer& operator=(const ImGuiRenderer&) = delete;

  // Draws ImGui::GetDrawData() into the bound framebuffer of framebuffer_width x height pixels
  // (alpha blended, scissored; depth test off), only inside `region` when given (ui_damage.h).
  // Restores no state beyond what the renderer sets.
  void RenderDrawData(ImDrawData* draw_data, int framebuffer_width, int framebuffer_height,
                      const PixelRect* region = nullptr);

 private:
  struct Impl;
  explicit ImGuiRenderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// One frame of scripted input: the state of the mouse and the keys during that frame.
struct ScriptedInput {
  Eigen::Vector2f mouse_px = {-1.0f, -1.0f};   // -1: outside the window
  bool mouse_down[3] = {false, false, false};  // left, right, middle
  float wheel = 0.0f;
  std::vector<int> keys_down;        // ImGuiKey_* values held during this frame
  bool ctrl = false, shift = false;  // modifiers held during this frame
  std::string text;                  // characters typed during this frame
};

// Named keys beyond ImGui 1.86's ImGuiKey_* (which has no function keys): raw key indices as
// GLFW numbers them, the indices ImGui_ImplGlfw writes into io.KeysDown.
inline constexpr int kRawKeyF1 = 290;

// Sets the current ImGui context's mouse, wheel, keys and text from `input`, replacing what the
// platform set: keys_down entries below ImGuiKey_COUNT go through io.KeyMap, larger ones are raw
// indices (kRawKeyF1). Call after the platform's NewFrame, before ImGui::NewFrame().
void ApplyScriptedInput(const ScriptedInput& input);

// The platform side of ImGui without a window. Owns the current ImGui context's IO settings.
class HeadlessImGuiPlatform {
 public:
  // Configures ImGui::GetIO(): display size, no ini/log file, key map (identity on ImGuiKey_*).
  HeadlessImGuiPlatform(int width, int height, float frame_time_s = 1.0f / 60.0f);
  // Feeds `input` and the fixed time step; call before ImGui::NewFrame().
  void NewFrame(const ScriptedInput& input) const;

 private:
  int width_, height_;
  float frame_time_s_;
};

}  // namespace lineloc::render
