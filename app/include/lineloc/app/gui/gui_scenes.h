#pragma once

// A tracked frame's trace -> the GUI's draw lists: the image view (2D lines, projected map
// lines, matches, in undistorted pixels) and the map view (map, trajectories, frustums).

#include "lineloc/app/gui/debug_session.h"
#include "lineloc/app/gui/pair_labeller.h"
#include "lineloc/render/scene.h"

#include <string>

namespace lineloc::app::gui {

// What the views show; the panels edit it.
struct ViewToggles {
  bool show_culled = false;  // also draw map lines the visibility step dropped (dashed grey)
  bool show_visible = true;  // projected visible map lines
  bool show_lines2d = true;  // the frame's 2D lines
  bool show_matches = true;  // matched pairs (2D line + its map line)
  bool show_groundtruth_projection = false;  // map lines projected with the ground-truth pose
  bool show_prior = true, show_tracked = true, show_groundtruth = true;  // trajectories
  int round = -1;            // refinement round whose matches are shown; -1: the final ones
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
}  // namespace colors

// The image view's caption for frame k: frame number, pairs before/after refinement, outcome.
std::string FrameCaption(const DebugSession& session, int k);

// The matches of the round the toggles select (final matches by default).
const std::vector<core::LineMatch>& SelectedMatches(const core::FrameResult& result,
                                                    const ViewToggles& toggles);

// Image view of frame k: `image` (undistorted, may be empty for simulated sequences) with
// overlays. Pick indices: 2D lines as themselves, map lines as 100000 + map id.
render::Scene BuildImageViewScene(const DebugSession& session, int k, const render::Image& image,
                                  const ViewToggles& toggles);
constexpr std::uint32_t kMapPickOffset = 100000;

// The labelled pairs over the image view: each pixel (green, numbered) joined to its map point
// projected at `cam_from_map` (magenta); the pending map point as a larger magenta square.
void AddLabelledPairs(const PairLabeller& labeller, const core::Rigid3d& cam_from_map,
                      render::Overlay2d* overlay);

// Map view: the line map (matched lines of frame k highlighted), trajectories, frustums of the
// tracked and ground-truth cameras at frame k.
render::Scene BuildMapViewScene(const DebugSession& session, int k, const ViewToggles& toggles);

}  // namespace lineloc::app::gui
