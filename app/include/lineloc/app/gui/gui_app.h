#pragma once

#include "lineloc/app/gui/gui_script.h"
#include "lineloc/app/gui/gui_session.h"
#include "lineloc/app/track_inputs.h"
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/options.h"
#include "lineloc/core/status.h"
#include "lineloc/render/imgui_renderer.h"
#include "lineloc/render/scene.h"

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace lineloc::app::gui {

class DebugSession;
class LabellingUi;

// What a scripted (headless) run can see of the GUI to decide its next input: where an image
// pixel of the camera view is on screen, and the session's state.
struct GuiProbe {
  int frame = 0;  // GUI frames run so far
  const DebugSession* session = nullptr;
  const LabellingUi* labelling = nullptr;  // the labelling panel's model and last solve
  // Screen position of an (undistorted) camera-image pixel; nullopt before the view is laid out.
  std::function<std::optional<Eigen::Vector2f>(const Eigen::Vector2d& image_px)> screen_from_image;
  // Screen position of a map point in the map view; nullopt when it is not in view.
  std::function<std::optional<Eigen::Vector2f>(const Eigen::Vector3d& p_in_map)> screen_from_map;
};
using GuiScript = std::function<render::ScriptedInput(const GuiProbe& probe)>;

// Where the GUI draws: kAuto is a GLFW window when there is a display (and neither --frames nor
// --screenshot is given), else headless (OSMesa).
enum class GuiBackend { kAuto, kGlfw, kOsmesa };
inline constexpr core::EnumName<GuiBackend> kGuiBackendNames[] = {
    {GuiBackend::kAuto, "auto"}, {GuiBackend::kGlfw, "glfw"}, {GuiBackend::kOsmesa, "osmesa"}};

struct GuiOptions {
  GuiBackend backend = GuiBackend::kAuto;
  int width = 1600, height = 900;  // window or screenshot size, pixels
  int start_frame = 0;             // frame tracked and shown first
  // Headless: GUI frames to render before the screenshot; window: 0 = until closed, else quit
  // after that many frames (smoke tests). With a script: 0 = until the script ends.
  int frames = 0;
  std::string screenshot;  // PNG of the whole GUI after the last frame (any backend)
  // Labelled 2D-3D pairs: read at start when the file exists, rewritten (atomically) after every
  // change, so nothing labelled is lost.
  std::string pairs_path = "lineloc_pairs.json";
  bool labelling = false;  // start with pair labelling on
  GuiScript script;        // the input of every GUI frame (tests), headless or in a window
  // `--script FILE`, parsed: run to its end, then quit; exit 1 when an assert failed.
  std::optional<GuiScriptFile> script_file;
  TrackArgs track_args;  // the input flags, for saved sessions
  // `--session FILE`, read: the state to restore after the inputs are open.
  std::optional<GuiSession> session;
  // Where "save session" writes; with --save-session also written when the GUI ends.
  std::string session_path = "lineloc_session.json";
  bool save_session_at_end = false;
  std::string startup_message;  // shown in the status bar at start (e.g. a bad session file)
  // `--cloud FILE`: the point cloud the map was made from, drawn in the map view; with it the
  // labelling's pick mode "cloud point" (C) takes a cloud point as a pair's 3D side.
  std::shared_ptr<const core::PointCloud> cloud;
  // Drawn in the map view besides the map (e.g. a LiDAR cloud; `lineloc-bench gui`).
  std::shared_ptr<const render::Scene> map_extras;
  // Level of detail: while the map view's camera moves, at most about this many cloud points
  // (a stratified subset); the first frame after it stops draws them all. 0: always all.
  size_t moving_points = 200000;
  // Likewise segments of each large segment set (over 4096, e.g. a cloud's extracted lines; a
  // spread subset): at most this many while moving. 0: always all.
  size_t moving_lines = 3000;
  // The naive baseline of `lineloc-bench gui`: every frame rebuilds and re-uploads both views'
  // scenes and renders both, instead of only what changed.
  bool naive_redraw = false;
};

// Runs the debugger on the inputs; returns a process exit code. Errors inside (a frame that
// fails to load) are shown in the GUI, which keeps running.
int RunGui(TrackInputs inputs, const GuiOptions& options);

}  // namespace lineloc::app::gui
