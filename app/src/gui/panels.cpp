#include "lineloc/app/gui/panels.h"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cstdio>
#include <vector>

namespace lineloc::app::gui {
namespace {

ImVec4 ToImVec4(render::Rgba c) { return ImVec4(c.r / 255.f, c.g / 255.f, c.b / 255.f, 1.f); }

bool SliderDouble(const char* label, double* value, double lo, double hi, const char* format) {
  float v = static_cast<float>(*value);
  const bool changed =
      ImGui::SliderFloat(label, &v, static_cast<float>(lo), static_cast<float>(hi), format);
  if (changed) *value = v;
  return changed;
}

}  // namespace

void RememberItem(PanelState* state, const std::string& name) {
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  state->widgets[name] = Rect{lo.x, lo.y, hi.x - lo.x, hi.y - lo.y};
}

void DrawSequencePanel(const DebugSession& session, PanelState* state, UiActions* actions) {
  const int k = session.current();
  const int last = session.frame_count() - 1;
  ImGui::Text("%d frames, %d tracked", session.frame_count(), session.tracked());
  if (ImGui::Button("|<")) actions->goto_frame = 0;
  RememberItem(state, "first");
  ImGui::SameLine();
  if (ImGui::Button("<") || ImGui::IsKeyPressed(ImGuiKey_LeftArrow)) actions->goto_frame = k - 1;
  RememberItem(state, "previous");
  ImGui::SameLine();
  if (ImGui::Button(state->playing ? "pause" : "play")) state->playing = !state->playing;
  RememberItem(state, "play");
  ImGui::SameLine();
  if (ImGui::Button(">") || ImGui::IsKeyPressed(ImGuiKey_RightArrow)) actions->goto_frame = k + 1;
  RememberItem(state, "next");
  ImGui::SameLine();
  if (ImGui::Button(">|")) actions->goto_frame = last;
  RememberItem(state, "last");
  // The label is hidden (##): a visible "frame" would share its ID with the "frame" section.
  int slider = k;
  ImGui::SetNextItemWidth(-FLT_MIN);
  if (ImGui::SliderInt("##frame slider", &slider, 0, last, "frame %d") && slider != k)
    actions->goto_frame = slider;
  RememberItem(state, "frame slider");
  if (state->playing && k < last) actions->goto_frame = k + 1;
  if (state->playing && k >= last) state->playing = false;
  ImGui::Checkbox("prior", &state->toggles.show_prior);
  ImGui::SameLine();
  ImGui::Checkbox("tracked", &state->toggles.show_tracked);
  ImGui::SameLine();
  ImGui::Checkbox("ground truth", &state->toggles.show_groundtruth);
  if (ImGui::Button("frame map")) actions->frame_map_view = true;
  ImGui::SameLine();
  if (ImGui::Button("top down")) actions->top_down = true;
}

void DrawLayersPanel(const DebugSession& session, PanelState* state) {
  ViewToggles& t = state->toggles;
  ImGui::Checkbox("2D lines", &t.show_lines2d);
  ImGui::SameLine();
  ImGui::Checkbox("matches", &t.show_matches);
  ImGui::SameLine();
  ImGui::Checkbox("visible map lines", &t.show_visible);
  ImGui::Checkbox("culled map lines", &t.show_culled);
  ImGui::SameLine();
  ImGui::Checkbox("map at ground truth", &t.show_groundtruth_projection);
  const core::FrameResult* result = session.Result(session.current());
  const int rounds = result ? static_cast<int>(result->trace.rounds.size()) : 0;
  t.round = std::clamp(t.round, -1, rounds - 1);
  ImGui::SliderInt("matches of round", &t.round, -1, std::max(0, rounds - 1),
                   t.round < 0 ? "final" : "%d");
}

void DrawOptionsPanel(PanelState* state, UiActions* actions) {
  core::TrackerOptions& o = state->edited;
  bool changed = false;
  ImGui::TextUnformatted("matching gates");
  changed |= SliderDouble("theta0 (deg)", &o.matcher.max_angle_deg, 0.5, 30.0, "%.1f");
  changed |= SliderDouble("d0 (px)", &o.matcher.max_distance_px, 1.0, 100.0, "%.1f");
  changed |= SliderDouble("length ratio", &o.matcher.min_length_ratio, 0.0, 1.0, "%.2f");
  changed |= SliderDouble("overlap ratio", &o.matcher.min_overlap_ratio, 0.0, 1.0, "%.2f");
  changed |= ImGui::SliderInt("M0 max pairs", &o.matcher.max_pairs, 8, 200);
  ImGui::TextUnformatted("tracker");
  changed |= ImGui::SliderInt("window N", &o.window_size, 0, 20);
  changed |= ImGui::SliderInt("refinements", &o.refinement_iterations, 1, 5);
  changed |= SliderDouble("gate shrink", &o.refinement_shrink, 0.3, 1.0, "%.2f");
  changed |= ImGui::SliderInt("min pairs", &o.min_pairs, 3, 40);
  changed |= SliderDouble("max jump (m)", &o.max_jump_m, 0.05, 3.0, "%.2f");
  int mode = o.Mode() == core::SolverMode::kReference ? 1 : 0;
  if (ImGui::Combo("solver", &mode, "fast\0reference\0")) {
    o.SetMode(mode == 1 ? core::SolverMode::kReference : core::SolverMode::kFast);
    changed = true;
  }
  ImGui::Checkbox("live re-run", &state->live_rerun);
  ImGui::SameLine();
  if (ImGui::Button("re-run frame")) actions->rerun = true;
  ImGui::SameLine();
  if (ImGui::Button("defaults")) actions->reset_options = true;
  std::string error;
  if (!o.IsValid(&error)) {
    ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", error.c_str());
  } else if (changed && state->live_rerun) {
    actions->rerun = true;
  }
}

void DrawFramePanel(const DebugSession& session, const PanelState& state, UiActions* actions) {
  const int k = session.current();
  const core::FrameResult* result = session.Result(k);
  if (!result) {
    ImGui::TextUnformatted("no frame tracked yet");
    return;
  }
  const core::FrameTrace& t = result->trace;
  ImGui::Text("t = %.3f s   %.2f ms   prediction: %s", t.time_s, session.TrackMs(k),
              core::PredictionSourceName(t.prediction_source));
  ImGui::Text("visible %d (clipped %d, culled %d)", t.visibility.kept + t.visibility.clipped,
              t.visibility.clipped, t.visibility.culled);
  ImGui::Text("pairs %d -> %d, window %d frames, cost %.3g", t.pairs_before_refinement,
              t.pairs_after_refinement, t.window_frames, t.final_cost);
  ImGui::Text("jump vs prediction: %.3f m, %.2f deg", t.jump_m, t.jump_deg);
  if (result->is_fallback()) {
    ImGui::TextColored(ImVec4(1, 0.5f, 0.2f, 1), "fallback: %s (%s)",
                       core::FallbackName(result->fallback), result->fallback_detail.c_str());
  }
  const core::PoseDegeneracy& d = t.degeneracy;
  const bool weak = d.direction_spread < 0.15 || d.condition > 1e6;
  ImGui::TextColored(weak ? ImVec4(1, 0.8f, 0.2f, 1) : ImVec4(0.7f, 0.9f, 0.7f, 1),
                     "%s: min eig %.3g, cond %.3g, direction spread %.2f",
                     weak ? "POORLY CONSTRAINED" : "constraints", d.min_eigenvalue, d.condition,
                     d.direction_spread);
  if (const auto gt = session.GroundTruthCamFromMap(k)) {
    const core::Rigid3d est = result->cam_from_map.Inverse(), truth = gt->Inverse();
    ImGui::Text("error vs ground truth: %.3f m, %.2f deg", core::TranslationDistance(est, truth),
                core::RotationDistanceDeg(est, truth));
  }
  for (size_t r = 0; r < t.rounds.size(); ++r) {
    const core::RefinementRound& round = t.rounds[r];
    ImGui::Text("round %zu: gates %.1f deg %.1f px, %d pairs", r, round.max_angle_deg,
                round.max_distance_px, round.window_pairs);
    ImGui::TextWrapped("  %s", round.summary.BriefReport().c_str());
  }
  if (ImGui::Button("register this frame (wide basin) and restart")) actions->register_frame = true;
  if (!state.message.empty()) ImGui::TextWrapped("%s", state.message.c_str());
}

void DrawMatchInspector(const DebugSession& session, PanelState* state) {
  const core::FrameResult* result = session.Result(session.current());
  if (!result) return;
  const auto& candidates = result->trace.final_candidates;
  const char* gates = "all\0accepted\0angle\0distance\0length\0overlap\0not best\0over budget\0";
  int filter = state->gate_filter + 1;
  if (ImGui::Combo("gate", &filter, gates)) state->gate_filter = filter - 1;
  ImGui::SameLine();
  ImGui::Text("%zu candidates", candidates.size());
  constexpr ImGuiTableFlags kFlags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg |
                                     ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingFixedFit;
  if (!ImGui::BeginTable("candidates", 6, kFlags, ImVec2(0, 0))) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  for (const char* name : {"2D", "map", "angle", "d px", "overlap", "gate"})
    ImGui::TableSetupColumn(name);
  ImGui::TableHeadersRow();
  ImGuiListClipper clipper;
  std::vector<int> rows;
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (state->gate_filter < 0 || candidates[i].gate == state->gate_filter)
      rows.push_back(static_cast<int>(i));
  }
  clipper.Begin(static_cast<int>(rows.size()));
  while (clipper.Step()) {
    for (int row = clipper.DisplayStart; row < clipper.DisplayEnd; ++row) {
      const core::CandidateRecord& c = candidates[rows[row]];
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      char id[32];
      std::snprintf(id, sizeof(id), "%d##%d", c.line2d_index, rows[row]);
      const bool selected = c.line2d_index == state->toggles.selected_line2d &&
                            c.map_id == state->toggles.selected_map_id;
      if (ImGui::Selectable(id, selected, ImGuiSelectableFlags_SpanAllColumns)) {
        state->toggles.selected_line2d = c.line2d_index;
        state->toggles.selected_map_id = c.map_id;
      }
      ImGui::TableNextColumn();
      ImGui::Text("%d", c.map_id);
      ImGui::TableNextColumn();
      ImGui::Text("%.1f", c.angle_deg);
      ImGui::TableNextColumn();
      ImGui::Text("%.1f", c.distance_px);
      ImGui::TableNextColumn();
      ImGui::Text("%.0f", c.overlap_px);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(core::GateName(c.gate));
    }
  }
  ImGui::EndTable();
}

