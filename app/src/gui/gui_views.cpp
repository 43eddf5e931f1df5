// The GUI's windows around the panels: the image view (zoom to the cursor, pan, loupe, picking),
// the map view (orbit, picking), the splitters, the timeline strips, the status bar and the help
// overlay. Every window is placed from the layout each frame and cannot be moved by a drag.
#include "lineloc/core/projection.h"

#include "gui_app_internal.h"
#include <imgui_internal.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace lineloc::app::gui {
namespace {

constexpr ImGuiWindowFlags kBare = kTile | ImGuiWindowFlags_NoTitleBar |
                                   ImGuiWindowFlags_NoScrollbar |
                                   ImGuiWindowFlags_NoScrollWithMouse;

ImTextureID TextureOf(const render::Renderer& renderer) {
  return reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(renderer.ColorTexture()));
}

// The texture of `pane` over `size` at the cursor, as one invisible button that owns the mouse
// (so a drag never reaches the window). GL rows run bottom-up, hence the flipped v.
void DrawPaneCanvas(const char* id, ViewPane* pane, const ImVec2& size) {
  pane->item_min = ImGui::GetCursorScreenPos();
  pane->item_size = size;
  const ImVec2 max(pane->item_min.x + size.x, pane->item_min.y + size.y);
  ImGui::GetWindowDrawList()->AddImage(TextureOf(*pane->renderer), pane->item_min, max,
                                       ImVec2(pane->uv_min.x, 1.0f - pane->uv_min.y),
                                       ImVec2(pane->uv_max.x, 1.0f - pane->uv_max.y));
  ImGui::InvisibleButton(id, ImVec2(std::max(size.x, 1.0f), std::max(size.y, 1.0f)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
}

// A press and release of `button` on the last item with under 3 units of motion between.
bool ClickedWithoutDrag(ImGuiMouseButton button) {
  const ImGuiIO& io = ImGui::GetIO();
  if (!ImGui::IsItemHovered() || !ImGui::IsMouseReleased(button)) return false;
  const ImVec2 d(io.MousePos.x - io.MouseClickedPos[button].x,
                 io.MousePos.y - io.MouseClickedPos[button].y);
  return d.x * d.x + d.y * d.y < 9.0f;
}

}  // namespace

std::optional<Eigen::Vector2f> ViewPane::PixelAt(const ImVec2& screen) const {
  const float u = (screen.x - item_min.x) / item_size.x, v = (screen.y - item_min.y) / item_size.y;
  if (item_size.x <= 0 || item_size.y <= 0 || u < 0 || v < 0 || u >= 1 || v >= 1) {
    return std::nullopt;
  }
  return Eigen::Vector2f((uv_min.x + u * (uv_max.x - uv_min.x)) * renderer->width(),
                         (uv_min.y + v * (uv_max.y - uv_min.y)) * renderer->height());
}

ImVec2 ViewPane::ScreenOf(const Eigen::Vector2f& pixel) const {
  const float u = (pixel.x() / renderer->width() - uv_min.x) / (uv_max.x - uv_min.x);
  const float v = (pixel.y() / renderer->height() - uv_min.y) / (uv_max.y - uv_min.y);
  return ImVec2(item_min.x + u * item_size.x, item_min.y + v * item_size.y);
}

void GuiApp::RecordWindow(const std::string& role) {
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  if (!role.empty()) shown_.windows[role] = Rect{pos.x, pos.y, size.x, size.y};
  if (role == "status") return;  // one line that may clip a long message on purpose
  const ImGuiWindow* window = ImGui::GetCurrentWindow();
  const float overflow = window->ContentSize.x - window->ContentRegionRect.GetWidth();
  shown_.overflow_px = std::max(shown_.overflow_px, overflow);
  if (overflow > 0) shown_.overflow_role = role;
}

// Image view: the whole image fits the pane at zoom 1; the wheel zooms to the cursor (the pixel
// under it stays put), a right or middle drag pans, a click picks.
void GuiApp::DrawImageWindow(const Rect& rect) {
  Place(rect);
  ImGui::Begin("camera image: 2D lines and map lines at the result###image", nullptr,
               kTile | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  RecordWindow("image");
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float width = static_cast<float>(image_pane_.renderer->width());
  const float height = static_cast<float>(image_pane_.renderer->height());
  const float aspect = width / height;
  const float w = std::max(16.0f, std::min(avail.x, avail.y * aspect));
  // The visible window of the image: (width, height) / zoom around the centre, inside the image.
  viewport_.zoom = std::clamp(viewport_.zoom, 1.0f, 32.0f);
  const Eigen::Vector2f half(0.5f * width / viewport_.zoom, 0.5f * height / viewport_.zoom);
  if (viewport_.centre.x() < 0) viewport_.centre = {0.5f * width, 0.5f * height};
  viewport_.centre.x() = std::clamp(viewport_.centre.x(), half.x(), width - half.x());
  viewport_.centre.y() = std::clamp(viewport_.centre.y(), half.y(), height - half.y());
  image_pane_.uv_min =
      ImVec2((viewport_.centre.x() - half.x()) / width, (viewport_.centre.y() - half.y()) / height);
  image_pane_.uv_max =
      ImVec2((viewport_.centre.x() + half.x()) / width, (viewport_.centre.y() + half.y()) / height);
  // Centred in the pane.
  const ImVec2 cursor = ImGui::GetCursorScreenPos();
  // Whole units: ImGui floors the mouse position, so a fractional origin would shift picks.
  ImGui::SetCursorScreenPos(
      ImVec2(cursor.x + std::floor(std::max(0.0f, 0.5f * (avail.x - w))),
             cursor.y + std::floor(std::max(0.0f, 0.5f * (avail.y - w / aspect)))));
  DrawPaneCanvas("image canvas", &image_pane_, ImVec2(w, w / aspect));
  // The caption in the UI font over the image (crisp at any zoom; a texture caption scaled
  // with the image lost strokes).
  if (!shown_.caption.empty()) {
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 at(image_pane_.item_min.x + 4, image_pane_.item_min.y + 4);
    const ImVec2 size = ImGui::CalcTextSize(shown_.caption.c_str());
    draw->AddRectFilled(ImVec2(at.x - 2, at.y - 1), ImVec2(at.x + size.x + 2, at.y + size.y + 1),
                        IM_COL32(0, 0, 0, 180));
    draw->AddText(at, IM_COL32(255, 255, 255, 255), shown_.caption.c_str());
  }
  const ImGuiIO& io = ImGui::GetIO();
  shown_.hover_image_px = ImGui::IsItemHovered() ? image_pane_.PixelAt(io.MousePos) : std::nullopt;
  HandleImageZoom();
  if (ClickedWithoutDrag(ImGuiMouseButton_Left) && shown_.hover_image_px) {
    HandleImageClick(shown_.hover_image_px->cast<int>());
  }
  // Labelling: a right click that does not pan cancels a pending pick.
  if (panel_.labelling && ClickedWithoutDrag(ImGuiMouseButton_Right)) labelling_->OnCancel();
  if (shown_.hover_image_px && (loupe_ || io.KeyShift)) DrawImageLoupe();
  ImGui::End();
}

void GuiApp::HandleImageZoom() {
  const ImGuiIO& io = ImGui::GetIO();
  const float width = static_cast<float>(image_pane_.renderer->width());
  if (ImGui::IsItemHovered() && io.MouseWheel != 0 && shown_.hover_image_px) {
    // Zoom z -> z' about the pixel p under the cursor: centre' = p - (p - centre) z / z'.
    const float z = viewport_.zoom;
    const float z_new = std::clamp(z * std::pow(1.25f, io.MouseWheel), 1.0f, 32.0f);
    const Eigen::Vector2f p = *shown_.hover_image_px;
    viewport_.centre = p - (p - viewport_.centre) * (z / z_new);
    viewport_.zoom = z_new;
  }
  if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                                ImGui::IsMouseDragging(ImGuiMouseButton_Middle))) {
    const float px_per_unit = width / viewport_.zoom / std::max(1.0f, image_pane_.item_size.x);
    viewport_.centre -= Eigen::Vector2f(io.MouseDelta.x, io.MouseDelta.y) * px_per_unit;
  }
}

