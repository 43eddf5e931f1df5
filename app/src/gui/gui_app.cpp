#include "lineloc/app/gui/gui_app.h"

#include "lineloc/app/command.h"
#include "lineloc/app/png_output.h"
#include "lineloc/app/scene_builder.h"
#include "lineloc/core/projection.h"

#include "gui_app_internal.h"
#include "gui_script_player.h"
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <utility>

namespace lineloc::app::gui {

GuiApp::GuiApp(TrackInputs inputs, const GuiOptions& options)
    : session_(std::move(inputs)), options_(options) {
  panel_.edited = session_.options();
  panel_.labelling = options.labelling;
}

bool GuiApp::Init(std::string* error) {
  render::GuiPlatformOptions platform_options;
  platform_options.backend = core::NameOf(kGuiBackendNames, options_.backend);
  platform_options.wants_window = options_.frames == 0 && options_.screenshot.empty();
  platform_options.width = options_.width;
  platform_options.height = options_.height;
  platform_options.title = "lineloc";
  platform_ = render::GuiPlatform::Create(platform_options, error);
  if (!platform_) return false;
  ImGui::StyleColorsDark();
  return CreateViews(error);
}

bool GuiApp::CreateViews(std::string* error) {
  const core::Camera& camera = session_.inputs().dataset.camera();
  image_pane_.renderer = render::Renderer::Create(camera.width, camera.height, error);
  map_pane_.renderer = render::Renderer::Create(640, 400, error);
  ui_target_ = render::Renderer::Create(options_.width, options_.height, error);
  if (!image_pane_.renderer || !map_pane_.renderer || !ui_target_) return false;
  const Eigen::AlignedBox3d box = session_.inputs().map.Bounds();
  orbit_.Frame(box.min(), box.max());
  labelling_ = std::make_unique<LabellingUi>(session_, options_.pairs_path);
  if (options_.cloud) {
    labelling_->SetCloud(options_.cloud);
    cloud_draw_.points = options_.cloud->points;
    cloud_draw_.color = {150, 150, 160, 255};
    cloud_draw_.size_px = 2;
    cloud_draw_.pick = render::PickKind::kPoint;
  }
  std::string note;
  const core::Status pairs = labelling_->Load(&note);
  if (!pairs.ok()) ReportInputError(pairs);
  if (!note.empty()) panel_.message = note;
  const core::Status status = session_.GoTo(options_.start_frame);
  if (!status.ok()) ReportInputError(status);
  if (options_.session) RestoreSession(*options_.session);
  if (!options_.startup_message.empty()) panel_.message = options_.startup_message;
  return true;
}

// The frame is tracked with the options the session was opened with, then re-run with the
// sliders' (a pure function of both, so the result is the one that was saved).
void GuiApp::RestoreSession(const GuiSession& s) {
  const core::Status status = session_.GoTo(s.frame);
  if (!status.ok()) panel_.message = status.message();
  panel_.edited = s.edited;
  std::string error;
  if (panel_.edited.IsValid(&error)) {
    session_.Rerun(panel_.edited);
  } else {
    panel_.message = "session options: " + error;
  }
  panel_.toggles = s.toggles;
  ratios_ = s.layout;
  viewport_.zoom = s.image_zoom;
  viewport_.centre = s.image_centre;
  loupe_ = s.loupe;
  orbit_ = s.orbit;
  scenes_dirty_ = true;
}

GuiSession GuiApp::CurrentSession() const {
  GuiSession s;
  s.inputs = options_.track_args;
  s.opened = session_.inputs().options;
  s.edited = panel_.edited;
  s.frame = std::max(0, session_.current());
  const ImGuiIO& io = ImGui::GetIO();
  s.width = static_cast<int>(io.DisplaySize.x);
  s.height = static_cast<int>(io.DisplaySize.y);
  s.layout = ratios_;
  s.image_zoom = viewport_.zoom;
  s.image_centre = viewport_.centre;
  s.loupe = loupe_;
  s.orbit = orbit_;
  s.toggles = panel_.toggles;
  s.toggles.labelling = false;
  return s;
}

void GuiApp::SaveSession() {
  const core::Status status = WriteGuiSession(options_.session_path, CurrentSession());
  panel_.message = status.ok() ? "saved session " + options_.session_path : status.message();
}

// Shown in the side panel and printed on stderr (file:line: expectation); the GUI exits 2.
void GuiApp::ReportInputError(const core::Status& status) {
  panel_.message = status.message();
  std::fprintf(stderr, "lineloc: error: %s\n", status.message().c_str());
  input_error_ = true;
}

void GuiApp::LoadFrameImage(int k) {
  if (k == frame_image_index_) return;
  frame_image_index_ = k;
  frame_image_ = render::Image();
  const TrackInputs& inputs = session_.inputs();
  if (k < 0 || k >= static_cast<int>(inputs.frames.size()) || !inputs.images ||
      !inputs.images->Has(k)) {
    return;
  }
  const core::Camera& camera = inputs.dataset.camera();
  core::Status status;
  if (!inputs.frames[k].image_path.empty()) {  // a file: keep its colours
    status = LoadUndistortedImage(inputs.frames[k].image_path, camera, &frame_image_);
  } else {  // a bag message
    core::GrayImage grey;
    status = inputs.images->Read(k, &grey);
    if (status.ok()) {
      status = UndistortedImage(grey, inputs.images->Describe(k), camera, &frame_image_);
    }
  }
  if (!status.ok()) ReportInputError(status);
}

void GuiApp::RefreshScenes() {
  const int k = session_.current();
  if (labelling_->TakeDirty()) scenes_dirty_ = true;
  if (!scenes_dirty_ && k == scene_frame_) return;
  LoadFrameImage(k);
  render::Scene image_scene = BuildImageViewScene(
      session_, k, frame_image_, panel_.toggles, what_if_.result_a ? &*what_if_.result_a : nullptr);
  labelling_->AddImageOverlay(session_, &image_scene.overlay);
  image_overlay_ = image_scene.overlay;
  shown_.caption = FrameCaption(session_, k);
  if (const core::FrameResult* result = session_.Result(k)) {
    const std::string scrub = ScrubText(result->trace, panel_.toggles);
    if (!scrub.empty()) shown_.caption += "  |  " + scrub;
  }
  image_pane_.renderer->SetScene(image_scene);
  render::Scene map_scene = BuildMapViewScene(session_, k, panel_.toggles);
  shown_.map_line_colors =
      map_scene.segments.empty() ? std::vector<render::Rgba>() : map_scene.segments.front().colors;
  shown_.map_frustums = static_cast<int>(map_scene.frustums.size());
  shown_.tracked_scalars = 0;
  for (const render::Polyline& p : map_scene.polylines)
    shown_.tracked_scalars = std::max(shown_.tracked_scalars, static_cast<int>(p.scalars.size()));
  // The cloud before the labelling's markers: a marker over a cloud point at the same depth
  // leaves that point's id in the ID buffer (the splat keeps the earlier point on a tie).
  if (!cloud_draw_.points.empty()) map_scene.clouds.push_back(cloud_draw_);
  labelling_->AddMapScene(&map_scene);
  if (options_.map_extras) {
    const render::Scene& extras = *options_.map_extras;
    map_scene.clouds.insert(map_scene.clouds.end(), extras.clouds.begin(), extras.clouds.end());
    map_scene.segments.insert(map_scene.segments.end(), extras.segments.begin(),
                              extras.segments.end());
  }
  map_pane_.renderer->SetScene(map_scene);
  image_pane_.dirty = map_pane_.dirty = true;
  scenes_dirty_ = false;
  scene_frame_ = k;
}

void GuiApp::Apply(const UiActions& actions) {
  if (actions.reset_options) {
    panel_.edited = session_.inputs().options;
    session_.Rerun(panel_.edited);
    scenes_dirty_ = true;
  }
  if (actions.rerun) {
    std::string error;
    if (panel_.edited.IsValid(&error)) {
      session_.Rerun(panel_.edited);
      scenes_dirty_ = true;
    } else {
      panel_.message = error;
    }
  }
  if (actions.goto_frame && *actions.goto_frame != session_.current()) {
    const core::Status status = session_.GoTo(*actions.goto_frame);
    if (!status.ok()) {
      ReportInputError(status);
      panel_.playing = false;
    }
    panel_.toggles.scrub_step = -1;  // a new frame starts at its result
    scenes_dirty_ = true;
  }
  ApplyPnp(actions);
  ApplyWhatIf(actions);
  if (actions.frame_map_view) {
    const Eigen::AlignedBox3d box = session_.inputs().map.Bounds();
    orbit_.Frame(box.min(), box.max());
    map_pane_.dirty = true;
  }
  if (actions.top_down) {
    orbit_.SetTopDown();
    map_pane_.dirty = true;
  }
  if (actions.save_session) SaveSession();
  if (actions.reset_layout) {
    ratios_ = LayoutRatios();
    viewport_ = ImageViewport();
  }
}

void GuiApp::ApplyPnp(const UiActions& actions) {
  core::Status status;
  if (const auto map_from_body = labelling_->Apply(session_, actions.labelling)) {
    status = session_.Reinitialize(*map_from_body);
    scenes_dirty_ = true;
  }
  const int k = session_.current();
  if (actions.register_frame && session_.Result(k)) {
    // A registration that the detected lines do not support is reported, not used.
    core::Rigid3d map_from_body = session_.Result(k)->map_from_body;
    std::string report;
    status = RegisterBodyPose(session_.inputs(), *session_.Input(k), &map_from_body, &report);
    const core::PoseVerification check = core::VerifyPoseWithLines(
        session_.inputs().map, session_.inputs().dataset.camera(), session_.Input(k)->lines,
        core::CamFromMap(map_from_body, session_.inputs().dataset.body_from_cam()),
        labelling_->labeller().options());
    if (status.ok() && check.verified) status = session_.Reinitialize(map_from_body);
    panel_.message = !status.ok() ? status.message()
                     : check.verified
                         ? "registered: " + report + "; " + check.BriefReport()
                         : "registration NOT used: " + check.BriefReport() + " (" + report + ")";
    scenes_dirty_ = true;
  }
  if (!status.ok()) panel_.message = status.message();
}

void GuiApp::ApplyWhatIf(const UiActions& actions) {
  if (actions.pin_a) what_if_ = WhatIf{panel_.edited, -1, std::nullopt};
  if (actions.keep_a && what_if_.a) {
    panel_.edited = *what_if_.a;
    session_.Rerun(panel_.edited);
    scenes_dirty_ = true;
  }
  if (actions.keep_a || actions.keep_b) what_if_ = WhatIf();
  if (what_if_.a && what_if_.frame != session_.current()) {
    what_if_.result_a = session_.TryOptions(*what_if_.a);
    what_if_.frame = session_.current();
    scenes_dirty_ = true;
  }
}

// Keys act unless a text field has the keyboard. ImGui 1.86 numbers keys by the platform's
// codes, so named keys go through GetKeyIndex (a bare ImGuiKey_* only works headless).
void GuiApp::HandleKeys() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  const int k = session_.current();
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_LeftArrow))) pending_.goto_frame = k - 1;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow))) pending_.goto_frame = k + 1;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space), false)) {
    panel_.playing = !panel_.playing;
  }
  if (ImGui::IsKeyPressed(render::kRawKeyF1, false)) help_open_ = !help_open_;
  for (const ImWchar c : io.InputQueueCharacters) {
    if (c == '?') help_open_ = !help_open_;
    if (c == '[' || c == ']') StepScrubber(session_, c == ']' ? 1 : -1, &panel_.toggles);
  }
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) help_open_ = false;
}

