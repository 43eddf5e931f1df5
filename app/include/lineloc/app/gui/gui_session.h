#pragma once

// GUI sessions: `lineloc gui --session FILE` reopens the inputs, the options, the frame, both
// views, the layers and the layout exactly; the status bar's "save session" (and the end of a
// run with `--save-session FILE`) writes them atomically. JSON, version 1:
//
//   {"lineloc_gui_session": 1,
//    "inputs": {"dataset": "/abs/path", "map": "/abs/line_3d.txt", "lines_dir": "", ...},
//    "options": {"opened": {"matcher": {"max_angle_deg": 10.0, ...}, ...}, "edited": {...}},
//    "frame": 12, "window": [1600, 900], "layout": {"side": 0.27, "image": 0.58},
//    "image_view": {"zoom": 2.0, "centre": [376.0, 240.0], "loupe": false},
//    "map_view": {"target": [x, y, z], "distance": 8.5, "yaw": -60.0, "pitch": 35.0},
//    "layers": {"lines2d": {"on": true, "opacity": 1.0}, ...},
//    "map_colors": "state", "trajectory_colors": "solid",
//    "round": -1, "scrub_step": -1, "selected_map_id": -1, "selected_line2d": -1}
//
// "opened" are the options the frames were tracked with, "edited" those of the sliders (the
// current frame is re-run with them on reopening). Keys left out keep their defaults.

#include "lineloc/app/gui/gui_layout.h"
#include "lineloc/app/gui/gui_scenes.h"
#include "lineloc/app/track_inputs.h"
#include "lineloc/core/status.h"
#include "lineloc/core/tracking/tracker.h"
#include "lineloc/render/view.h"

#include <Eigen/Core>

#include <filesystem>

namespace lineloc::app::gui {

inline constexpr int kGuiSessionVersion = 1;

struct GuiSession {
  TrackArgs inputs;  // the input flags (paths absolute)
  core::TrackerOptions opened, edited;
  int frame = 0;
  int width = 1600, height = 900;  // window, screen units
  LayoutRatios layout;
  float image_zoom = 1.0f;
  Eigen::Vector2f image_centre = {-1.0f, -1.0f};
  bool loupe = false;
  render::OrbitCamera orbit;
  ViewToggles toggles;
};

// The tracker's options as the session's "options" objects write them (JSON text).
std::string TrackerOptionsJson(const core::TrackerOptions& options);
// JSON text of a session (the format above).
std::string GuiSessionJson(const GuiSession& session);
// Writes it atomically (`FILE.tmp`, then rename).
[[nodiscard]] core::Status WriteGuiSession(const std::filesystem::path& path,
                                           const GuiSession& session);
// Reads a session; errors name the file, the line (JSON syntax) or the key, and what was
// expected. `*session` is only changed on success.
[[nodiscard]] core::Status ReadGuiSession(const std::filesystem::path& path, GuiSession* session);

}  // namespace lineloc::app::gui
