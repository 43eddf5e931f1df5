#include "lineloc/app/gui/gui_app.h"

#include "lineloc/app/gui/debug_session.h"
#include "lineloc/app/gui/panels.h"
#include "lineloc/app/png_output.h"
#include "lineloc/app/scene_builder.h"
#include "lineloc/core/projection.h"
#include "lineloc/render/gui_platform.h"
#include "lineloc/render/renderer.h"

#include <imgui.h>

#include <cstdint>
#include <cstdio>

namespace lineloc::app::gui {
namespace {

constexpr float kPanelWidth = 430.0f;

// One 3D/2D view rendered offscreen and shown in ImGui as a texture.
struct ViewPane {
  std::unique_ptr<render::Renderer> renderer;
  bool dirty = true;
  ImVec2 item_min, item_size;  // where the texture was drawn last frame, screen pixels

  // Shows the renderer's colour target (GL rows run bottom-up, hence the flipped v).
  void Image(const ImVec2& size) const {
    ImGui::Image(reinterpret_cast<void*>(static_cast<std::intptr_t>(renderer->ColorTexture())),
                 size, ImVec2(0, 1), ImVec2(1, 0));
  }
  bool Resize(int width, int height, std::string* error) {
    if (renderer->width() == width && renderer->height() == height) return true;
    dirty = true;
    return renderer->Resize(width, height, error);
  }
  // Pixel of the renderer under the mouse, if the mouse is over the pane.
  std::optional<Eigen::Vector2i> MousePixel() const {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const float u = (m.x - item_min.x) / item_size.x, v = (m.y - item_min.y) / item_size.y;
    if (item_size.x <= 0 || u < 0 || v < 0 || u >= 1 || v >= 1) return std::nullopt;
    return Eigen::Vector2i(static_cast<int>(u * renderer->width()),
                           static_cast<int>(v * renderer->height()));
  }
};

class GuiApp {
 public:
  GuiApp(TrackInputs inputs, const GuiOptions& options)
      : session_(std::move(inputs)), options_(options) {
    panel_.edited = session_.options();
    panel_.labelling = options.labelling;
  }

  int Run();

 private:
  bool Init(std::string* error);
  bool CreateViews(std::string* error);
  void Frame(const render::ScriptedInput* scripted);
  GuiProbe Probe(int frame) const;
  void DrawImageWindow();
  void DrawMapWindow();
  void Apply(const UiActions& actions);
  void RefreshScenes();
  void LoadFrameImage(int k);
  void HandleImageClick(const Eigen::Vector2i& px);
  void ApplyPnp(const UiActions& actions);
  bool WriteScreenshot();

  DebugSession session_;
  GuiOptions options_;
  PanelState panel_;
  // Owns the GL and ImGui contexts: declared before every GL object so it is destroyed after.
  std::unique_ptr<render::GuiPlatform> platform_;
  ViewPane image_pane_, map_pane_;
  std::unique_ptr<PairLabeller> labeller_;
  std::unique_ptr<render::Renderer> ui_target_;
  render::OrbitCamera orbit_;
  render::Image frame_image_;
  int frame_image_index_ = -1;
  int scene_frame_ = -2;  // the frame the views' scenes were built for
  bool scenes_dirty_ = true;
};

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
  labeller_ = std::make_unique<PairLabeller>(session_.inputs().map, camera, options_.pairs_path,
                                             session_.inputs().map_path.filename().string());
  core::Status status = labeller_->Load();
  if (!status.ok()) panel_.message = status.message();
  status = session_.GoTo(options_.start_frame);
  if (!status.ok()) panel_.message = status.message();
  return true;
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
  if (!status.ok()) panel_.message = status.message();
}

void GuiApp::RefreshScenes() {
  const int k = session_.current();
  if (!scenes_dirty_ && k == scene_frame_) return;
  LoadFrameImage(k);
  render::Scene image_scene = BuildImageViewScene(session_, k, frame_image_, panel_.toggles);
  if (const core::FrameResult* result = session_.Result(k)) {
    AddLabelledPairs(*labeller_, result->cam_from_map, &image_scene.overlay);
  }
  image_pane_.renderer->SetScene(image_scene);
  map_pane_.renderer->SetScene(BuildMapViewScene(session_, k, panel_.toggles));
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
      panel_.message = status.message();
      panel_.playing = false;
    }
    scenes_dirty_ = true;
  }
  ApplyPnp(actions);
  if (actions.frame_map_view) {
    const Eigen::AlignedBox3d box = session_.inputs().map.Bounds();
    orbit_.Frame(box.min(), box.max());
    map_pane_.dirty = true;
  }
  if (actions.top_down) {
    orbit_.SetTopDown();
    map_pane_.dirty = true;
  }
}

