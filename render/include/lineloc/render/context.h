#pragma once

#include "lineloc/render/gl.h"

#include <memory>
#include <string>
#include <vector>

namespace lineloc::render {

struct ContextOptions {
  // "osmesa" (offscreen, no display needed), "glfw" (a window; needs a display) or "null"
  // (no GL at all: records shaders and answers queries, for contract tests).
  std::string backend = "osmesa";
  int width = 640;   // pixels; the window's or the offscreen buffer's size
  int height = 480;  // pixels
  std::string title = "lineloc";
  bool visible = true;  // glfw only: false creates a hidden window
};

// A GL 3.3 core context. Creating one makes it current and loads the `gl` function table from
// it. Backends live in one file each (glfw_context.cpp, osmesa_context.cpp, null_context.cpp);
// an EGL backend is one more file plus one row in CreateContext.
class Context {
 public:
  virtual ~Context() = default;
  virtual const char* backend() const = 0;
  virtual GlProcAddress ProcAddress() const = 0;
  // Makes this context current and reloads `gl` from it.
  virtual bool MakeCurrent(std::string* error) = 0;
  // Window backends: present the back buffer, process events, report a close request.
  virtual void SwapBuffers() {}
  virtual void PollEvents() {}
  // Sleeps until an event arrives or timeout_s passes, then processes events (glfw); no-op else.
  virtual void WaitEvents(double /*timeout_s*/) {}
  // Keys (platform codes) pressed since the last call, in order, each with the modifier keys
  // held with it (kMod* bits) (glfw); empty else. A press and release between two frames would
  // otherwise never be seen as down (nor a Ctrl+Z typed faster than a frame as Ctrl+Z: Ctrl is
  // released too by then).
  static constexpr int kModCtrl = 1, kModShift = 2, kModAlt = 4, kModSuper = 8;
  struct KeyPress {
    int key = 0;
    int mods = 0;  // kMod* bits
  };
  virtual std::vector<KeyPress> TakeKeyPresses() { return {}; }
  // The modifier keys down now (kMod* bits) (glfw); 0 else.
  virtual int ModifiersDown() const { return 0; }
  // Asks the window manager for a new window size in screen units (glfw); no-op else.
  virtual void SetWindowSize(int /*width*/, int /*height*/) {}
  virtual bool ShouldClose() const { return false; }
  // Size of the default framebuffer in pixels.
  virtual void FramebufferSize(int* width, int* height) const = 0;
  // The GLFWwindow* of the glfw backend (for ImGui_ImplGlfw), nullptr otherwise.
  virtual void* NativeWindow() const { return nullptr; }
};

// Creates the context named by options.backend; nullptr with a message in `error` on failure
// (unknown backend, no display for glfw, libOSMesa.so.8 missing, GL functions missing).
std::unique_ptr<Context> CreateContext(const ContextOptions& options, std::string* error);

// Names of the backends this build can create ("glfw", "osmesa", "null").
std::vector<std::string> AvailableContextBackends();

}  // namespace lineloc::render
