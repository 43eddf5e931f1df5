// The what-if panel (options pinned as A against the sliders' B on the current frame) and the
// colour legend; split from panels.cpp.
#include "lineloc/app/gui/panels.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>

namespace lineloc::app::gui {

namespace {

ImVec4 ToImVec4(render::Rgba c) { return ImVec4(c.r / 255.f, c.g / 255.f, c.b / 255.f, 1.f); }

// The numbers of one what-if column.
struct WhatIfColumn {
  int pairs = 0;
  double cost = 0;
  std::string outcome;
  std::optional<double> error_m, error_deg;
};

WhatIfColumn ColumnOf(const DebugSession& session, const core::FrameResult& r) {
  WhatIfColumn c;
  c.pairs = r.trace.pairs_after_refinement;
  c.cost = r.trace.final_cost;
  c.outcome = std::string(core::ConfidenceName(r.trace.confidence)) +
              (r.is_fallback() ? std::string(", ") + core::FallbackName(r.fallback) : "");
  if (const auto gt = session.GroundTruthCamFromMap(session.current())) {
    c.error_m = core::TranslationDistance(r.cam_from_map.Inverse(), gt->Inverse());
    c.error_deg = core::RotationDistanceDeg(r.cam_from_map.Inverse(), gt->Inverse());
  }
  return c;
}

}  // namespace

void DrawWhatIfPanel(const DebugSession& session, const WhatIf& what_if, PanelState* state,
                     UiActions* actions) {
  if (ImGui::Button("pin options as A")) actions->pin_a = true;
  RememberItem(state, "pin a");
  const core::FrameResult* b = session.Result(session.current());
  if (!what_if.a || !what_if.result_a || !b) {
    ImGui::TextWrapped(
        "pin the current options as A, then move the sliders (B): the frame is "
        "re-run with both");
    return;
  }
  const WhatIfColumn ca = ColumnOf(session, *what_if.result_a), cb = ColumnOf(session, *b);
  if (ImGui::BeginTable("what-if rows", 3, ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg)) {
    for (const char* h : {"", "A (pinned)", "B (sliders)"}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    auto row = [](const char* name, const std::string& a, const std::string& b) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(name);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(a.c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(b.c_str());
    };
    auto num = [](const char* format, std::optional<double> v) {
      if (!v) return std::string("-");
      char text[64];
      std::snprintf(text, sizeof(text), format, *v);
      return std::string(text);
    };
    row("pairs", std::to_string(ca.pairs), std::to_string(cb.pairs));
    row("cost (px^2)", num("%.4g", ca.cost), num("%.4g", cb.cost));
    row("outcome", ca.outcome, cb.outcome);
    row("error (m)", num("%.3f", ca.error_m), num("%.3f", cb.error_m));
    row("error (deg)", num("%.2f", ca.error_deg), num("%.2f", cb.error_deg));
    ImGui::EndTable();
  }
  const core::Rigid3d a_pose = what_if.result_a->cam_from_map.Inverse();
  const core::Rigid3d b_pose = b->cam_from_map.Inverse();
  ImGui::Text("pose B - A: %.3f m, %.2f deg", core::TranslationDistance(a_pose, b_pose),
              core::RotationDistanceDeg(a_pose, b_pose));
  ImGui::TextWrapped("orange in the image: A's pairs at A's pose");
  if (ImGui::Button("keep A")) actions->keep_a = true;
  RememberItem(state, "keep a");
  ImGui::SameLine();
  if (ImGui::Button("keep B")) actions->keep_b = true;
  RememberItem(state, "keep b");
}

void DrawLegend() {
  const std::pair<const char*, render::Rgba> entries[] = {
      {"2D line, matched", colors::kLine2dMatched},
      {"2D line, unmatched", colors::kLine2dUnmatched},
      {"map line, kept (state colours)", colors::kMapVisible},
      {"map line, clipped (state colours)", colors::kMapClipped},
      {"map line, culled / not visible", colors::kMapCulled},
      {"pair: map line and leader line", colors::kMapMatched},
      {"map at the prediction", colors::kPrediction},
      {"map at ground truth", colors::kGroundTruthProjection},
      {"pair, Huber weight 1 (inlier)", colors::kInlier},
      {"pair, down-weighted (weight -> 0)", colors::kDownWeighted},
      {"map line never matched", colors::kNeverMatched},
      {"selected", colors::kSelected},
      {"tracked", colors::kTracked},
      {"VIO prior", colors::kPrior},
      {"ground truth", colors::kGroundTruth},
      {"camera at the scrubbed iterate", colors::kScrubbed},
      {"what-if A: its pairs at its pose", colors::kPinnedA}};
  for (const auto& [name, color] : entries) {
    ImGui::ColorButton(name, ToImVec4(color), ImGuiColorEditFlags_NoTooltip, ImVec2(12, 12));
    ImGui::SameLine();
    ImGui::TextUnformatted(name);
  }
  // The colour map of height, match count and trajectory error: low on the left.
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 at = ImGui::GetCursorScreenPos();
  constexpr int kSteps = 32;
  const float w = std::max(64.0f, ImGui::GetContentRegionAvail().x * 0.5f) / kSteps;
  for (int i = 0; i < kSteps; ++i) {
    const ImVec4 c = ToImVec4(render::ColorMap(static_cast<float>(i) / (kSteps - 1)));
    draw->AddRectFilled(ImVec2(at.x + i * w, at.y), ImVec2(at.x + (i + 1) * w, at.y + 12),
                        ImGui::ColorConvertFloat4ToU32(c));
  }
  ImGui::Dummy(ImVec2(kSteps * w, 12));
  ImGui::TextUnformatted("low -> high: height, match count, error");
}

}  // namespace lineloc::app::gui