void GuiApp::ApplyPnp(const UiActions& actions) {
  core::Status status;
  if (actions.undo_pair) status = labeller_->RemoveLast();
  if (actions.solve_pnp || actions.use_pnp_pose) {
    core::Rigid3d cam_from_map;
    core::PnpSummary summary;
    status = labeller_->Solve(&cam_from_map, &summary);
    panel_.pnp_report = status.ok() ? summary.BriefReport() : status.message();
    if (status.ok() && actions.use_pnp_pose) {
      const core::Rigid3d map_from_body =
          core::MapFromBody(cam_from_map, session_.inputs().dataset.body_from_cam());
      status = session_.Reinitialize(map_from_body);
    }
  }
  const int k = session_.current();
  if (actions.register_frame && session_.Result(k)) {
    core::Rigid3d map_from_body = session_.Result(k)->map_from_body;
    std::string report;
    status = RegisterBodyPose(session_.inputs(), *session_.Input(k), &map_from_body, &report);
    if (status.ok()) status = session_.Reinitialize(map_from_body);
    panel_.message = status.ok() ? "registered: " + report : status.message();
  }
  if (!status.ok()) panel_.message = status.message();
  if (actions.undo_pair || actions.solve_pnp || actions.use_pnp_pose || actions.register_frame) {
    scenes_dirty_ = true;
  }
}

// Labelling: a click on a map line picks its nearer end; the next click places that point.
// Otherwise a click selects the 2D or map line under the cursor.
void GuiApp::HandleImageClick(const Eigen::Vector2i& px) {
  const auto pick = image_pane_.renderer->Pick(px.x(), px.y(), 4);
  const core::FrameResult* result = session_.Result(session_.current());
  scenes_dirty_ = true;
  if (panel_.labelling && labeller_->pending()) {
    const double time_s = result ? result->trace.time_s : 0.0;
    const core::Status status = labeller_->PlacePixel(px.cast<double>(), time_s);
    if (!status.ok()) panel_.message = status.message();
    return;
  }
  if (!pick) return;
  if (pick->index < kMapPickOffset) {
    panel_.toggles.selected_line2d = static_cast<int>(pick->index);
    return;
  }
  const int map_id = static_cast<int>(pick->index - kMapPickOffset);
  panel_.toggles.selected_map_id = map_id;
  if (!panel_.labelling || !result || map_id >= static_cast<int>(session_.inputs().map.size()))
    return;
  // The end whose projection at the current pose lies nearer to the click.
  const core::Segment3d& s = session_.inputs().map.segments[map_id];
  const core::Camera& camera = session_.inputs().dataset.camera();
  auto pixel_distance = [&](const Eigen::Vector3d& p) {
    const auto q = core::ProjectPoint(camera, result->cam_from_map, p);
    return q ? (*q - px.cast<double>()).norm() : 1e9;
  };
  labeller_->PickMapLineEnd(map_id, pixel_distance(s.p1) <= pixel_distance(s.p2) ? s.p1 : s.p2);
}

