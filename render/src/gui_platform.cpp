#include "lineloc/render/gui_platform.h"

#include "lineloc/render/gl.h"
#include "lineloc/render/renderer.h"

#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include <cstdlib>
#include <deque>
#include <vector>

namespace lineloc::render {
namespace {

bool HasDisplay() {
  for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY"}) {
    const char* value = std::getenv(name);
    if (value != nullptr && *value != '\0') return true;
  }
  return false;
}

// ImGui's modifier flags from kMod* bits: or-ed in (a tap's), or set (the keys down).
void SetModifiers(int mods, bool add, ImGuiIO* io) {
  io->KeyCtrl = (add && io->KeyCtrl) || (mods & Context::kModCtrl) != 0;
  io->KeyShift = (add && io->KeyShift) || (mods & Context::kModShift) != 0;
  io->KeyAlt = (add && io->KeyAlt) || (mods & Context::kModAlt) != 0;
  io->KeySuper = (add && io->KeySuper) || (mods & Context::kModSuper) != 0;
}

// A window: ImGui_ImplGlfw feeds events, display size and framebuffer scale.
class GlfwGuiPlatform final : public GuiPlatform {
 public:
  explicit GlfwGuiPlatform(std::unique_ptr<Context> context) : GuiPlatform(std::move(context)) {}
  ~GlfwGuiPlatform() override {
    if (started_) ImGui_ImplGlfw_Shutdown();
  }
  bool Start() {
    started_ =
        ImGui_ImplGlfw_InitForOpenGL(static_cast<GLFWwindow*>(context().NativeWindow()), true);
    return started_;
  }
  bool interactive() const override { return true; }
  void NewFrame(const ScriptedInput* scripted) override {
    ImGui_ImplGlfw_NewFrame();
    // A key pressed and released between two frames (a quick tap while a frame renders) is
    // held down for one frame, so IsKeyPressed sees it; released again next frame. Its
    // modifiers are held with it (xdotool's Ctrl+Z releases both before the next frame). Taps
    // are taken one per frame, in order: two taps between two frames (Ctrl+Z, then Ctrl+Y) were
    // both down in one frame and the app acted on one of them.
    ImGuiIO& io = ImGui::GetIO();
    if (held_tap_ >= 0) {
      io.KeysDown[held_tap_] = false;
      SetModifiers(context().ModifiersDown(), false, &io);
      held_tap_ = -1;
    }
    for (const Context::KeyPress& press : context().TakeKeyPresses())
      pending_taps_.push_back(press);
    while (!pending_taps_.empty()) {
      const Context::KeyPress press = pending_taps_.front();
      pending_taps_.pop_front();
      // Out of ImGui's table, or still held for real (ImGui sees that press itself).
      if (press.key < 0 || press.key >= IM_ARRAYSIZE(io.KeysDown) || io.KeysDown[press.key]) {
        continue;
      }
      io.KeysDown[press.key] = true;
      held_tap_ = press.key;
      SetModifiers(press.mods, true, &io);
      break;
    }
    if (scripted != nullptr) ApplyScriptedInput(*scripted);
  }
  void WaitEvents(double timeout_s) override {
    if (!pending_taps_.empty()) return;  // queued taps: the next frame takes one, now
    context().WaitEvents(timeout_s);
  }
  void FramebufferSize(int* width, int* height) const override {
    context().FramebufferSize(width, height);
  }
  void Resize(int width, int height) override { context().SetWindowSize(width, height); }

 private:
  bool started_ = false;
  int held_tap_ = -1;                           // the key held down this frame for a tap
  std::deque<Context::KeyPress> pending_taps_;  // taps not yet shown to ImGui, oldest first
};

// Headless: a display of a fixed (scriptable) size, a fixed time step, framebuffer scale 1.
class HeadlessGuiPlatform final : public GuiPlatform {
 public:
  HeadlessGuiPlatform(std::unique_ptr<Context> context, int width, int height)
      : GuiPlatform(std::move(context)), width_(width), height_(height) {
    platform_ = std::make_unique<HeadlessImGuiPlatform>(width, height);
  }
  bool interactive() const override { return false; }
  void NewFrame(const ScriptedInput* scripted) override {
    platform_->NewFrame(scripted != nullptr ? *scripted : ScriptedInput());
  }
  void WaitEvents(double /*timeout_s*/) override {}
  void FramebufferSize(int* width, int* height) const override {
    *width = width_;
    *height = height_;
  }
  void Resize(int width, int height) override {
    width_ = width;
    height_ = height;
    platform_ = std::make_unique<HeadlessImGuiPlatform>(width, height);
  }

