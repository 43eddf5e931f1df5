#pragma once

// The GUI's ImGui panels. Each is a function of read-only session state plus the panel's own UI
// state; what the user asks for comes back as UiActions, applied by the app loop afterwards.
// Panels do no I/O, no GL and no tracking.

#include "lineloc/app/gui/debug_session.h"
#include "lineloc/app/gui/gui_layout.h"
#include "lineloc/app/gui/gui_scenes.h"
#include "lineloc/app/gui/labelling_ui.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lineloc::app::gui {

// What-if A/B: options pinned as A; the frame re-run with them, next to the frame as shown
// (B: the sliders' options).
struct WhatIf {
  std::optional<core::TrackerOptions> a;  // pinned; nullopt: no comparison
  int frame = -1;                         // the frame result_a is of
  std::optional<core::FrameResult> result_a;
};

struct PanelState {
  core::TrackerOptions edited;  // the options as the sliders show them
  bool live_rerun = true;       // re-run the frame while a slider moves
  bool playing = false;
  int gate_filter = -1;        // match inspector: -1 all, else a CandidateRecord::Gate
  bool selected_only = false;  // match inspector: only rows of the selected lines
  ViewToggles toggles;
  std::string message;     // last error or note, shown in the status line
  bool labelling = false;  // clicks in the image and map views label 2D-3D pairs
  // Screen boxes of the named controls drawn this frame, for scripts (`click widget NAME`).
  std::map<std::string, Rect> widgets;
};

// A name as scripts write it: spaces become underscores ("frame slider" -> frame_slider).
std::string ScriptName(std::string name);
// Records the last ImGui item's box under ScriptName(name) in state->widgets.
void RememberItem(PanelState* state, const std::string& name);

struct UiActions {
  std::optional<int> goto_frame;
  bool rerun = false;           // re-run the current frame with PanelState::edited
  bool reset_options = false;   // back to the options the session was opened with
  bool frame_map_view = false;  // re-centre the map view
  bool top_down = false;
  LabellingActions labelling;   // the labelling panel's (LabellingUi::DrawPanel)
  bool register_frame = false;  // wide-basin registration of this frame, then restart from it
  bool reset_layout = false;    // splitters and image zoom back to their defaults
  bool save_session = false;    // write the session file (status bar)
  bool pin_a = false;           // what-if: pin the sliders' options as A
  bool keep_a = false;          // what-if: back to A (re-run the frame with it), unpin
  bool keep_b = false;          // what-if: keep the sliders' options, unpin

  bool operator==(const UiActions&) const = default;
};

void DrawSequencePanel(const DebugSession& session, PanelState* state, UiActions* actions);
// The image view's layers (ViewToggles) and the refinement round whose matches are shown.
void DrawLayersPanel(const DebugSession& session, PanelState* state);
void DrawOptionsPanel(PanelState* state, UiActions* actions);
void DrawFramePanel(const DebugSession& session, const PanelState& state, UiActions* actions);
// The iteration scrubber: a slider over every solver iterate of every refinement round of the
// frame (last position: the result), its round, iteration and cost; keys [ and ] step it.
void DrawIterationScrubber(const DebugSession& session, PanelState* state);
// Steps the scrubber by `delta` iterates (from the result, -1 goes to the last iterate).
void StepScrubber(const DebugSession& session, int delta, ViewToggles* toggles);
// The candidate pairs of the frame: gate filter, "selected lines only", sortable columns, the
// filtered count. Returns how many rows the table shows at once (layout tests).
int DrawMatchInspector(const DebugSession& session, PanelState* state);
// The inspector's gate filter entries: "all", then every gate the core names (core::GateName),
// in CandidateRecord::Gate order (gate_filter = entry - 1).
std::vector<std::string> GateFilterNames();
// Readout of the selected 2D line and map line: ids, endpoints, length, visibility, match.
void DrawSelectionPanel(const DebugSession& session, const PanelState& state);
void DrawLegend();
// What-if A/B: pin, the two results side by side (pairs, cost, fallback, confidence, error
// against ground truth, the pose delta B - A), keep either.
void DrawWhatIfPanel(const DebugSession& session, const WhatIf& what_if, PanelState* state,
                     UiActions* actions);

}  // namespace lineloc::app::gui