void GuiApp::DrawImageWindow() {
  const ImGuiIO& io = ImGui::GetIO();
  const ImGuiCond cond = ImGuiCond_Always;  // the layout follows the window every frame
  const float right_w = io.DisplaySize.x - kPanelWidth;
  ImGui::SetNextWindowPos(ImVec2(kPanelWidth, 0), cond);
  ImGui::SetNextWindowSize(ImVec2(right_w, io.DisplaySize.y * 0.55f), cond);
  ImGui::Begin("camera image: 2D lines and map lines at the result");
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float aspect =
      static_cast<float>(image_pane_.renderer->width()) / image_pane_.renderer->height();
  const float w = std::max(16.0f, std::min(avail.x, avail.y * aspect));
  image_pane_.item_min = ImGui::GetCursorScreenPos();
  image_pane_.item_size = ImVec2(w, w / aspect);
  image_pane_.Image(image_pane_.item_size);
  if (ImGui::IsItemHovered() && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    if (const auto px = image_pane_.MousePixel()) HandleImageClick(*px);
  }
  ImGui::End();
}

void GuiApp::DrawMapWindow() {
  const ImGuiIO& io = ImGui::GetIO();
  const ImGuiCond cond = ImGuiCond_Always;  // the layout follows the window every frame
  ImGui::SetNextWindowPos(ImVec2(kPanelWidth, io.DisplaySize.y * 0.55f), cond);
  ImGui::SetNextWindowSize(ImVec2(io.DisplaySize.x - kPanelWidth, io.DisplaySize.y * 0.45f), cond);
  ImGui::Begin("map: drag rotate, right-drag pan, wheel zoom, click a line");
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  std::string error;
  if (!map_pane_.Resize(std::max(16, static_cast<int>(avail.x)),
                        std::max(16, static_cast<int>(avail.y)), &error)) {
    panel_.message = error;
  }
  map_pane_.item_min = ImGui::GetCursorScreenPos();
  map_pane_.item_size = ImVec2(static_cast<float>(map_pane_.renderer->width()),
                               static_cast<float>(map_pane_.renderer->height()));
  map_pane_.Image(map_pane_.item_size);
  if (ImGui::IsItemHovered()) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left))
      orbit_.Rotate(io.MouseDelta.x, io.MouseDelta.y);
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right)) {
      orbit_.Pan(io.MouseDelta.x, io.MouseDelta.y, map_pane_.renderer->height());
    }
    if (io.MouseWheel != 0.0f) orbit_.Zoom(io.MouseWheel);
    if (io.MouseDelta.x != 0 || io.MouseDelta.y != 0 || io.MouseWheel != 0) map_pane_.dirty = true;
    if (ImGui::IsMouseReleased(ImGuiMouseButton_Left) && ImGui::GetMouseDragDelta(0).x == 0) {
      if (const auto px = map_pane_.MousePixel()) {
        const auto pick = map_pane_.renderer->Pick(px->x(), px->y(), 4);
        if (pick && pick->kind == render::PickKind::kMapLine) {
          panel_.toggles.selected_map_id = static_cast<int>(pick->index);
          scenes_dirty_ = true;
        }
      }
    }
  }
  ImGui::End();
}