// A magnified patch around the image pixel under the cursor, with its coordinates and value.
void GuiApp::DrawImageLoupe() {
  constexpr float kHalfPx = 12.0f, kSide = 192.0f;
  const Eigen::Vector2f p = *shown_.hover_image_px;
  const float w = static_cast<float>(image_pane_.renderer->width());
  const float h = static_cast<float>(image_pane_.renderer->height());
  ImGui::BeginTooltip();
  ImGui::Image(TextureOf(*image_pane_.renderer), ImVec2(kSide, kSide),
               ImVec2((p.x() - kHalfPx) / w, 1.0f - (p.y() - kHalfPx) / h),
               ImVec2((p.x() + kHalfPx) / w, 1.0f - (p.y() + kHalfPx) / h));
  const ImVec2 lo = ImGui::GetItemRectMin();
  ImGui::GetWindowDrawList()->AddRect(ImVec2(lo.x + kSide / 2 - 4, lo.y + kSide / 2 - 4),
                                      ImVec2(lo.x + kSide / 2 + 4, lo.y + kSide / 2 + 4),
                                      IM_COL32(255, 60, 255, 255));
  ImGui::Text("pixel (%.1f, %.1f)", p.x(), p.y());
  ImGui::EndTooltip();
}

// Labelling takes the click first (see LabellingUi::OnImageClick, which gets the sub-pixel
// undistorted position under the cursor); otherwise a click selects the 2D or map line under the
// cursor, or clears the selection.
void GuiApp::HandleImageClick(const Eigen::Vector2i& px) {
  const auto pick = image_pane_.renderer->Pick(px.x(), px.y(), 4);
  scenes_dirty_ = true;
  std::optional<int> map_id;
  if (pick && pick->index >= kMapPickOffset &&
      pick->index - kMapPickOffset < session_.inputs().map.size()) {
    map_id = static_cast<int>(pick->index - kMapPickOffset);
  }
  // PixelAt counts pixel (0, 0) as [0, 1)^2; the views put its centre at (0, 0).
  Eigen::Vector2d at = px.cast<double>();
  if (shown_.hover_image_px) at = shown_.hover_image_px->cast<double>() - Eigen::Vector2d(0.5, 0.5);
  if (panel_.labelling && labelling_->OnImageClick(session_, at, map_id)) return;
  if (!pick) {
    panel_.toggles.selected_line2d = panel_.toggles.selected_map_id = -1;
    return;
  }
  if (pick->index < kMapPickOffset) {
    panel_.toggles.selected_line2d = static_cast<int>(pick->index);
    panel_.toggles.selected_map_id = -1;
    return;
  }
  panel_.toggles.selected_map_id = map_id ? *map_id : -1;
  panel_.toggles.selected_line2d = -1;
}

