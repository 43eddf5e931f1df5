// Labelling: the panel (table, RMS, buttons), keys, and the markers of both views.
#include "lineloc/app/gui/gui_scenes.h"
#include "lineloc/app/gui/labelling_ui.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

namespace lineloc::app::gui {
namespace {

// "P3" for the third point pair, "L1" for the first line pair (numbered within the whole list).
// Built by appending: GCC 12 warns (-Wrestrict, a false positive) on "literal" + std::string.
std::string PairName(int i, int points) {
  std::string name(1, i < points ? 'P' : 'L');
  name += std::to_string(i + 1);
  return name;
}

constexpr render::Rgba kPairPixel = {80, 230, 80, 255};
constexpr render::Rgba kPairMapPoint = {255, 60, 255, 255};
constexpr render::Rgba kPreview = {60, 220, 230, 255};
constexpr render::Rgba kOutlier = {255, 70, 60, 255};
constexpr render::Rgba kHover = {255, 255, 140, 255};

Eigen::Vector2f ToF(const Eigen::Vector2d& v) { return v.cast<float>(); }

const char* Instruction(const PairLabeller& labeller) {
  if (labeller.moving()) return "click the new pixel of the selected pair (Esc cancels)";
  if (!labeller.pending()) {
    return "click a map line in the map view (or in the image) to pick its 3D side";
  }
  if (labeller.pending()->mode == MapPickMode::kCloudPoint) {
    return "now click that cloud point in the image (Esc / right click cancels)";
  }
  if (labeller.pending()->mode != MapPickMode::kLine) {
    return "now click that point in the image (Esc / right click cancels)";
  }
  return labeller.pending()->first_end
             ? "click the other end of the line in the image"
             : "click the detected line (snapping) or the first end of the line in the image";
}

// Continues the row when an item `width` wide (plus its label spacing) still fits, else wraps:
// the panel's narrowest width must not cut the radio buttons off.
void SameLineIfFits(float width) {
  const ImGuiStyle& style = ImGui::GetStyle();
  const float right =
      ImGui::GetItemRectMax().x + style.ItemSpacing.x + width + style.ItemInnerSpacing.x;
  if (right <= ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x) ImGui::SameLine();
}

void DrawPairTable(const LabellingUi& ui, LabellingActions* actions) {
  const PairLabeller& labeller = ui.labeller();
  const core::PointPairSet& set = labeller.pairs();
  const core::PnpSummary& summary = ui.summary();
  const bool solved = ui.solved_cam_from_map().has_value() &&
                      static_cast<int>(summary.errors_px.size()) == set.size();
  const core::PnpPolish& polish = ui.polish();
  const bool polished = solved && static_cast<int>(polish.pair_errors_px.size()) == set.size();
  // Fixed columns as wide as their content; a panel narrower than the table scrolls sideways
  // (was: the last column, "polished px", was cut off at the panel's edge).
  const float rows = static_cast<float>(std::min(set.size(), 8) + 1);
  const float height = (rows + 0.6f) * ImGui::GetTextLineHeightWithSpacing() + 8.0f;
  if (!ImGui::BeginTable(
          "pairs##labelling", 6,
          ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit |
              ImGuiTableFlags_ScrollY | ImGuiTableFlags_ScrollX,
          ImVec2(0, std::max(height, 4.0f * ImGui::GetTextLineHeightWithSpacing())))) {
    return;
  }
  ImGui::TableSetupScrollFreeze(1, 1);  // the pair's name and the header stay in view
  ImGui::TableSetupColumn("#");
  ImGui::TableSetupColumn("3D point / line (m)");
  ImGui::TableSetupColumn("raw pixel");
  ImGui::TableSetupColumn("PnP px");
  ImGui::TableSetupColumn("in");
  ImGui::TableSetupColumn("polished px");
  ImGui::TableHeadersRow();
  const int points = static_cast<int>(set.pairs.size());
  for (int i = 0; i < set.size(); ++i) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    const std::string id = PairName(i, points) + "##pair";
    if (ImGui::Selectable(id.c_str(), labeller.selected() == i,
                          ImGuiSelectableFlags_SpanAllColumns)) {
      actions->select = labeller.selected() == i ? -1 : i;
    }
    ImGui::TableNextColumn();
    if (i < points) {
      const core::PointPair& p = set.pairs[i];
      ImGui::Text("%.2f %.2f %.2f%s", p.point_in_map.x(), p.point_in_map.y(), p.point_in_map.z(),
                  p.source == core::PairSource::kCloud ? " (cloud)" : "");
      ImGui::TableNextColumn();
      ImGui::Text("%.1f %.1f", p.pixel.x(), p.pixel.y());
    } else {
      const core::LinePair& l = set.line_pairs[i - points];
      ImGui::Text("line %d (%.2f m)", l.map_line_id, l.line_in_map.Length());
      ImGui::TableNextColumn();
      ImGui::Text("%.0f %.0f-%.0f %.0f", l.segment.p1.x(), l.segment.p1.y(), l.segment.p2.x(),
                  l.segment.p2.y());
    }
    ImGui::TableNextColumn();
    if (solved) ImGui::Text("%.2f", summary.errors_px[i]);
    ImGui::TableNextColumn();
    if (solved) ImGui::TextUnformatted(summary.inliers[i] ? "yes" : "NO");
    ImGui::TableNextColumn();
    if (polished) ImGui::Text("%.2f", polish.pair_errors_px[i]);
  }
  ImGui::EndTable();
}

// The polish's matched detected lines, each with its residual before and after (its verdict is
// in the message below).
void DrawPolish(const core::PnpPolish& polish) {
  if (!polish.attempted || polish.lines.empty() ||
      !ImGui::TreeNode("polish##labelling", "matched lines (%zu)", polish.lines.size())) {
    return;
  }
  if (ImGui::BeginTable("polish lines##labelling", 4,
                        ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg |
                            ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_ScrollY,
                        ImVec2(0, 130))) {
    for (const char* name : {"map line", "2D line", "before px", "after px"}) {
      ImGui::TableSetupColumn(name);
    }
    ImGui::TableHeadersRow();
    for (const core::PolishedLine& l : polish.lines) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::Text("%d", l.map_id);
      ImGui::TableNextColumn();
      ImGui::Text("%d", l.line2d_index);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", l.before_px);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", l.after_px);
    }
    ImGui::EndTable();
  }
  ImGui::TreePop();
}

}  // namespace

