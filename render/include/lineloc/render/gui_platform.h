#pragma once

// The platform side of an ImGui application, as one object: the GL context, the ImGui context,
// the input source (ImGui_ImplGlfw in a window, or a fixed headless platform under OSMesa) and
// the ImGui renderer. The choice of "auto" lives here too, so the app never branches on the
// backend: it asks for a frame, draws, and presents.

#include "lineloc/render/context.h"
#include "lineloc/render/imgui_renderer.h"
#include "lineloc/render/ui_damage.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lineloc::render {

class Renderer;

struct GuiPlatformOptions {
  // "glfw" (a window), "osmesa" (headless) or "auto": a window when there is a display and
  // `wants_window`, else headless.
  std::string backend = "auto";
  bool wants_window = true;        // auto: false (screenshots, fixed frame counts) picks headless
  int width = 1600, height = 900;  // window size (screen units) or headless display size
  std::string title = "lineloc";
};

// The backend "auto" resolves to: "glfw" when DISPLAY or WAYLAND_DISPLAY is set and the caller
// wants a window, else "osmesa". Other names pass through unchanged.
std::string ResolveGuiBackend(const std::string& requested, bool wants_window);

class GuiPlatform {
 public:
  // Creates the context (current), an ImGui context (no ini file) and the renderer; nullptr
  // with a message on failure (no display for glfw, libOSMesa missing, unknown backend).
  static std::unique_ptr<GuiPlatform> Create(const GuiPlatformOptions& options, std::string* error);
  virtual ~GuiPlatform();
  GuiPlatform(const GuiPlatform&) = delete;
  GuiPlatform& operator=(const GuiPlatform&) = delete;

  const char* backend() const { return context_->backend(); }
  // True in a window: the user's events drive ImGui.
  virtual bool interactive() const = 0;
  // Starts an ImGui frame's input: the window's events and size, or the headless fixed size and
  // time step. `scripted` (may be null) then overrides mouse, wheel and keys for this frame, in
  // a window too (scripted runs). Call before ImGui::NewFrame().
  virtual void NewFrame(const ScriptedInput* scripted) = 0;
  // Composites ImGui::GetDrawData() into `target` (sized to the framebuffer by the caller) over
  // the GUI background, and in a window shows it and swaps buffers. Only the pixels that can
  // differ from the last Present are drawn again (ui_damage.h): draw lists that changed and
  // commands sampling a texture named in `changed_textures` (views rendered since); everything
  // with `full`. The target must not be drawn into between Presents. Returns the pixels drawn.
  PixelRect Present(Renderer* target, const std::vector<std::uint64_t>& changed_textures,
                    bool full = false);
  // Window: sleeps until an event arrives or timeout_s passes (0: just polls). Headless: no-op.
  virtual void WaitEvents(double timeout_s) = 0;
  virtual bool ShouldClose() const { return context_->ShouldClose(); }
  // Framebuffer pixels (HiDPI: more than the ImGui display size, see DisplayFramebufferScale).
  virtual void FramebufferSize(int* width, int* height) const = 0;
  // Headless: a new display size (a scripted window resize). Window: asks the window manager.
  virtual void Resize(int width, int height) = 0;

 protected:
  explicit GuiPlatform(std::unique_ptr<Context> context);
  Context& context() const { return *context_; }

 private:
  bool Init(std::string* error);

  // Destroyed last-but-one: the renderer's GL objects need the context alive.
  std::unique_ptr<Context> context_;
  std::unique_ptr<ImGuiRenderer> imgui_renderer_;
  FrameDigest last_digest_;  // what the target holds, for the next Present's damage
  const Renderer* last_target_ = nullptr;
};

}  // namespace lineloc::render
