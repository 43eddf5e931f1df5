#include "lineloc/app/gui/panels.h"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cstdio>
#include <vector>

namespace lineloc::app::gui {
namespace {

bool SliderDouble(const char* label, double* value, double lo, double hi, const char* format) {
  float v = static_cast<float>(*value);
  const bool changed =
      ImGui::SliderFloat(label, &v, static_cast<float>(lo), static_cast<float>(hi), format);
  if (changed) *value = v;
  return changed;
}

// SameLine() when a checkbox labelled `next` still fits on this line, so narrow panels wrap
// instead of cutting widgets off.
void SameLineIfFits(const char* next) {
  const ImGuiStyle& style = ImGui::GetStyle();
  const float width = ImGui::GetFrameHeight() + style.ItemInnerSpacing.x +
                      ImGui::CalcTextSize(next, nullptr, true).x;
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  if (ImGui::GetItemRectMax().x + style.ItemSpacing.x + width <= right) ImGui::SameLine();
}

// A combo over an enum's name table.
template <typename E, std::size_t N>
void EnumCombo(const char* label, const core::EnumName<E> (&table)[N], E* value) {
  if (!ImGui::BeginCombo(label, core::NameOf(table, *value))) return;
  for (const core::EnumName<E>& row : table) {
    if (ImGui::Selectable(row.name, row.value == *value)) *value = row.value;
  }
  ImGui::EndCombo();
}

}  // namespace

std::string ScriptName(std::string name) {
  for (char& c : name) {
    if (c == ' ') c = '_';
  }
  return name;
}

void RememberItem(PanelState* state, const std::string& name) {
  if (!ImGui::IsItemVisible()) return;  // scrolled away or clipped: a script cannot click it
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  // Half cut off at the window's edge is not clickable either: its middle lies outside.
  const float middle = 0.5f * (lo.y + hi.y), top = ImGui::GetWindowPos().y;
  if (middle < top || middle > top + ImGui::GetWindowHeight()) return;
  state->widgets[ScriptName(name)] = Rect{lo.x, lo.y, hi.x - lo.x, hi.y - lo.y};
}

void DrawSequencePanel(const DebugSession& session, PanelState* state, UiActions* actions) {
  const int k = session.current();
  const int last = session.frame_count() - 1;
  ImGui::Text("%d frames, %d tracked", session.frame_count(), session.tracked());
  if (ImGui::Button("|<")) actions->goto_frame = 0;
  RememberItem(state, "first");
  ImGui::SameLine();
  if (ImGui::Button("<")) actions->goto_frame = k - 1;
  RememberItem(state, "previous");
  ImGui::SameLine();
  if (ImGui::Button(state->playing ? "pause" : "play")) state->playing = !state->playing;
  RememberItem(state, "play");
  ImGui::SameLine();
  if (ImGui::Button(">")) actions->goto_frame = k + 1;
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
  if (ImGui::Button("frame map")) actions->frame_map_view = true;
  ImGui::SameLine();
  if (ImGui::Button("top down")) actions->top_down = true;
}

void DrawLayersPanel(const DebugSession& session, PanelState* state) {
  ViewToggles& t = state->toggles;
  // One row per layer: its toggle, then its opacity.
  if (ImGui::BeginTable("layer rows", 2, ImGuiTableFlags_SizingStretchProp)) {
    for (const auto& [layer, name] : kLayerNames) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::Checkbox(LayerLabel(layer), &t[layer].on);
      RememberItem(state, std::string("layer ") + name);
      ImGui::TableNextColumn();
      ImGui::SetNextItemWidth(-FLT_MIN);
      ImGui::SliderFloat((std::string("##opacity ") + name).c_str(), &t[layer].opacity, 0.0f, 1.0f,
                         "opacity %.2f");
      RememberItem(state, std::string("opacity ") + name);
    }
    ImGui::EndTable();
  }
  EnumCombo("map colours", kMapColorModeNames, &t.map_colors);
  EnumCombo("trajectory colours", kTrajectoryColorModeNames, &t.trajectory_colors);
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
  // The ambiguity rules (docs/tracking.md, "Near-parallel copies" and the fourteenth pass):
  // collinear 0 turns both off (the paper's matcher).
  changed |= SliderDouble("collinear (px)", &o.matcher.collinear_px, 0.0, 10.0, "%.1f");
  RememberItem(state, "collinear");
  changed |=
      SliderDouble("ambiguity margin (px)", &o.matcher.ambiguity_margin_px, 0.0, 30.0, "%.1f");
  RememberItem(state, "ambiguity margin");
  changed |=
      SliderDouble("second-best margin (px)", &o.matcher.second_best_margin_px, 0.0, 30.0, "%.1f");
  RememberItem(state, "second best margin");
  changed |= ImGui::SliderInt("second-best min lines", &o.matcher.second_best_min_lines, 0, 60);
  RememberItem(state, "second best min lines");
  ImGui::TextUnformatted("tracker");
  changed |= ImGui::SliderInt("window N", &o.window_size, 0, 20);
  changed |= ImGui::SliderInt("refinements", &o.refinement_iterations, 1, 5);
  changed |= SliderDouble("gate shrink", &o.refinement_shrink, 0.3, 1.0, "%.2f");
  changed |= ImGui::SliderInt("min pairs", &o.min_pairs, 3, 40);
  changed |= SliderDouble("max jump (m)", &o.max_jump_m, 0.05, 3.0, "%.2f");
  // The robust tracker's knobs (docs/tracking.md, fifth pass): 0 turns each off.
  changed |= SliderDouble("jump sigma", &o.max_jump_sigma, 0.0, 10.0, "%.1f");
  RememberItem(state, "jump sigma");
  changed |= SliderDouble("dead-reckoning sigma", &o.dead_reckoning_sigma, 0.0, 12.0, "%.1f");
  RememberItem(state, "dead reckoning sigma");
  changed |=
      SliderDouble("dead-reckoning pos sigma", &o.dead_reckoning_position_sigma, 0.0, 12.0, "%.1f");
  RememberItem(state, "dead reckoning position sigma");
  changed |= SliderDouble("motion prior (m/s^2)", &o.vio.acceleration_m_s2, 0.0, 3.0, "%.2f");
  RememberItem(state, "motion prior");
  changed |= ImGui::Checkbox("recovery", &o.recovery.enabled);
  RememberItem(state, "recovery");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.5f);
  changed |= SliderDouble("recovery jump sigma", &o.recovery.max_jump_sigma, 0.0, 10.0, "%.1f");
  RememberItem(state, "recovery jump sigma");
  changed |= ImGui::SliderInt("window hypotheses", &o.recovery.window_hypotheses, 0, 8);
  RememberItem(state, "window hypotheses");
  changed |= ImGui::SliderInt("lateral hypotheses", &o.recovery.window_lateral_hypotheses, 0, 8);
  RememberItem(state, "lateral hypotheses");
  changed |= ImGui::SliderInt("diagonal hypotheses", &o.recovery.window_diagonal_hypotheses, 0, 8);
  RememberItem(state, "diagonal hypotheses");
  changed |=
      ImGui::Checkbox("window hypothesis at the registered pose", &o.recovery.window_registration);
  RememberItem(state, "window registration");
  changed |= SliderDouble("registered turn (deg)", &o.recovery.window_registration_max_deg, 0.0,
                          30.0, "%.1f");
  RememberItem(state, "registered turn limit");
  // The same limit until the track has earned a solid anchor (every anchor is the start then).
  changed |= SliderDouble("start turn (deg)", &o.recovery.window_registration_start_max_deg, 0.0,
                          30.0, "%.1f");
  RememberItem(state, "registered start turn limit");
  // The third registration start's anchor: the last frame ending this many tracked frames in a
  // row (0: off; docs/tracking.md, thirteenth pass).
  changed |= ImGui::SliderInt("solid anchor run", &o.recovery.solid_anchor_run, 0, 30);
  RememberItem(state, "solid anchor run");
  // The position search about the dead reckoning when no registration verifies: its radius (0:
  // off; docs/tracking.md, fifteenth pass).
  changed |=
      SliderDouble("position search (m)", &o.recovery.position_search_radius_m, 0.0, 2.0, "%.2f");
  RememberItem(state, "position search");
  int mode = o.solver == core::SolverMode::kReference ? 1 : 0;
  if (ImGui::Combo("solver", &mode, "fast\0reference\0")) {
    o.solver = mode == 1 ? core::SolverMode::kReference : core::SolverMode::kFast;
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
  ImGui::Text("frame %d   t = %.3f s   %.2f ms", k, t.time_s, session.TrackMs(k));
  ImGui::TextWrapped("prediction: %s", core::PredictionSourceName(t.prediction_source));
  ImGui::Text("visible %d (clipped %d, culled %d)", t.visibility.kept + t.visibility.clipped,
              t.visibility.clipped, t.visibility.culled);
  ImGui::TextWrapped("pairs %d -> %d, window %d frames, cost %.3g", t.pairs_before_refinement,
                     t.pairs_after_refinement, t.window_frames, t.final_cost);
  ImGui::TextWrapped("jump vs prediction: %.3f m, %.2f deg", t.jump_m, t.jump_deg);
  // The confidence and what it was decided from (docs/tracking.md, "Confidence").
  const core::ConfidenceEvidence& e = t.evidence;
  const ImVec4 confidence_color =
      t.confidence == core::Confidence::kTracked ? ImVec4(0.5f, 0.9f, 0.5f, 1)
      : t.confidence == core::Confidence::kWeak  ? ImVec4(1, 0.8f, 0.2f, 1)
                                                 : ImVec4(1, 0.35f, 0.3f, 1);
  ImGui::PushStyleColor(ImGuiCol_Text, confidence_color);
  ImGui::TextWrapped(
      "%s: %d of %d expected pairs, %d fit (%.0f %%), rms %.2f px, spread %.2f, "
      "weak run %d, not tracked %d of the last %d",
      core::ConfidenceName(t.confidence), e.pairs, e.expected_pairs, e.inliers,
      100.0 * e.inlier_ratio, e.residual_rms_px, e.direction_spread, e.weak_run, e.recent_weak,
      session.options().recovery.recent_frames);
  ImGui::PopStyleColor();
  if (t.recovery.attempted) {
    ImGui::TextWrapped("recovery %s (%.0f ms; %d start%s on one %.0f ms distance field): %s",
                       t.recovery.accepted ? "accepted" : "refused", t.recovery.ms,
                       t.recovery.starts, t.recovery.starts == 1 ? "" : "s", t.recovery.field_ms,
                       t.recovery.detail.c_str());
    // Its plausibility: how far the registered pose is from the tracker's and from the VIO dead
    // reckoning since the last tracked frame, against the limits (0: none).
    const core::RecoveryAttempt& a = t.recovery;
    char anchored[64] = "no dead reckoning";
    if (a.dead_reckoning_jump_m >= 0) {
      std::snprintf(anchored, sizeof(anchored), "%.3f m / %.2f deg from the dead reckoning",
                    a.dead_reckoning_jump_m, a.dead_reckoning_jump_deg);
    }
    ImGui::TextWrapped(
        "registered %.3f m / %.2f deg from the tracker's pose, %s; limits %.3f m / "
        "%.2f deg (0: none)",
        a.jump_m, a.jump_deg, anchored, a.max_jump_m, a.max_jump_deg);
    if (a.solid_anchor_jump_m >= 0) {
      ImGui::TextWrapped(
          "%.3f m / %.2f deg from the dead reckoning since the solid anchor (%.1f s ago); its "
          "limits %.3f m / %.2f deg",
          a.solid_anchor_jump_m, a.solid_anchor_jump_deg, a.solid_anchor_age_s,
          a.solid_anchor_max_jump_m, a.solid_anchor_max_jump_deg);
    }
    if (a.starts > 1) {
      const char* judged = a.from_position_search  ? "position search's"
                           : a.from_solid_anchor   ? "solid anchor's"
                           : a.from_dead_reckoning ? "dead reckoning's"
                                                   : "tracker's";
      char searched[64] = "";  // (the solid anchor's start may not have run then)
      if (a.position_search_radius_m > 0) {
        std::snprintf(searched, sizeof(searched), " or positions searched within %.2f m",
                      a.position_search_radius_m);
      }
      ImGui::TextWrapped(
          "registered %d times (the tracker's pose, the dead reckoning%s%s); the %s "
          "start is judged",
          a.starts, a.starts > 2 ? ", the solid anchor's" : "", searched, judged);
    }
    // Window hypotheses (tried when the registration was not accepted): the best move of the
    // whole window, a shift in the camera frame or onto the registered pose, and its fitting
    // pairs against the unmoved window's.
    if (a.window_tried) {
      char best[64];
      if (a.window_registered) {
        std::snprintf(best, sizeof(best), "onto the registered pose");
      } else {
        const Eigen::Vector3d& d = a.window_shift_cam;
        std::snprintf(best, sizeof(best), "(%+.2f, %+.2f, %+.2f) m (camera x, y, optical axis)",
                      d.x(), d.y(), d.z());
      }
      ImGui::TextWrapped("window hypotheses: best %s: %d fitting pairs, unmoved %d (%s)", best,
                         a.window_score, a.window_base_score,
                         a.window_accepted ? "accepted, the window moved" : "not enough");
    }
    // The hypothesis at the registered pose, when its turn from the nearest anchor kept it out.
    if (a.window_registration_turn_deg >= 0 && a.window_registration_limit_deg > 0 &&
        a.window_registration_turn_deg > a.window_registration_limit_deg) {
      ImGui::TextWrapped(
          "the window was not moved onto the registered pose: turned %.3g deg from the nearest "
          "anchor, more than the %.3g deg allowed",
          a.window_registration_turn_deg, a.window_registration_limit_deg);
    }
  }
  if (result->is_fallback()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.5f, 0.2f, 1));
    ImGui::TextWrapped("fallback: %s (%s)", core::FallbackName(result->fallback),
                       result->fallback_detail.c_str());
    ImGui::PopStyleColor();
  }
  const core::PoseDegeneracy& d = t.degeneracy;
  const bool weak = d.direction_spread < 0.15 || d.condition > 1e6;
  ImGui::PushStyleColor(ImGuiCol_Text,
                        weak ? ImVec4(1, 0.8f, 0.2f, 1) : ImVec4(0.7f, 0.9f, 0.7f, 1));
  ImGui::TextWrapped("%s: min eig %.3g, cond %.3g, direction spread %.2f",
                     weak ? "POORLY CONSTRAINED" : "constraints", d.min_eigenvalue, d.condition,
                     d.direction_spread);
  ImGui::PopStyleColor();
  if (const auto gt = session.GroundTruthCamFromMap(k)) {
    const core::Rigid3d est = result->cam_from_map.Inverse(), truth = gt->Inverse();
    ImGui::TextWrapped("error vs ground truth: %.3f m, %.2f deg",
                       core::TranslationDistance(est, truth),
                       core::RotationDistanceDeg(est, truth));
  }
  for (size_t r = 0; r < t.rounds.size(); ++r) {
    const core::RefinementRound& round = t.rounds[r];
    ImGui::TextWrapped("round %zu: gates %.1f deg %.1f px, %d pairs", r, round.max_angle_deg,
                       round.max_distance_px, round.window_pairs);
    ImGui::TextWrapped("  %s", round.summary.BriefReport().c_str());
  }
  if (ImGui::Button("register this frame and restart")) actions->register_frame = true;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("wide-basin registration from the current pose");
  if (!state.message.empty()) ImGui::TextWrapped("%s", state.message.c_str());
}