std::vector<std::uint64_t> GuiApp::RenderViews() {
  std::vector<std::uint64_t> rendered;
  for (ViewPane* pane : {&image_pane_, &map_pane_}) {
    if (!pane->dirty) continue;
    const render::ViewCamera view =
        pane == &map_pane_ ? orbit_.View(pane->renderer->width(), pane->renderer->height())
                           : render::ViewCamera();
    if (pane == &map_pane_) {
      // A moving camera sees a level of detail, the still one every point (see Frame).
      map_lod_ = map_moving_ && !options_.naive_redraw &&
                 (options_.moving_points > 0 || options_.moving_lines > 0);
      pane->renderer->SetPointBudget(map_lod_ ? options_.moving_points : 0);
      pane->renderer->SetLineBudget(map_lod_ ? options_.moving_lines : 0);
    }
    pane->renderer->Render(view);
    pane->dirty = false;
    rendered.push_back(pane->renderer->ColorTexture());
  }
  return rendered;
}

// Was anything moving this frame (input, a changed scene, play)? Then render on; else sleep.
double GuiApp::IdleWait() const { return panel_.playing || settle_frames_ > 0 ? 0.0 : 2.0; }

void GuiApp::Frame(const render::ScriptedInput* scripted) {
  // First what the last frame asked for, so the panels and the views below show one state.
  const UiActions actions = std::exchange(pending_, UiActions());
  if (options_.naive_redraw) scenes_dirty_ = true;
  const bool acted = !(actions == UiActions());
  Apply(actions);
  if (panel_.playing) {
    if (session_.current() + 1 < session_.frame_count()) {
      UiActions next;
      next.goto_frame = session_.current() + 1;
      Apply(next);
    } else {
      panel_.playing = false;
    }
  }
  const bool rebuilt = scenes_dirty_ || session_.current() != scene_frame_;
  RefreshScenes();
  platform_->NewFrame(scripted);
  ImGui::NewFrame();
  panel_.widgets.clear();
  const ImGuiIO& io = ImGui::GetIO();
  const GuiLayout layout = ComputeLayout(io.DisplaySize.x, io.DisplaySize.y, ratios_,
                                         ImGui::GetTextLineHeightWithSpacing(),
                                         panel_.labelling ? kLabellingSidePx : 320.0f);
  shown_.layout = layout;
  panel_.toggles.labelling = panel_.labelling;
  const ViewToggles before = panel_.toggles;
  map_moving_ = false;
  shown_.windows.clear();
  shown_.overflow_px = 0;
  HandleKeys();
  DrawSidePanel(layout);
  DrawImageWindow(layout.image);
  DrawMapWindow(layout.map);
  DrawTimeline(layout.timeline);
  DrawStatusBar(layout.status);
  DrawSplitters(layout);
  DrawHelp();
  if (panel_.labelling) labelling_->ReadKeys(&pending_.labelling);
  ImGui::Render();
  if (!(before == panel_.toggles)) scenes_dirty_ = true;
  RefreshScenes();                                       // selections made by clicks this frame
  if (map_lod_ && !map_moving_) map_pane_.dirty = true;  // stopped: draw the full detail
  const std::vector<std::uint64_t> rendered = RenderViews();
  const bool drew_views = !rendered.empty();
  shown_.view_frame = scene_frame_;
  if (shown_.panel_frame != shown_.view_frame) ++shown_.stale_frames;
  int fb_w = options_.width, fb_h = options_.height;
  platform_->FramebufferSize(&fb_w, &fb_h);
  std::string error;
  if (ui_target_->width() != fb_w || ui_target_->height() != fb_h) {
    if (!ui_target_->Resize(fb_w, fb_h, &error)) panel_.message = error;
  }
  // Only what changed is composited again (the naive loop: everything).
  shown_.redrawn = platform_->Present(ui_target_.get(), rendered, options_.naive_redraw);
  shown_.redrawn_total_px += shown_.redrawn.area();
  const bool input = io.MouseDelta.x != 0 || io.MouseDelta.y != 0 || io.MouseWheel != 0 ||
                     ImGui::IsAnyMouseDown() ||
                     ImGui::IsKeyDown(ImGui::GetKeyIndex(ImGuiKey_Space)) ||
                     !io.InputQueueCharacters.empty();
  const bool changed = acted || rebuilt || drew_views || input || !(pending_ == UiActions());
  settle_frames_ = changed ? 3 : std::max(0, settle_frames_ - 1);
}

