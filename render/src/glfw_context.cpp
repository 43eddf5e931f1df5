// An interactive window through GLFW. The only file that includes GLFW/glfw3.h. glfwInit is
// called only when a window is asked for: GLFW cannot start without an X display.
#include <cstdlib>
#include <utility>
#include <vector>

#define GLFW_INCLUDE_NONE
#include "context_backends.h"
#include <GLFW/glfw3.h>

namespace lineloc::render {
namespace {

std::string& LastGlfwError() {
  static std::string message;
  return message;
}

void RecordGlfwError(int code, const char* description) {
  LastGlfwError() = "GLFW error " + std::to_string(code) + ": " + description;
}

// Windows alive in this process: GLFW is terminated with the last one.
int& OpenWindows() {
  static int count = 0;
  return count;
}

void ReleaseGlfw() {
  if (--OpenWindows() == 0) glfwTerminate();
}

void* GlfwProcAddress(const char* name) {
  return reinterpret_cast<void*>(glfwGetProcAddress(name));
}

// Key presses per window since the last TakeKeyPresses. Installed before ImGui_ImplGlfw, which
// chains to the callback it finds.
std::vector<Context::KeyPress>& KeyPresses() {
  static std::vector<Context::KeyPress> presses;
  return presses;
}

int PortableMods(int glfw_mods) {
  return ((glfw_mods & GLFW_MOD_CONTROL) ? Context::kModCtrl : 0) |
         ((glfw_mods & GLFW_MOD_SHIFT) ? Context::kModShift : 0) |
         ((glfw_mods & GLFW_MOD_ALT) ? Context::kModAlt : 0) |
         ((glfw_mods & GLFW_MOD_SUPER) ? Context::kModSuper : 0);
}

void RecordKeyPress(GLFWwindow*, int key, int, int action, int mods) {
  if (action == GLFW_PRESS && key >= 0) KeyPresses().push_back({key, PortableMods(mods)});
}

class GlfwContext final : public Context {
 public:
  explicit GlfwContext(GLFWwindow* window) : window_(window) {
    glfwSetKeyCallback(window_, &RecordKeyPress);
  }
  ~GlfwContext() override {
    glfwDestroyWindow(window_);
    ReleaseGlfw();
  }

  const char* backend() const override { return "glfw"; }
  GlProcAddress ProcAddress() const override { return &GlfwProcAddress; }
  bool MakeCurrent(std::string* error) override {
    glfwMakeContextCurrent(window_);
    return LoadGlFunctions(&GlfwProcAddress, error);
  }
  void SwapBuffers() override { glfwSwapBuffers(window_); }
  void PollEvents() override { glfwPollEvents(); }
  void WaitEvents(double timeout_s) override {
    if (timeout_s > 0) {
      glfwWaitEventsTimeout(timeout_s);
    } else {
      glfwPollEvents();
    }
  }
  std::vector<KeyPress> TakeKeyPresses() override { return std::exchange(KeyPresses(), {}); }
  int ModifiersDown() const override {
    auto down = [this](int a, int b) {
      return glfwGetKey(window_, a) == GLFW_PRESS || glfwGetKey(window_, b) == GLFW_PRESS;
    };
    return (down(GLFW_KEY_LEFT_CONTROL, GLFW_KEY_RIGHT_CONTROL) ? kModCtrl : 0) |
           (down(GLFW_KEY_LEFT_SHIFT, GLFW_KEY_RIGHT_SHIFT) ? kModShift : 0) |
           (down(GLFW_KEY_LEFT_ALT, GLFW_KEY_RIGHT_ALT) ? kModAlt : 0) |
           (down(GLFW_KEY_LEFT_SUPER, GLFW_KEY_RIGHT_SUPER) ? kModSuper : 0);
  }
  void SetWindowSize(int width, int height) override { glfwSetWindowSize(window_, width, height); }
  bool ShouldClose() const override { return glfwWindowShouldClose(window_) != 0; }
  void FramebufferSize(int* width, int* height) const override {
    glfwGetFramebufferSize(window_, width, height);
  }
  void* NativeWindow() const override { return window_; }

 private:
  GLFWwindow* window_;
};

}  // namespace

std::unique_ptr<Context> CreateGlfwContext(const ContextOptions& options, std::string* error) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display == nullptr || *display == '\0') && (wayland == nullptr || *wayland == '\0')) {
    if (error) *error = "no display (DISPLAY is unset): use the osmesa backend or xvfb-run";
    return nullptr;
  }
  glfwSetErrorCallback(&RecordGlfwError);
  if (!glfwInit()) {
    if (error) *error = "glfwInit failed: " + LastGlfwError();
    return nullptr;
  }
  ++OpenWindows();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  GLFWwindow* window =
      glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (!window) {
    if (error) *error = "cannot open a GL 3.3 core window: " + LastGlfwError();
    ReleaseGlfw();
    return nullptr;
  }
  auto context = std::make_unique<GlfwContext>(window);
  if (!context->MakeCurrent(error)) return nullptr;
  glfwSwapInterval(0);
  return context;
}

}  // namespace lineloc::render
