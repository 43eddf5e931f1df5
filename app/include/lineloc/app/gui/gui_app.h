#pragma once

#include <string>

#include "lineloc/app/track_inputs.h"
#include "lineloc/core/status.h"

namespace lineloc::app::gui {

struct GuiOptions {
  // "auto": a GLFW window when there is a display, else headless (OSMesa); or "glfw"/"osmesa".
  std::string backend = "auto";
  int width = 1600, height = 900;  // window or screenshot size, pixels
  int start_frame = 0;             // frame tracked and shown first
  // Headless: GUI frames to render before the screenshot; window: 0 = until closed, else quit
  // after that many frames (smoke tests).
  int frames = 0;
  std::string screenshot;          // PNG of the whole GUI after the last frame (any backend)
};

// Runs the debugger on the inputs; returns a process exit code. Errors inside (a frame that
// fails to load) are shown in the GUI, which keeps running.
int RunGui(TrackInputs inputs, const GuiOptions& options);

}  // namespace lineloc::app::gui
