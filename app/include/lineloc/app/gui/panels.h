#pragma once

// The GUI's ImGui panels. Each is a function of read-only session state plus the panel's own UI
// state; what the user asks for comes back as UiActions, applied by the app loop afterwards.
// Panels do no I/O, no GL and no tracking.

#include "lineloc/app/gui/debug_session.h"
#include "lineloc/app/gui/gui_layout.h"
#include "lineloc/app/gui/gui_scenes.h"
#include "lineloc/app/gui/pair_labeller.h"

#include <map>
#include <optional>
#include <string>

namespace lineloc::app::gui {

struct PanelState {
  core::TrackerOptions edited;  // the options as the sliders show them
  bool live_rerun = true;       // re-run the frame while a slider moves
  bool playing = false;
  int gate_filter = -1;  // match inspector: -1 all, else a CandidateRecord::Gate
  ViewToggles toggles;
  std::string message;     // last error or note, shown in the status line
  bool labelling = false;  // clicks in the image view label 2D-3D pairs
  std::string pnp_report;  // the last PnP result
  // Screen boxes of the named controls drawn this frame, for scripts (`click widget NAME`).
  std::map<std::string, Rect> widgets;
};

// Records the last ImGui item's box under `name` in state->widgets.
void RememberItem(PanelState* state, const std::string& name);

struct UiActions {
  std::optional<int> goto_frame;
  bool rerun = false;           // re-run the current frame with PanelState::edited
  bool reset_options = false;   // back to the options the session was opened with
  bool frame_map_view = false;  // re-centre the map view
  bool top_down = false;
  bool undo_pair = false;       // remove the last labelled pair
  bool solve_pnp = false;       // EPnP on the labelled pairs (shows the result)
  bool use_pnp_pose = false;    // restart tracking at this frame from the PnP pose
  bool register_frame = false;  // wide-basin registration of this frame, then restart from it
};

void DrawSequencePanel(const DebugSession& session, PanelState* state, UiActions* actions);
// The image view's layers (ViewToggles) and the refinement round whose matches are shown.
void DrawLayersPanel(const DebugSession& session, PanelState* state);
void DrawOptionsPanel(PanelState* state, UiActions* actions);
void DrawFramePanel(const DebugSession& session, const PanelState& state, UiActions* actions);
void DrawMatchInspector(const DebugSession& session, PanelState* state);
void DrawLegend();
void DrawLabellingPanel(const PairLabeller& labeller, PanelState* state, UiActions* actions);

}  // namespace lineloc::app::gui
