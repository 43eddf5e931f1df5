// The side panel (sections, then the match inspector with a guaranteed height), the timeline
// strips (pairs, cost, fallbacks, error against ground truth; click to seek) and the status bar.
#include "gui_app_internal.h"
#include <imgui_internal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lineloc::app::gui {
namespace {

// Translation RMSE of the tracked frames so far against the ground truth (no alignment).
std::optional<double> AteSoFar(const DebugSession& session, int* n) {
  double sum = 0.0;
  *n = 0;
  for (int k = 0; k < session.tracked(); ++k) {
    const auto gt = session.GroundTruthCamFromMap(k);
    if (!gt) continue;
    const Eigen::Vector3d d =
        session.Result(k)->cam_from_map.Inverse().translation - gt->Inverse().translation;
    sum += d.squaredNorm();
    ++*n;
  }
  if (*n == 0) return std::nullopt;
  return std::sqrt(sum / *n);
}

}  // namespace

void GuiApp::DrawSidePanel(const GuiLayout& layout) {
  Place(layout.side);
  ImGui::Begin("lineloc###side", nullptr, kTile | ImGuiWindowFlags_NoScrollbar);
  RecordWindow("side");
  // The inspector keeps at least 10 rows (or 40 % of the panel) below the scrolling sections;
  // while labelling, about 12 rows (at most 30 % of the panel): the pair table, the solve's
  // verdict and the polish need the room.
  const float row_h = ImGui::GetTextLineHeightWithSpacing() + 2.0f;
  const float avail_h = ImGui::GetContentRegionAvail().y;
  const float inspector_h =
      panel_.labelling ? std::min(avail_h * 0.3f, 13.0f * row_h)
                       : std::min(avail_h * 0.65f, std::max(avail_h * 0.45f, 15.0f * row_h));
  ImGui::BeginChild("sections", ImVec2(0, -inspector_h));
  UiActions& actions = pending_;
  // Each section's widgets live in their own ID scope: no label can clash with a header.
  auto section = [&](const char* name, bool open, auto draw) {
    if (open) ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    const bool shown = ImGui::CollapsingHeader(name);
    RememberItem(&panel_, std::string(name) + " header");
    shown_.sections[name] = shown;
    if (!shown) return;
    ImGui::PushID(name);
    // Sliders and combos leave 45 % of the width to their labels, so nothing runs off the side.
    ImGui::PushItemWidth(-0.45f * ImGui::GetContentRegionAvail().x);
    draw();
    ImGui::PopItemWidth();
    ImGui::PopID();
  };
  section("sequence", true, [&] { DrawSequencePanel(session_, &panel_, &actions); });
  // Started to label (--label): its section open, frame / selection / layers folded.
  const bool others_open = !options_.labelling;
  section("frame", others_open, [&] {
    shown_.panel_frame = session_.current();
    DrawIterationScrubber(session_, &panel_);
    DrawFramePanel(session_, panel_, &actions);
  });
  if (!shown_.sections["frame"]) shown_.panel_frame = session_.current();
  section("selection", others_open, [&] { DrawSelectionPanel(session_, panel_); });
  section("layers", others_open, [&] { DrawLayersPanel(session_, &panel_); });
  section("options", false, [&] { DrawOptionsPanel(&panel_, &actions); });
  section("what-if", false, [&] { DrawWhatIfPanel(session_, what_if_, &panel_, &actions); });
  section("initial pose (PnP labelling)", options_.labelling,
          [&] { labelling_->DrawPanel(session_, &panel_.labelling, &actions.labelling); });
  section("view", false, [&] {
    ImGui::Checkbox("loupe (or hold Shift)", &loupe_);
    ImGui::Text("image zoom %.2fx", viewport_.zoom);
  });
  section("legend", false, [] { DrawLegend(); });
  RecordWindow("sections");
  ImGui::EndChild();
  ImGui::TextUnformatted("match inspector");
  shown_.inspector_rows = DrawMatchInspector(session_, &panel_);
  ImGui::End();
}

