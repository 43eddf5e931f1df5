#pragma once

// The GUI application's private parts, shared by gui_app.cpp (frame loop, actions), gui_views.cpp
// (image and map views, splitters, timeline, status bar) and gui_script_player.cpp (scripts and
// the state they assert on).

#include "lineloc/app/gui/debug_session.h"
#include "lineloc/app/gui/gui_app.h"
#include "lineloc/app/gui/gui_layout.h"
#include "lineloc/app/gui/gui_script.h"
#include "lineloc/app/gui/panels.h"
#include "lineloc/render/gui_platform.h"
#include "lineloc/render/renderer.h"
#include "lineloc/render/view.h"

#include <imgui.h>

#include <map>
#include <memory>
#include <optional>
#include <string>

namespace lineloc::app::gui {

// A tile of the layout: placed every frame, never moved or resized by a drag.
inline constexpr ImGuiWindowFlags kTile =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
    ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;
// Puts the next window at `r`.
inline void Place(const Rect& r) {
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(r.w, r.h), ImGuiCond_Always);
}

// The image view's zoom and pan: the visible part of the image is the rectangle of size
// (width, height) / zoom centred on `centre` (image pixels), kept inside the image.
struct ImageViewport {
  float zoom = 1.0f;                        // 1: the whole image fits the pane
  Eigen::Vector2f centre = {-1.0f, -1.0f};  // -1: the image centre
};

// One 3D/2D view rendered offscreen and shown in ImGui as a texture.
struct ViewPane {
  std::unique_ptr<render::Renderer> renderer;
  bool dirty = true;
  ImVec2 item_min, item_size;               // where the texture was drawn last frame, screen units
  ImVec2 uv_min = {0, 0}, uv_max = {1, 1};  // the part of the texture shown (image zoom)

  bool Resize(int width, int height, std::string* error) {
    if (renderer->width() == width && renderer->height() == height) return true;
    dirty = true;
    return renderer->Resize(width, height, error);
  }
  // Renderer pixel (fractional) under a screen point, if it is over the pane.
  std::optional<Eigen::Vector2f> PixelAt(const ImVec2& screen) const;
  // Screen point of a renderer pixel (fractional; +0.5 for a pixel's centre).
  ImVec2 ScreenOf(const Eigen::Vector2f& pixel) const;
};

// What a frame showed, for scripts and the stale-numbers check.
struct ShownState {
  int panel_frame = -1;                  // frame the side panel's numbers were of
  int view_frame = -1;                   // frame the image view's scene was built for
  int stale_frames = 0;                  // frames where the two differed
  std::map<std::string, Rect> windows;   // actual ImGui window boxes by role
  std::map<std::string, bool> sections;  // side panel sections: open or collapsed
  GuiLayout layout;                      // where the tiles should be this frame
  float overflow_px = 0;                 // widest horizontal content overflow of any window
  std::string overflow_role;             // a window that overflowed
  int inspector_rows = 0;                // candidate rows the inspector can show at once
  std::string caption;                   // the image view's caption
  std::optional<Eigen::Vector2f> hover_image_px;  // image pixel under the mouse
  std::vector<render::Rgba> map_line_colors;      // the map view's line map, as drawn
  int map_frustums = 0;                           // cameras drawn in the map view
  int tracked_scalars = 0;                        // per-pose scalars of the tracked trajectory
  render::PixelRect redrawn;    // the GUI pixels composited again this frame (the rest were kept)
  double redrawn_total_px = 0;  // the sum of redrawn's areas over all frames so far
};

class GuiApp {
 public:
  GuiApp(TrackInputs inputs, const GuiOptions& options);
  int Run();

 private:
  friend class ScriptPlayer;
  bool Init(std::string* error);
  bool CreateViews(std::string* error);
  // One GUI frame: apply what the last frame asked for, draw, render the views, present.
  void Frame(const render::ScriptedInput* scripted);
  void HandleKeys();
  void DrawSidePanel(const GuiLayout& layout);
  void DrawImageWindow(const Rect& rect);
  void DrawMapWindow(const Rect& rect);
  void DrawSplitters(const GuiLayout& layout);
  void DrawTimeline(const Rect& rect);
  void DrawStatusBar(const Rect& rect);
  void DrawHelp();
  void DrawImageLoupe();
  void RecordWindow(const std::string& role);
  void Apply(const UiActions& actions);
  void ApplyPnp(const UiActions& actions);
  // Pins, keeps or refreshes the what-if comparison (A re-run on a new frame).
  void ApplyWhatIf(const UiActions& actions);
  void RefreshScenes();
  // Renders the dirty views; returns the colour textures drawn again (for the compositor).
  std::vector<std::uint64_t> RenderViews();
  void LoadFrameImage(int k);
  void HandleImageClick(const Eigen::Vector2i& px);
  void HandleImageZoom();
  void HandleMapInput();
  void HandleMapCloudPick(const Eigen::Vector2f& px, bool clicked);
  bool WriteScreenshot(const std::string& path);
  void ReportInputError(const core::Status& status);
  // Sessions (gui_session.h): restore after the views exist; save writes options_.session_path.
  void RestoreSession(const GuiSession& session);
  GuiSession CurrentSession() const;
  void SaveSession();
  GuiProbe Probe(int frame) const;
  // Seconds the loop may sleep waiting for events after this frame (0: render the next now).
  double IdleWait() const;

  DebugSession session_;
  GuiOptions options_;
  PanelState panel_;
  UiActions pending_;  // asked for during a frame, applied at the start of the next
  LayoutRatios ratios_;
  ImageViewport viewport_;
  ShownState shown_;
  WhatIf what_if_;
  bool help_open_ = false;
  bool loupe_ = false;
  int settle_frames_ = 3;    // frames still to render before the loop may sleep
  bool map_moving_ = false;  // the map camera moved this frame (drag, wheel)
  bool map_lod_ = false;     // the map view shows the moving level of detail
  // Owns the GL and ImGui contexts: declared before every GL object so it is destroyed after.
  std::unique_ptr<render::GuiPlatform> platform_;
  ViewPane image_pane_, map_pane_;
  std::unique_ptr<LabellingUi> labelling_;
  std::unique_ptr<render::Renderer> ui_target_;
  render::OrbitCamera orbit_;
  render::Image frame_image_;
  render::Overlay2d image_overlay_;  // the image view's overlay as last built (script targets)
  render::PointCloud cloud_draw_;    // --cloud as drawn in the map view (pickable: kPoint)
  int frame_image_index_ = -1;
  int scene_frame_ = -2;  // the frame the views' scenes were built for
  bool scenes_dirty_ = true;
  bool input_error_ = false;  // an input could not be read: reported, and the exit status is 2
};

}  // namespace lineloc::app::gui