void LabellingUi::DrawPanel(const DebugSession& session, bool* labelling,
                            LabellingActions* actions) {
  (void)session;
  ImGui::Checkbox("label pairs (clicks in both views)", labelling);
  int mode = static_cast<int>(pick_mode);
  ImGui::TextUnformatted("map click picks:");
  for (MapPickMode m : {MapPickMode::kEndpoint, MapPickMode::kAlongLine, MapPickMode::kLine,
                        MapPickMode::kCloudPoint}) {
    if (m == MapPickMode::kCloudPoint && !has_cloud()) continue;  // no --cloud
    SameLineIfFits(ImGui::GetFrameHeight() + ImGui::CalcTextSize(MapPickModeName(m)).x);
    ImGui::RadioButton(MapPickModeName(m), &mode, static_cast<int>(m));
  }
  if (mode != static_cast<int>(pick_mode)) actions->pick_mode = static_cast<MapPickMode>(mode);
  ImGui::Checkbox("snap to detected ends / intersections", &snapping);
  SameLineIfFits(ImGui::GetFrameHeight() + ImGui::CalcTextSize("preview").x);
  ImGui::Checkbox("preview", &preview);
  ImGui::TextWrapped("%s", *labelling ? Instruction(*labeller_) : "turn on to label pairs");
  ImGui::TextWrapped(
      "clicks: undistorted image view, sub-pixel; stored as raw (distorted) "
      "pixels. Map %s, content hash %s",
      labeller_->map_path().filename().string().c_str(), labeller_->map_hash().c_str());
  if (!hover_.empty()) ImGui::TextUnformatted(hover_.c_str());
  if (last_snap_.kind != SnapKind::kNone) {
    ImGui::Text("last click snapped to a %s", SnapKindName(last_snap_.kind));
  }
  ImGui::Text("%d pairs -> %s", labeller_->pairs().size(),
              labeller_->autosave_path().string().c_str());
  DrawPairTable(*this, actions);
  if (ImGui::Button("delete##pair")) actions->delete_selected = true;
  ImGui::SameLine();
  if (ImGui::Button("move##pair")) actions->move_selected = true;
  ImGui::SameLine();
  if (ImGui::Button("undo##pair")) actions->undo = true;
  ImGui::SameLine();
  if (ImGui::Button("redo##pair")) actions->redo = true;
  ImGui::SameLine();
  if (ImGui::Button("cancel pick")) actions->cancel = true;
  if (ImGui::Button("solve PnP")) actions->solve = true;
  ImGui::SameLine();
  if (ImGui::Button("use as initial pose")) actions->use_pose = true;
  if (solved_ && !verified_) {
    ImGui::SameLine();
    if (ImGui::Button("use anyway")) actions->use_unverified = true;
  }
  if (solved_) {
    ImGui::Text("RMS %.2f px, %d/%d inliers, %s%s", summary_.rms_px_refined, summary_.num_inliers,
                summary_.num_pairs, verified_ ? "verified" : "NOT verified",
                polish_.accepted ? " (polished)" : "");
    DrawPolish(polish_);
  }
  if (!message_.empty()) ImGui::TextWrapped("%s", message_.c_str());
}