bool GuiApp::WriteScreenshot(const std::string& path) {
  const core::Status status = WritePngAtomic(path, ui_target_->ReadColor());
  if (!status.ok()) {
    std::fprintf(stderr, "lineloc: error: %s\n", status.message().c_str());
    return false;
  }
  std::printf("wrote %s (%dx%d, GUI at frame %d)\n", path.c_str(), ui_target_->width(),
              ui_target_->height(), session_.current());
  return true;
}

GuiProbe GuiApp::Probe(int frame) const {
  GuiProbe probe;
  probe.frame = frame;
  probe.session = &session_;
  probe.labelling = labelling_.get();
  probe.screen_from_image = [this](const Eigen::Vector2d& px) -> std::optional<Eigen::Vector2f> {
    if (image_pane_.item_size.x <= 0) return std::nullopt;
    const ImVec2 s = image_pane_.ScreenOf(px.cast<float>() + Eigen::Vector2f(0.5f, 0.5f));
    return Eigen::Vector2f(s.x, s.y);
  };
  probe.screen_from_map =
      [this](const Eigen::Vector3d& p_in_map) -> std::optional<Eigen::Vector2f> {
    const ViewPane& pane = map_pane_;
    if (pane.item_size.x <= 0) return std::nullopt;
    const render::ViewCamera view = orbit_.View(pane.renderer->width(), pane.renderer->height());
    const Eigen::Vector3d p = view.cam_from_world * p_in_map;
    if (p.z() <= view.near_m) return std::nullopt;
    const double u = view.intrinsics.fx * p.x() / p.z() + view.intrinsics.cx;
    const double v = view.intrinsics.fy * p.y() / p.z() + view.intrinsics.cy;
    if (u < 0 || v < 0 || u >= pane.renderer->width() || v >= pane.renderer->height()) {
      return std::nullopt;
    }
    const ImVec2 s = pane.ScreenOf(Eigen::Vector2f(u + 0.5, v + 0.5));
    return Eigen::Vector2f(s.x, s.y);
  };
  return probe;
}