void StepScrubber(const DebugSession& session, int delta, ViewToggles* toggles) {
  const core::FrameResult* result = session.Result(session.current());
  if (!result) return;
  // Positions 0..n-1 are the iterates, n is the result (scrub_step -1).
  const int n = static_cast<int>(IterationSteps(result->trace).size());
  const int at = toggles->scrub_step < 0 ? n : toggles->scrub_step;
  const int next = std::clamp(at + delta, 0, n);
  toggles->scrub_step = next == n ? -1 : next;
}

void DrawIterationScrubber(const DebugSession& session, PanelState* state) {
  const core::FrameResult* result = session.Result(session.current());
  if (!result) return;
  ViewToggles& t = state->toggles;
  const int n = static_cast<int>(IterationSteps(result->trace).size());
  if (t.scrub_step >= n) t.scrub_step = -1;
  int at = t.scrub_step < 0 ? n : t.scrub_step;
  if (ImGui::Button("[##scrub back")) StepScrubber(session, -1, &t);
  RememberItem(state, "scrub back");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - ImGui::GetFrameHeight() - 8.0f);
  if (ImGui::SliderInt("##iteration scrubber", &at, 0, n, at == n ? "result" : "iterate %d")) {
    t.scrub_step = at >= n ? -1 : at;
  }
  RememberItem(state, "scrub slider");
  ImGui::SameLine();
  if (ImGui::Button("]##scrub forward")) StepScrubber(session, 1, &t);
  RememberItem(state, "scrub forward");
  const std::string text = ScrubText(result->trace, t);
  ImGui::TextWrapped(
      "%s", text.empty() ? "the result (keys [ ] step the solver iterates)" : text.c_str());
}