int LabellingKeys::Escape() { return ImGuiKey_Escape; }
int LabellingKeys::Delete() { return ImGuiKey_Delete; }
int LabellingKeys::Undo() { return ImGuiKey_Z; }
int LabellingKeys::Redo() { return ImGuiKey_Y; }

// Named keys through ImGui's key map; letters and digits by their ASCII code, which is both the
// GLFW key code and what a headless script sends.
void LabellingUi::ReadKeys(LabellingActions* actions) const {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  auto pressed = [](ImGuiKey key) { return ImGui::IsKeyPressed(ImGui::GetKeyIndex(key)); };
  if (pressed(ImGuiKey_Escape)) actions->cancel = true;
  // Ctrl+Z undoes; Ctrl+Y or Ctrl+Shift+Z redoes. Plain Z / Y do nothing.
  if (io.KeyCtrl && pressed(ImGuiKey_Z)) (io.KeyShift ? actions->redo : actions->undo) = true;
  if (io.KeyCtrl && pressed(ImGuiKey_Y)) actions->redo = true;
  if (pressed(ImGuiKey_Delete)) actions->delete_selected = true;
  if (io.KeyCtrl) return;
  if (ImGui::IsKeyPressed('S')) actions->solve = true;
  // U uses a verified pose; Shift+U also an unverified one ("use anyway").
  if (ImGui::IsKeyPressed('U')) (io.KeyShift ? actions->use_unverified : actions->use_pose) = true;
  if (ImGui::IsKeyPressed('M')) actions->move_selected = true;
  if (ImGui::IsKeyPressed('E')) actions->pick_mode = MapPickMode::kEndpoint;
  if (ImGui::IsKeyPressed('A')) actions->pick_mode = MapPickMode::kAlongLine;
  if (ImGui::IsKeyPressed('L')) actions->pick_mode = MapPickMode::kLine;
  if (ImGui::IsKeyPressed('C') && has_cloud()) actions->pick_mode = MapPickMode::kCloudPoint;
  for (int n = 0; n < 9; ++n) {
    if (ImGui::IsKeyPressed('1' + n)) actions->select = n;
  }
}

// Each pair's pixel (green, numbered P1.., L1..) joined to its map side projected at the shown
// pose (magenta); with a solution, the map projected at the solved pose (preview, cyan) and the
// outliers in red.
void LabellingUi::AddImageOverlay(const DebugSession& session, render::Overlay2d* overlay) const {
  const core::Camera& camera = labeller_->camera();
  const core::FrameResult* result = session.Result(session.current());
  auto project = [&](const core::Rigid3d& pose,
                     const Eigen::Vector3d& p_in_map) -> std::optional<Eigen::Vector2d> {
    const Eigen::Vector3d p = pose * p_in_map;
    if (p.z() <= 0.05) return std::nullopt;
    return camera.UndistortedPixelFromCam(p);
  };
  if (preview && solved_) {
    for (const core::Segment3d& s : labeller_->map().segments) {
      const auto a = project(*solved_, s.p1), b = project(*solved_, s.p2);
      if (a && b && (camera.InImage(*a, 200) || camera.InImage(*b, 200))) {
        overlay->segments.push_back({ToF(*a), ToF(*b), kPreview, 0});
      }
    }
  }
  const core::PointPairSet& set = labeller_->pairs();
  const int points = static_cast<int>(set.pairs.size());
  for (int i = 0; i < set.size(); ++i) {
    const bool outlier =
        solved_ && i < static_cast<int>(summary_.inliers.size()) && !summary_.inliers[i];
    const render::Rgba color = outlier ? kOutlier : kPairPixel;
    const float size = labeller_->selected() == i ? 11.0f : 7.0f;
    Eigen::Vector2d anchor;
    if (i < points) {
      anchor = camera.UndistortPixel(set.pairs[i].pixel);
      overlay->points.push_back({ToF(anchor), color, size, 0});
      if (result) {
        if (const auto q = project(result->cam_from_map, set.pairs[i].point_in_map)) {
          overlay->segments.push_back({ToF(anchor), ToF(*q), kPairMapPoint, 0});
        }
      }
    } else {
      const core::LinePair& l = set.line_pairs[i - points];
      const Eigen::Vector2d a = camera.UndistortPixel(l.segment.p1);
      const Eigen::Vector2d b = camera.UndistortPixel(l.segment.p2);
      overlay->segments.push_back({ToF(a), ToF(b), color, 0});
      anchor = 0.5 * (a + b);
    }
    overlay->labels.push_back(
        {ToF(anchor + Eigen::Vector2d(6, -14)), PairName(i, points), color, 1.3f, {0, 0, 0, 170}});
  }
  const auto& pending = labeller_->pending();
  if (pending && result) {
    if (pending->mode == MapPickMode::kLine) {
      const core::Segment3d& s = labeller_->map().segments[pending->map_line_id];
      const auto a = project(result->cam_from_map, s.p1), b = project(result->cam_from_map, s.p2);
      if (a && b) overlay->segments.push_back({ToF(*a), ToF(*b), kPairMapPoint, 0});
    } else if (const auto q = project(result->cam_from_map, pending->point_in_map)) {
      overlay->points.push_back({ToF(*q), kPairMapPoint, 11.0f, 0});
    }
  }
  if (pending && pending->first_end) {
    overlay->points.push_back({ToF(*pending->first_end), kPairPixel, 9.0f, 0});
  }
}