// One loop for both platforms: a window runs until closed (or --frames), headless a fixed
// number of frames; a script runs to its end. Idle in a window, the loop sleeps in WaitEvents.
int GuiApp::Run() {
  std::string error;
  if (!Init(&error)) {
    std::fprintf(stderr, "lineloc: error: cannot start the GUI: %s\n", error.c_str());
    return 1;
  }
  const bool window = platform_->interactive();
  if (!window && options_.screenshot.empty() && !options_.script && !options_.script_file) {
    std::printf(
        "no display: the GUI runs headless (OSMesa); add --screenshot FILE.png to see it\n");
  }
  std::unique_ptr<ScriptPlayer> player;
  if (options_.script_file) player = std::make_unique<ScriptPlayer>(this, &*options_.script_file);
  const int frames = window || player ? options_.frames : std::max(2, options_.frames);
  for (int i = 0; !platform_->ShouldClose() && (frames == 0 || i < frames); ++i) {
    render::ScriptedInput input;
    const render::ScriptedInput* scripted = nullptr;
    if (player) {
      const std::optional<render::ScriptedInput> next = player->Next();
      if (!next) break;
      input = *next;
      scripted = &input;
    } else if (options_.script) {
      input = options_.script(Probe(i));
      scripted = &input;
    }
    Frame(scripted);
    platform_->WaitEvents(scripted ? 0.0 : IdleWait());
  }
  if (options_.save_session_at_end) SaveSession();
  if (player && !player->ok()) return 1;
  if (!options_.screenshot.empty() && !WriteScreenshot(options_.screenshot)) return 1;
  return input_error_ ? kExitBadInput : kExitOk;
}

int RunGui(TrackInputs inputs, const GuiOptions& options) {
  GuiApp app(std::move(inputs), options);
  return app.Run();
}

}  // namespace lineloc::app::gui