// Map view: left drag rotates, right drag pans, the wheel zooms, a click picks a map line.
void GuiApp::DrawMapWindow(const Rect& rect) {
  Place(rect);
  ImGui::Begin("map: drag rotate, right-drag pan, wheel zoom, click a line###map", nullptr,
               kTile | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  RecordWindow("map");
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  // Rendered at framebuffer resolution (HiDPI), shown at the pane's size in screen units.
  const int w = std::max(16, static_cast<int>(avail.x * io.DisplayFramebufferScale.x));
  const int h = std::max(16, static_cast<int>(avail.y * io.DisplayFramebufferScale.y));
  std::string error;
  if (!map_pane_.Resize(w, h, &error)) panel_.message = error;
  DrawPaneCanvas("map canvas", &map_pane_,
                 ImVec2(std::max(16.0f, avail.x), std::max(16.0f, avail.y)));
  HandleMapInput();
  const render::ViewCamera view =
      orbit_.View(map_pane_.renderer->width(), map_pane_.renderer->height());
  labelling_->DrawMapLabels(view, {map_pane_.item_min.x, map_pane_.item_min.y},
                            {map_pane_.item_size.x, map_pane_.item_size.y},
                            map_pane_.renderer->width(), map_pane_.renderer->height());
  ImGui::End();
}

void GuiApp::HandleMapInput() {
  const ImGuiIO& io = ImGui::GetIO();
  const float scale = io.DisplayFramebufferScale.x;
  const bool moved = io.MouseDelta.x != 0 || io.MouseDelta.y != 0;
  if (ImGui::IsItemActive() && moved) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
      orbit_.Rotate(io.MouseDelta.x, io.MouseDelta.y);
      map_pane_.dirty = map_moving_ = true;
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right)) {
      orbit_.Pan(io.MouseDelta.x * scale, io.MouseDelta.y * scale, map_pane_.renderer->height());
      map_pane_.dirty = map_moving_ = true;
    }
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) {
    orbit_.Zoom(io.MouseWheel);
    map_pane_.dirty = map_moving_ = true;
  }
  // Labelling: a right click that does not pan cancels; hovering reads out the line and point.
  if (panel_.labelling && ClickedWithoutDrag(ImGuiMouseButton_Right)) labelling_->OnCancel();
  const bool clicked = ClickedWithoutDrag(ImGuiMouseButton_Left);
  if (!clicked && !(panel_.labelling && moved && ImGui::IsItemHovered())) return;
  const auto px = map_pane_.PixelAt(io.MousePos);
  if (!px) return;
  if (panel_.labelling && labelling_->pick_mode == MapPickMode::kCloudPoint &&
      labelling_->has_cloud()) {
    HandleMapCloudPick(*px, clicked);
    return;
  }
  const auto pick = map_pane_.renderer->Pick(static_cast<int>(px->x()), static_cast<int>(px->y()),
                                             static_cast<int>(4 * scale));
  const bool on_line = pick && pick->kind == render::PickKind::kMapLine;
  const std::optional<int> map_id =
      on_line ? std::optional<int>(static_cast<int>(pick->index)) : std::nullopt;
  const render::ViewCamera view =
      orbit_.View(map_pane_.renderer->width(), map_pane_.renderer->height());
  // PixelAt counts pixel (0, 0) as [0, 1)^2; the view's intrinsics put its centre at (0, 0).
  const Eigen::Vector2d at = px->cast<double>() - Eigen::Vector2d(0.5, 0.5);
  if (!clicked) {
    labelling_->OnMapHover(map_id, view, at);
    return;
  }
  panel_.toggles.selected_map_id = map_id ? *map_id : -1;
  if (!panel_.labelling || !on_line) return;
  scenes_dirty_ = true;
  const std::optional<bool> at_start =
      pick->part == render::PickPart::kBody
          ? std::nullopt
          : std::optional<bool>(pick->part == render::PickPart::kStart);
  labelling_->OnMapClick(map_id, at_start, view, at);
}

