#pragma once

// A tracked frame's trace -> the GUI's draw lists: the image view (2D lines, projected map
// lines, matches, in undistorted pixels) and the map view (map, trajectories, frustums).

#include "lineloc/app/gui/debug_session.h"
#include "lineloc/app/gui/pair_labeller.h"
#include "lineloc/render/scene.h"

#include <optional>
#include <string>
#include <vector>

namespace lineloc::app::gui {

// What the views show; the panels edit it.
struct ViewToggles {
  bool show_culled = false;  // also draw map lines the visibility step dropped (dashed grey)
  bool show_visible = true;  // projected visible map lines
  bool show_lines2d = true;  // the frame's 2D lines
  bool show_matches = true;  // matched pairs (2D line + its map line)
  bool show_groundtruth_projection = false;  // map lines projected with the ground-truth pose
  bool show_prior = true, show_tracked = true, show_groundtruth = true;  // trajectories
  int round = -1;  // refinement round whose matches are shown; -1: the final ones
  // Iteration scrubber: index into IterationSteps(trace) whose pose and round the image view
  // draws the map at; -1: the result.
  int scrub_step = -1;
  int selected_line2d = -1;  // highlighted 2D line (match inspector)
  int selected_map_id = -1;  // highlighted map line (picking)
  bool labelling = false;    // pair labelling: 2D lines hidden so clicks reach map lines

  bool operator==(const ViewToggles&) const = default;
};

// Colours shared by the views and the legend.
namespace colors {
inline constexpr render::Rgba kLine2dMatched = {80, 230, 80, 255};
inline constexpr render::Rgba kLine2dUnmatched = {240, 70, 60, 255};
inline constexpr render::Rgba kMapVisible = {90, 160, 255, 255};
inline constexpr render::Rgba kMapMatched = {255, 215, 40, 255};
inline constexpr render::Rgba kMapCulled = {110, 110, 120, 255};
inline constexpr render::Rgba kGroundTruthProjection = {255, 255, 255, 200};
inline constexpr render::Rgba kSelected = {255, 60, 255, 255};
inline constexpr render::Rgba kTracked = {60, 220, 230, 255};
inline constexpr render::Rgba kPrior = {255, 150, 40, 255};
inline constexpr render::Rgba kGroundTruth = {235, 235, 235, 255};
inline constexpr render::Rgba kScrubbed = {255, 140, 200, 255};  // the camera at the scrubbed pose
}  // namespace colors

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
render::Scene BuildImageViewScene(const DebugSession& session, int k, const render::Image& image,
                                  const ViewToggles& toggles);
constexpr std::uint32_t kMapPickOffset = 100000;

// Map view: the line map (matched lines of frame k highlighted), trajectories, frustums of the
// tracked and ground-truth cameras at frame k.
render::Scene BuildMapViewScene(const DebugSession& session, int k, const ViewToggles& toggles);

}  // namespace lineloc::app::gui