namespace {

// The inspector's rows after the gate and selection filters, sorted by the table's sort spec.
std::vector<int> InspectorRows(const std::vector<core::CandidateRecord>& candidates,
                               const PanelState& state, const ImGuiTableSortSpecs* sort) {
  std::vector<int> rows;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const core::CandidateRecord& c = candidates[i];
    if (state.gate_filter >= 0 && c.gate != state.gate_filter) continue;
    if (state.selected_only && c.line2d_index != state.toggles.selected_line2d &&
        c.map_id != state.toggles.selected_map_id) {
      continue;
    }
    rows.push_back(static_cast<int>(i));
  }
  if (sort == nullptr || sort->SpecsCount == 0) return rows;
  const ImGuiTableColumnSortSpecs& spec = sort->Specs[0];
  auto key = [&](int i) -> double {
    const core::CandidateRecord& c = candidates[i];
    switch (spec.ColumnIndex) {
      case 0:
        return static_cast<double>(c.line2d_index);
      case 1:
        return static_cast<double>(c.map_id);
      case 2:
        return c.angle_deg;
      case 3:
        return c.distance_px;
      case 4:
        return c.overlap_px;
      default:
        return static_cast<double>(c.gate);
    }
  };
  const bool ascending = spec.SortDirection != ImGuiSortDirection_Descending;
  std::stable_sort(rows.begin(), rows.end(),
                   [&](int a, int b) { return ascending ? key(a) < key(b) : key(a) > key(b); });
  return rows;
}

}  // namespace