// Pick mode "cloud point": the ID buffer's nearest cloud point (map lines over it do not count).
void GuiApp::HandleMapCloudPick(const Eigen::Vector2f& px, bool clicked) {
  const float scale = ImGui::GetIO().DisplayFramebufferScale.x;
  const auto pick = map_pane_.renderer->Pick(static_cast<int>(px.x()), static_cast<int>(px.y()),
                                             static_cast<int>(4 * scale), render::PickKind::kPoint);
  const std::optional<std::uint32_t> index =
      pick ? std::optional<std::uint32_t>(pick->index) : std::nullopt;
  const render::ViewCamera view =
      orbit_.View(map_pane_.renderer->width(), map_pane_.renderer->height());
  const Eigen::Vector2d at = px.cast<double>() - Eigen::Vector2d(0.5, 0.5);
  if (!clicked) {
    labelling_->OnMapCloudHover(index, view, at);
    return;
  }
  scenes_dirty_ = true;
  labelling_->OnMapCloudClick(index, view, at);
}

// The gaps between the tiles: drag to move the side panel's edge or the image/map border.
void GuiApp::DrawSplitters(const GuiLayout& layout) {
  const ImGuiIO& io = ImGui::GetIO();
  const struct {
    const char* id;
    Rect rect;
    bool vertical;
  } splitters[] = {{"##vertical splitter", layout.vertical_splitter, true},
                   {"##horizontal splitter", layout.horizontal_splitter, false}};
  for (const auto& s : splitters) {
    Place(s.rect);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowMinSize, ImVec2(1, 1));
    ImGui::Begin(s.id, nullptr, kBare | ImGuiWindowFlags_NoBackground);
    RecordWindow(s.vertical ? "vertical splitter" : "horizontal splitter");
    ImGui::InvisibleButton(s.id, ImVec2(std::max(1.0f, s.rect.w), std::max(1.0f, s.rect.h)));
    RememberItem(&panel_, s.vertical ? "vertical splitter" : "horizontal splitter");
    const bool hot = ImGui::IsItemHovered() || ImGui::IsItemActive();
    if (hot)
      ImGui::SetMouseCursor(s.vertical ? ImGuiMouseCursor_ResizeEW : ImGuiMouseCursor_ResizeNS);
    ImGui::GetWindowDrawList()->AddRectFilled(
        ImVec2(s.rect.x, s.rect.y), ImVec2(s.rect.right(), s.rect.bottom()),
        hot ? IM_COL32(90, 140, 220, 255) : IM_COL32(45, 45, 52, 255));
    if (ImGui::IsItemActive() && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
      if (s.vertical) {
        ratios_.side = std::clamp(io.MousePos.x / std::max(1.0f, io.DisplaySize.x), 0.1f, 0.9f);
      } else {
        const float top = layout.image.y, column = layout.map.bottom() - top - kSplitterPx;
        ratios_.image = std::clamp((io.MousePos.y - top) / std::max(1.0f, column), 0.1f, 0.9f);
      }
    }
    ImGui::End();
    ImGui::PopStyleVar(2);
  }
}