// Map view: the pairs' 3D points as large magenta dots, line pairs' map lines thick, the pending
// pick highlighted, the line under the cursor pale yellow.
void LabellingUi::AddMapScene(render::Scene* scene) const {
  const core::PointPairSet& set = labeller_->pairs();
  render::PointCloud markers;
  markers.color = kPairMapPoint;
  markers.size_px = 9;
  markers.pick = render::PickKind::kNone;
  render::Segments3d lines;
  lines.color = kPairMapPoint;
  lines.width_px = 5.0f;
  for (const core::PointPair& p : set.pairs) markers.points.push_back(p.point_in_map.cast<float>());
  for (const core::LinePair& l : set.line_pairs) {
    lines.endpoints.push_back(l.line_in_map.p1.cast<float>());
    lines.endpoints.push_back(l.line_in_map.p2.cast<float>());
  }
  if (const auto& pending = labeller_->pending()) {
    if (pending->mode == MapPickMode::kLine) {
      const core::Segment3d& s = labeller_->map().segments[pending->map_line_id];
      lines.endpoints.push_back(s.p1.cast<float>());
      lines.endpoints.push_back(s.p2.cast<float>());
    } else {
      markers.points.push_back(pending->point_in_map.cast<float>());
    }
  }
  if (hover_id_ >= 0 && hover_id_ < static_cast<int>(labeller_->map().size())) {
    render::Segments3d hovered;  // under the cursor: what a click would pick
    hovered.color = kHover;
    hovered.width_px = 4.0f;
    hovered.pick = render::PickKind::kMapLine;  // still picks as that line
    hovered.pick_indices = {static_cast<std::uint32_t>(hover_id_)};
    hovered.endpoints = {labeller_->map().segments[hover_id_].p1.cast<float>(),
                         labeller_->map().segments[hover_id_].p2.cast<float>()};
    scene->segments.push_back(std::move(hovered));
  }
  if (cloud_ && hover_cloud_ >= 0 && hover_cloud_ < static_cast<int>(cloud_->size())) {
    render::PointCloud hovered;  // the cloud point a click would pick
    hovered.color = kHover;
    hovered.size_px = 9;
    hovered.pick = render::PickKind::kNone;
    hovered.points = {cloud_->points[hover_cloud_]};
    scene->clouds.push_back(std::move(hovered));
  }
  if (!markers.points.empty()) scene->clouds.push_back(std::move(markers));
  if (!lines.endpoints.empty()) scene->segments.push_back(std::move(lines));
}

void LabellingUi::DrawMapLabels(const render::ViewCamera& view, const Eigen::Vector2f& pane_min,
                                const Eigen::Vector2f& pane_size, int view_width,
                                int view_height) const {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const core::PointPairSet& set = labeller_->pairs();
  const int points = static_cast<int>(set.pairs.size());
  for (int i = 0; i < set.size(); ++i) {
    const Eigen::Vector3d p_in_map =
        i < points ? set.pairs[i].point_in_map : set.line_pairs[i - points].line_in_map.Midpoint();
    const Eigen::Vector3d p = view.cam_from_world * p_in_map;
    if (p.z() <= view.near_m) continue;
    const render::Intrinsics& k = view.intrinsics;
    const float u = static_cast<float>(k.fx * p.x() / p.z() + k.cx);
    const float v = static_cast<float>(k.fy * p.y() / p.z() + k.cy);
    if (u < 0 || v < 0 || u >= view_width || v >= view_height) continue;
    const ImVec2 at(pane_min.x() + (u + 0.5f) / view_width * pane_size.x() + 6.0f,
                    pane_min.y() + (v + 0.5f) / view_height * pane_size.y() - 16.0f);
    const std::string text = PairName(i, points);
    draw->AddRectFilled(ImVec2(at.x - 2, at.y - 1),
                        ImVec2(at.x + 8.0f * text.size() + 2, at.y + 15), IM_COL32(0, 0, 0, 170));
    draw->AddText(at, IM_COL32(255, 60, 255, 255), text.c_str());
  }
}

}  // namespace lineloc::app::gui