std::vector<std::string> GateFilterNames() {
  std::vector<std::string> names = {"all"};
  // The core's gate names in enum order; GateName answers "unknown" past the last gate.
  for (int g = 0;; ++g) {
    const std::string name = core::GateName(static_cast<core::CandidateRecord::Gate>(g));
    if (name == "unknown") break;
    names.push_back(name);
  }
  return names;
}

int DrawMatchInspector(const DebugSession& session, PanelState* state) {
  const core::FrameResult* result = session.Result(session.current());
  if (!result) return 0;
  const auto& candidates = result->trace.final_candidates;
  static const std::vector<std::string> gates = GateFilterNames();
  int filter = state->gate_filter + 1;
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8);
  auto gate_name = [](void* names, int i, const char** out) {
    *out = (*static_cast<const std::vector<std::string>*>(names))[i].c_str();
    return true;
  };
  if (ImGui::Combo("gate", &filter, gate_name, const_cast<std::vector<std::string>*>(&gates),
                   static_cast<int>(gates.size()))) {
    state->gate_filter = filter - 1;
  }
  SameLineIfFits("selected lines only");
  ImGui::Checkbox("selected lines only", &state->selected_only);
  RememberItem(state, "selected only");
  constexpr ImGuiTableFlags kFlags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg |
                                     ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingStretchProp |
                                     ImGuiTableFlags_Sortable;
  const float rows_h = ImGui::GetContentRegionAvail().y - ImGui::GetTextLineHeightWithSpacing();
  // Filled in below; the count is drawn under the table, so measure first.
  if (!ImGui::BeginTable("candidates", 6, kFlags, ImVec2(0, std::max(40.0f, rows_h)))) return 0;
  ImGui::TableSetupScrollFreeze(0, 1);
  for (const char* name : {"2D", "map", "angle", "d px", "overlap", "gate"})
    ImGui::TableSetupColumn(name);
  ImGui::TableHeadersRow();
  const std::vector<int> rows = InspectorRows(candidates, *state, ImGui::TableGetSortSpecs());
  ImGuiListClipper clipper;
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
      if (row == 0) RememberItem(state, "inspector row 0");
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
  const float table_h = ImGui::GetWindowHeight();  // the table's scrolling child
  ImGui::EndTable();
  ImGui::Text("%zu of %zu candidates shown", rows.size(), candidates.size());
  const float row_h = ImGui::GetTextLineHeightWithSpacing() + 2.0f;
  return std::max(0, static_cast<int>(table_h / row_h) - 1);  // minus the header row
}