void GuiApp::Frame(const render::ScriptedInput* scripted) {
  platform_->NewFrame(scripted);
  ImGui::NewFrame();
  UiActions actions;
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kPanelWidth, io.DisplaySize.y), ImGuiCond_Always);
  ImGui::Begin("lineloc");
  panel_.toggles.labelling = panel_.labelling;
  const ViewToggles before = panel_.toggles;
  if (ImGui::CollapsingHeader("sequence", ImGuiTreeNodeFlags_DefaultOpen))
    DrawSequencePanel(session_, &panel_, &actions);
  if (ImGui::CollapsingHeader("layers", ImGuiTreeNodeFlags_DefaultOpen))
    DrawLayersPanel(session_, &panel_);
  if (ImGui::CollapsingHeader("frame", ImGuiTreeNodeFlags_DefaultOpen))
    DrawFramePanel(session_, panel_, &actions);
  if (ImGui::CollapsingHeader("options", ImGuiTreeNodeFlags_DefaultOpen))
    DrawOptionsPanel(&panel_, &actions);
  ImGui::SetNextItemOpen(options_.labelling, ImGuiCond_Once);
  if (ImGui::CollapsingHeader("initial pose (PnP labelling)"))
    DrawLabellingPanel(*labeller_, &panel_, &actions);
  if (ImGui::CollapsingHeader("legend")) DrawLegend();
  if (ImGui::CollapsingHeader("match inspector", ImGuiTreeNodeFlags_DefaultOpen))
    DrawMatchInspector(session_, &panel_);
  ImGui::End();
  DrawImageWindow();
  DrawMapWindow();
  if (!(before == panel_.toggles)) scenes_dirty_ = true;
  ImGui::Render();
  Apply(actions);
  RefreshScenes();
  for (ViewPane* pane : {&image_pane_, &map_pane_}) {
    if (!pane->dirty) continue;
    const render::ViewCamera view =
        pane == &map_pane_ ? orbit_.View(pane->renderer->width(), pane->renderer->height())
                           : render::ViewCamera();
    pane->renderer->Render(view);
    pane->dirty = false;
  }
  int fb_w = options_.width, fb_h = options_.height;
  platform_->FramebufferSize(&fb_w, &fb_h);
  std::string error;
  if (ui_target_->width() != fb_w || ui_target_->height() != fb_h) {
    if (!ui_target_->Resize(fb_w, fb_h, &error)) panel_.message = error;
  }
  ui_target_->Render(render::ViewCamera());
  platform_->Present(ui_target_.get());
}

bool GuiApp::WriteScreenshot() {
  const core::Status status = WritePngAtomic(options_.screenshot, ui_target_->ReadColor());
  if (!status.ok()) {
    std::fprintf(stderr, "lineloc: error: %s\n", status.message().c_str());
    return false;
  }
  std::printf("wrote %s (%dx%d, GUI at frame %d)\n", options_.screenshot.c_str(),
              ui_target_->width(), ui_target_->height(), session_.current());
  return true;
}

GuiProbe GuiApp::Probe(int frame) const {
  GuiProbe probe;
  probe.frame = frame;
  probe.session = &session_;
  probe.screen_from_image = [this](const Eigen::Vector2d& px) -> std::optional<Eigen::Vector2f> {
    const ViewPane& pane = image_pane_;
    if (pane.item_size.x <= 0) return std::nullopt;
    return Eigen::Vector2f(
        pane.item_min.x + (px.x() + 0.5f) / pane.renderer->width() * pane.item_size.x,
        pane.item_min.y + (px.y() + 0.5f) / pane.renderer->height() * pane.item_size.y);
  };
  return probe;
}

// One loop for both platforms: a window runs until closed (or --frames), headless runs a fixed
// number of frames. Without a script the window's own events drive ImGui; idle, the loop sleeps
// in WaitEvents instead of spinning.
int GuiApp::Run() {
  std::string error;
  if (!Init(&error)) {
    std::fprintf(stderr, "lineloc: error: cannot start the GUI: %s\n", error.c_str());
    return 1;
  }
  const bool window = platform_->interactive();
  if (!window && options_.screenshot.empty() && !options_.script) {
    std::printf(
        "no display: the GUI runs headless (OSMesa); add --screenshot FILE.png to see it\n");
  }
  const int frames = window ? options_.frames : std::max(2, options_.frames);
  for (int i = 0; !platform_->ShouldClose() && (frames == 0 || i < frames); ++i) {
    render::ScriptedInput input;
    if (options_.script) input = options_.script(Probe(i));
    Frame(options_.script ? &input : nullptr);
    platform_->WaitEvents(panel_.playing ? 0.0 : 0.015);
  }
  return options_.screenshot.empty() || WriteScreenshot() ? 0 : 1;
}

}  // namespace

int RunGui(TrackInputs inputs, const GuiOptions& options) {
  GuiApp app(std::move(inputs), options);
  return app.Run();
}

}  // namespace lineloc::app::gui