void GuiApp::DrawHelp() {
  if (!help_open_) return;
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f),
                          ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowFocus();
  ImGui::Begin("keys and mouse (F1 or ? closes)###help", &help_open_,
               ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoMove);
  RecordWindow("help");
  static constexpr const char* kRows[][2] = {
      {"Left / Right", "previous / next frame (held: repeats)"},
      {"Space", "play / pause"},
      {"[ / ]", "iteration scrubber: previous / next solver iterate of the frame"},
      {"F1 or ?", "this help; Escape closes it"},
      {"image: click", "select the 2D or map line under the cursor"},
      {"image: wheel", "zoom to the cursor (1x..32x)"},
      {"image: right or middle drag", "pan the zoomed image"},
      {"image: Shift held", "loupe: magnified pixels and their coordinates"},
      {"map: left drag", "rotate"},
      {"map: right drag", "pan"},
      {"map: wheel", "zoom"},
      {"map: click", "select a map line (its readout and inspector rows)"},
      {"labelling: map click", "pick a map point (end, along a line or a whole line)"},
      {"labelling: image click", "place the picked point's pixel (snapped to a 2D line)"},
      {"labelling: right click, Esc", "cancel the pending pick"},
      {"labelling: Ctrl+Z / Ctrl+Y, Delete, M", "undo / redo, delete or move the selected pair"},
      {"timeline: click or drag", "seek to that frame"},
      {"splitters: drag", "resize the side panel and the image/map split"},
      {"inspector: click a row", "select both lines of the pair; click a header to sort"}};
  if (ImGui::BeginTable("help rows", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    for (const auto& row : kRows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row[0]);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row[1]);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace lineloc::app::gui