void DrawSelectionPanel(const DebugSession& session, const PanelState& state) {
  const int k = session.current();
  const core::FrameInput* input = session.Input(k);
  const core::FrameResult* result = session.Result(k);
  const int line = state.toggles.selected_line2d, id = state.toggles.selected_map_id;
  if (line < 0 && id < 0) {
    ImGui::TextWrapped("click a line in the image or the map view, or an inspector row");
    return;
  }
  if (input && line >= 0 && line < static_cast<int>(input->lines.size())) {
    const core::Segment2d& s = input->lines[line];
    ImGui::TextWrapped("2D line %d: (%.1f, %.1f) - (%.1f, %.1f) px, length %.1f px", line, s.p1.x(),
                       s.p1.y(), s.p2.x(), s.p2.y(), s.Length());
  }
  const core::LineMap& map = session.inputs().map;
  if (id >= 0 && id < static_cast<int>(map.size())) {
    const core::Segment3d& s = map.segments[id];
    const char* state_name = "not visible";
    if (result) {
      for (const core::VisibleLine& v : result->trace.visible_lines) {
        if (v.map_id != id) continue;
        state_name = v.state == core::VisibleLine::kCulled    ? "culled"
                     : v.state == core::VisibleLine::kClipped ? "clipped"
                                                              : "kept";
      }
    }
    ImGui::TextWrapped("map line %d (%s): (%.2f, %.2f, %.2f) - (%.2f, %.2f, %.2f) m, length %.2f m",
                       id, state_name, s.p1.x(), s.p1.y(), s.p1.z(), s.p2.x(), s.p2.y(), s.p2.z(),
                       s.Length());
  }
  if (!result) return;
  for (const core::LineMatch& m : result->trace.final_matches) {
    if (m.line2d_index == line || m.map_id == id) {
      ImGui::TextWrapped("matched: 2D line %d <-> map line %d", m.line2d_index, m.map_id);
    }
  }
}

}  // namespace lineloc::app::gui