 private:
  int width_, height_;
  std::unique_ptr<HeadlessImGuiPlatform> platform_;
};

}  // namespace

std::string ResolveGuiBackend(const std::string& requested, bool wants_window) {
  if (requested != "auto") return requested;
  return HasDisplay() && wants_window ? "glfw" : "osmesa";
}

GuiPlatform::GuiPlatform(std::unique_ptr<Context> context) : context_(std::move(context)) {}

GuiPlatform::~GuiPlatform() {
  imgui_renderer_.reset();
  if (ImGui::GetCurrentContext() != nullptr) ImGui::DestroyContext();
}

bool GuiPlatform::Init(std::string* error) {
  imgui_renderer_ = ImGuiRenderer::Create(error);
  return imgui_renderer_ != nullptr;
}

std::unique_ptr<GuiPlatform> GuiPlatform::Create(const GuiPlatformOptions& options,
                                                 std::string* error) {
  const std::string backend = ResolveGuiBackend(options.backend, options.wants_window);
  if (backend != "glfw" && backend != "osmesa") {
    if (error) *error = "unknown GUI backend '" + options.backend + "' (auto, glfw, osmesa)";
    return nullptr;
  }
  ContextOptions context_options;
  context_options.backend = backend;
  context_options.width = options.width;
  context_options.height = options.height;
  context_options.title = options.title;
  std::unique_ptr<Context> context = CreateContext(context_options, error);
  if (!context) return nullptr;
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  std::unique_ptr<GuiPlatform> platform;
  if (backend == "glfw") {
    auto window = std::make_unique<GlfwGuiPlatform>(std::move(context));
    if (!window->Start()) {
      if (error) *error = "the ImGui GLFW platform failed to start";
      return nullptr;
    }
    platform = std::move(window);
  } else {
    platform =
        std::make_unique<HeadlessGuiPlatform>(std::move(context), options.width, options.height);
  }
  if (!platform->Init(error)) return nullptr;
  return platform;
}

PixelRect GuiPlatform::Present(Renderer* target, const std::vector<std::uint64_t>& changed_textures,
                               bool full) {
  // The GUI background under the tiles (the colour of an empty Scene).
  constexpr float kBackground[4] = {28 / 255.0f, 30 / 255.0f, 36 / 255.0f, 1.0f};
  int width = 0, height = 0;
  FramebufferSize(&width, &height);
  ImDrawData* draw_data = ImGui::GetDrawData();
  FrameDigest digest;
  if (draw_data != nullptr) digest = DigestDrawData(*draw_data, target->width(), target->height());
  const PixelRect all{0, 0, target->width(), target->height()};
  const PixelRect region =
      full || target != last_target_ ? all : DamageBetween(last_digest_, digest, changed_textures);
  last_digest_ = std::move(digest);
  last_target_ = target;
  if (!region.empty()) {
    target->BindColorTarget();
    gl.Enable(GL_SCISSOR_TEST);
    gl.Scissor(region.x0, target->height() - region.y1, region.x1 - region.x0,
               region.y1 - region.y0);
    gl.ClearBufferfv(GL_COLOR, 0, kBackground);
    gl.Disable(GL_SCISSOR_TEST);
    imgui_renderer_->RenderDrawData(draw_data, target->width(), target->height(),
                                    region == all ? nullptr : &region);
  }
  if (interactive()) {
    target->PresentToDefaultFramebuffer(width, height);
    context_->SwapBuffers();
  }
  return region;
}

}  // namespace lineloc::render