// One strip per quantity, one column per frame; the current frame is marked; a click or drag
// seeks to the frame under the mouse.
void GuiApp::DrawTimeline(const Rect& rect) {
  Place(rect);
  ImGui::Begin("timeline###timeline", nullptr,
               kTile | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  RecordWindow("timeline");
  const int n = std::max(1, session_.frame_count());
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float label_w = ImGui::CalcTextSize("error (m)  ").x;
  const float x0 = origin.x + label_w, w = std::max(1.0f, avail.x - label_w);
  const char* names[] = {"pairs", "cost", "fallback", "error (m)"};
  const float strip_h = std::max(4.0f, avail.y / 4.0f);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  // Per-strip scale: the largest value so far.
  double top[4] = {1, 1e-9, 1, 1e-9};
  std::vector<std::array<double, 4>> values(session_.tracked());
  for (int k = 0; k < session_.tracked(); ++k) {
    const core::FrameResult& r = *session_.Result(k);
    const auto gt = session_.GroundTruthCamFromMap(k);
    values[k] = {static_cast<double>(r.trace.pairs_after_refinement), r.trace.final_cost,
                 r.is_fallback() ? 1.0 : 0.0,
                 gt ? core::TranslationDistance(r.cam_from_map.Inverse(), gt->Inverse()) : 0.0};
    for (int s = 0; s < 4; ++s) top[s] = std::max(top[s], values[k][s]);
  }
  for (int s = 0; s < 4; ++s) {
    const float y = origin.y + s * strip_h;
    draw->AddText(ImVec2(origin.x, y), IM_COL32(200, 200, 200, 255), names[s]);
    draw->AddRectFilled(ImVec2(x0, y + 1), ImVec2(x0 + w, y + strip_h - 1),
                        IM_COL32(30, 30, 36, 255));
    for (int k = 0; k < session_.tracked(); ++k) {
      const float xa = x0 + w * k / n, xb = std::max(xa + 1.0f, x0 + w * (k + 1) / n);
      const float f = static_cast<float>(std::clamp(values[k][s] / top[s], 0.0, 1.0));
      const ImU32 col = s == 2   ? IM_COL32(255, 120, 40, 255)
                        : s == 3 ? IM_COL32(230, 230, 230, 255)
                                 : IM_COL32(80, 200, 120, 255);
      if (f > 0)
        draw->AddRectFilled(ImVec2(xa, y + strip_h - 1 - f * (strip_h - 2)),
                            ImVec2(xb, y + strip_h - 1), col);
    }
  }
  const float xc = x0 + w * (session_.current() + 0.5f) / n;
  draw->AddLine(ImVec2(xc, origin.y), ImVec2(xc, origin.y + 4 * strip_h),
                IM_COL32(255, 60, 255, 255), 2.0f);
  ImGui::SetCursorScreenPos(ImVec2(x0, origin.y));
  ImGui::InvisibleButton("timeline strips", ImVec2(w, std::max(1.0f, 4 * strip_h)));
  RememberItem(&panel_, "timeline");
  if (ImGui::IsItemActive()) {
    const int k = std::clamp(static_cast<int>((ImGui::GetIO().MousePos.x - x0) / w * n), 0, n - 1);
    if (k != session_.current()) pending_.goto_frame = k;
  }
  ImGui::End();
}

void GuiApp::DrawStatusBar(const Rect& rect) {
  Place(rect);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(6, 4));
  ImGui::Begin("status###status", nullptr,
               kTile | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  RecordWindow("status");
  int n = 0;
  const auto ate = AteSoFar(session_, &n);
  char text[512];
  int len = std::snprintf(text, sizeof(text), "frame %d/%d   tracked %d", session_.current(),
                          session_.frame_count() - 1, session_.tracked());
  if (ate)
    len += std::snprintf(text + len, sizeof(text) - len, "   ATE so far %.3f m (%d)", *ate, n);
  if (shown_.hover_image_px) {
    const Eigen::Vector2f p = *shown_.hover_image_px;
    len += std::snprintf(text + len, sizeof(text) - len, "   image px (%.1f, %.1f)", p.x(), p.y());
    const int x = static_cast<int>(p.x()), y = static_cast<int>(p.y());
    if (x >= 0 && y >= 0 && x < frame_image_.width && y < frame_image_.height) {
      std::snprintf(text + len, sizeof(text) - len, " = %d", frame_image_.At(x, y)[0]);
    }
  }
  // Right end: the layout reset and the help.
  const float buttons_w = ImGui::CalcTextSize("save session reset layout help (F1)").x +
                          6 * ImGui::GetStyle().FramePadding.x +
                          2 * ImGui::GetStyle().ItemSpacing.x;
  const float right = ImGui::GetWindowContentRegionMax().x;
  ImGui::SetCursorPosX(std::max(ImGui::GetCursorPosX(), right - buttons_w));
  if (ImGui::SmallButton("save session")) pending_.save_session = true;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("write %s", options_.session_path.c_str());
  RememberItem(&panel_, "save session");
  ImGui::SameLine();
  if (ImGui::SmallButton("reset layout")) pending_.reset_layout = true;
  RememberItem(&panel_, "reset layout");
  ImGui::SameLine();
  if (ImGui::SmallButton("help (F1)")) help_open_ = !help_open_;
  RememberItem(&panel_, "help");
  ImGui::SameLine(0, 0);
  ImGui::SetCursorPosX(ImGui::GetStyle().WindowPadding.x);
  ImGui::PushClipRect(
      ImGui::GetWindowPos(),
      ImVec2(ImGui::GetWindowPos().x + right - buttons_w, ImGui::GetWindowPos().y + 100), true);
  ImGui::TextUnformatted(text);
  if (!panel_.message.empty()) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "   %s", panel_.message.c_str());
  }
  ImGui::PopClipRect();
  ImGui::End();
  ImGui::PopStyleVar();
}

}  // namespace lineloc::app::gui
