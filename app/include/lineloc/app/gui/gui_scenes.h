#pragma once

// A tracked frame's trace -> the GUI's draw lists: the image view (2D lines, projected map
// lines, matches, in undistorted pixels) and the map view (map, trajectories, frustums).

#include "lineloc/app/gui/debug_session.h"
#include "lineloc/app/gui/gui_layers.h"
#include "lineloc/app/gui/pair_labeller.h"
#include "lineloc/render/scene.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace lineloc::app::gui {

// What the views show; the panels edit it.
struct ViewToggles {
  std::array<LayerState, kLayerCount> layers = DefaultLayers();
  MapColorMode map_colors = MapColorMode::kState;
  TrajectoryColorMode trajectory_colors = TrajectoryColorMode::kSolid;
  int round = -1;  // refinement round whose matches are shown; -1: the final ones
  // Iteration scrubber: index into IterationSteps(trace) whose pose and round the image view
  // draws the map at; -1: the result.
  int scrub_step = -1;
  int selected_line2d = -1;  // highlighted 2D line (match inspector)
  int selected_map_id = -1;  // highlighted map line (picking)
  bool labelling = false;    // pair labelling: 2D lines hidden so clicks reach map lines

  LayerState& operator[](Layer layer) { return layers[static_cast<int>(layer)]; }
  const LayerState& operator[](Layer layer) const { return layers[static_cast<int>(layer)]; }
  bool on(Layer layer) const { return (*this)[layer].on; }
  // `color` faded by the layer's opacity.
  render::Rgba Tint(Layer layer, render::Rgba color) const {
    return WithOpacity(color, (*this)[layer].opacity);
  }
  bool operator==(const ViewToggles&) const = default;
};

// One solver iterate of a frame: iterate `iterate` of refinement round `round` (0: the round's
// start pose, then the pose after each accepted iteration) and its robust cost, px^2.
struct IterationStep {
  int round = 0, iterate = 0;
  core::Rigid3d map_from_body;
  double cost = 0.0;
};
// Every iterate of every round in solve order (rounds[r].summary.iterates flattened).
std::vector<IterationStep> IterationSteps(const core::FrameTrace& trace);
// The step the toggles scrub to in this trace; nullopt when scrub_step is -1 or out of range.
std::optional<IterationStep> ScrubbedStep(const core::FrameTrace& trace,
                                          const ViewToggles& toggles);
// "round R iteration I/N, cost C" of the scrubbed step, "" when not scrubbing.
std::string ScrubText(const core::FrameTrace& trace, const ViewToggles& toggles);

// The image view's caption for frame k: frame number, pairs before/after refinement, outcome.
std::string FrameCaption(const DebugSession& session, int k);

// The matches of the round the toggles select (final matches by default; the scrubbed step's
// round while scrubbing).
const std::vector<core::LineMatch>& SelectedMatches(const core::FrameResult& result,
                                                    const ViewToggles& toggles);

// Image view of frame k: `image` (undistorted, may be empty for simulated sequences) with
// overlays. Pick indices: 2D lines as themselves, map lines as 100000 + map id.
// `pinned` (what-if A): its pairs are drawn at its own pose too.
render::Scene BuildImageViewScene(const DebugSession& session, int k, const render::Image& image,
                                  const ViewToggles& toggles,
                                  const core::FrameResult* pinned = nullptr);
constexpr std::uint32_t kMapPickOffset = 100000;

// Map view: the line map (matched lines of frame k highlighted), trajectories, frustums of the
// tracked and ground-truth cameras at frame k.
render::Scene BuildMapViewScene(const DebugSession& session, int k, const ViewToggles& toggles);

}  // namespace lineloc::app::gui