void DrawLabellingPanel(const PairLabeller& labeller, PanelState* state, UiActions* actions) {
  ImGui::Checkbox("label pairs in the image view", &state->labelling);
  ImGui::TextWrapped(state->labelling
                         ? (labeller.pending() ? "now click where that map point is in the image"
                                               : "click a map line near the end you want")
                         : "turn on, then click a map line's end and its pixel, >= 4 times");
  const auto& pairs = labeller.pairs().pairs;
  ImGui::Text("%zu pairs, autosaved to %s", pairs.size(),
              labeller.autosave_path().string().c_str());
  for (size_t i = 0; i < pairs.size(); ++i) {
    const core::PointPair& p = pairs[i];
    ImGui::Text("%zu: line %d (%.2f, %.2f, %.2f) -> (%.1f, %.1f)", i + 1, p.map_line_id,
                p.point_in_map.x(), p.point_in_map.y(), p.point_in_map.z(), p.pixel.x(),
                p.pixel.y());
  }
  if (ImGui::Button("undo last")) actions->undo_pair = true;
  ImGui::SameLine();
  if (ImGui::Button("solve PnP")) actions->solve_pnp = true;
  ImGui::SameLine();
  if (ImGui::Button("use as initial pose")) actions->use_pnp_pose = true;
  if (!state->pnp_report.empty()) ImGui::TextWrapped("%s", state->pnp_report.c_str());
}

void DrawLegend() {
  const std::pair<const char*, render::Rgba> entries[] = {
      {"2D line, matched", colors::kLine2dMatched},
      {"2D line, unmatched", colors::kLine2dUnmatched},
      {"map line, visible", colors::kMapVisible},
      {"map line, matched", colors::kMapMatched},
      {"selected", colors::kSelected},
      {"tracked", colors::kTracked},
      {"VIO prior", colors::kPrior},
      {"ground truth", colors::kGroundTruth}};
  for (const auto& [name, color] : entries) {
    ImGui::ColorButton(name, ToImVec4(color), ImGuiColorEditFlags_NoTooltip, ImVec2(12, 12));
    ImGui::SameLine();
    ImGui::TextUnformatted(name);
  }
}

}  // namespace lineloc::app::gui
