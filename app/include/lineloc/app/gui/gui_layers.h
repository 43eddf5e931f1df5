#pragma once

// The views' layers (each a toggle with an opacity), the colour modes of the map and of the
// trajectory, and the colours shared by the views and the legend. No GL, no ImGui.

#include "lineloc/core/options.h"
#include "lineloc/core/tracking/tracker.h"
#include "lineloc/render/scene.h"

#include <array>
#include <optional>
#include <vector>

namespace lineloc::app::gui {

class DebugSession;

// Every layer of the image view (I) and the map view (M).
enum class Layer {
  kLines2d,       // I: the frame's 2D lines, green matched, red unmatched
  kMatches,       // I: the pairs' map lines (yellow) with leader lines to their 2D lines; M: same
  kVisible,       // I: visible map lines at the shown pose, coloured by the map colour mode
  kCulled,        // I: map lines the visibility step dropped (grey)
  kPrediction,    // I: the visible map lines at the predicted pose (orange)
  kGtProjection,  // I: every map line at the ground-truth pose (white)
  kWeights,       // I: the pairs by Huber weight at the result: inliers / down-weighted
  kMap,           // M: the line map, coloured by the map colour mode
  kPrior,         // M: the VIO prior in the map frame
  kTracked,       // M: the tracked trajectory, coloured by the trajectory colour mode
  kGroundTruth,   // M: the ground-truth trajectory
};
inline constexpr int kLayerCount = 11;
inline constexpr core::EnumName<Layer> kLayerNames[] = {{Layer::kLines2d, "lines2d"},
                                                        {Layer::kMatches, "matches"},
                                                        {Layer::kVisible, "visible"},
                                                        {Layer::kCulled, "culled"},
                                                        {Layer::kPrediction, "prediction"},
                                                        {Layer::kGtProjection, "gt_projection"},
                                                        {Layer::kWeights, "weights"},
                                                        {Layer::kMap, "map"},
                                                        {Layer::kPrior, "prior"},
                                                        {Layer::kTracked, "tracked"},
                                                        {Layer::kGroundTruth, "groundtruth"}};
static_assert(std::size(kLayerNames) == kLayerCount);
// The layer's label in the panel ("2D lines", "map at ground truth", ...).
const char* LayerLabel(Layer layer);

struct LayerState {
  bool on = true;
  float opacity = 1.0f;  // 0..1, multiplies the colours' alpha
  bool operator==(const LayerState&) const = default;
};
// Culled, prediction, ground-truth projection and weights start off; the rest on.
std::array<LayerState, kLayerCount> DefaultLayers();

// How map lines are coloured (the map view's map, the image view's visible lines).
enum class MapColorMode {
  kState,         // at this frame: kept blue, clipped light blue, culled grey
  kHeight,        // the line's mid height over the map's z range, through the colour map
  kMatchCount,    // frames (tracked so far) that matched it, through the colour map; 0: grey
  kNeverMatched,  // red when no tracked frame matched it, else grey
};
inline constexpr core::EnumName<MapColorMode> kMapColorModeNames[] = {
    {MapColorMode::kState, "state"},
    {MapColorMode::kHeight, "height"},
    {MapColorMode::kMatchCount, "match_count"},
    {MapColorMode::kNeverMatched, "never_matched"}};

// How the tracked trajectory is coloured.
enum class TrajectoryColorMode {
  kSolid,  // cyan
  kError,  // translation error against ground truth per pose, through the colour map (0..max)
};
inline constexpr core::EnumName<TrajectoryColorMode> kTrajectoryColorModeNames[] = {
    {TrajectoryColorMode::kSolid, "solid"}, {TrajectoryColorMode::kError, "error"}};

// Colours shared by the views and the legend.
namespace colors {
inline constexpr render::Rgba kLine2dMatched = {80, 230, 80, 255};
inline constexpr render::Rgba kLine2dUnmatched = {240, 70, 60, 255};
inline constexpr render::Rgba kMapVisible = {90, 160, 255, 255};  // kept
inline constexpr render::Rgba kMapClipped = {170, 215, 255, 255};
inline constexpr render::Rgba kMapMatched = {255, 215, 40, 255};
inline constexpr render::Rgba kMapCulled = {110, 110, 120, 255};
inline constexpr render::Rgba kNeverMatched = {240, 60, 60, 255};
inline constexpr render::Rgba kPrediction = {255, 150, 40, 255};
inline constexpr render::Rgba kGroundTruthProjection = {255, 255, 255, 255};
inline constexpr render::Rgba kInlier = {60, 230, 200, 255};        // Huber weight 1
inline constexpr render::Rgba kDownWeighted = {255, 60, 140, 255};  // weight -> 0
inline constexpr render::Rgba kSelected = {255, 60, 255, 255};
inline constexpr render::Rgba kTracked = {60, 220, 230, 255};
inline constexpr render::Rgba kPrior = {255, 150, 40, 255};
inline constexpr render::Rgba kGroundTruth = {235, 235, 235, 255};
inline constexpr render::Rgba kPinnedA = {255, 110, 30, 255};    // what-if A's pairs, at A's pose
inline constexpr render::Rgba kScrubbed = {255, 140, 200, 255};  // the camera at the scrubbed pose
}  // namespace colors

// `color` with its alpha scaled by `opacity` (0..1).
render::Rgba WithOpacity(render::Rgba color, float opacity);
// Linear blend a -> b at t in [0, 1] (alpha too).
render::Rgba Mix(render::Rgba a, render::Rgba b, float t);

// What the map colour modes need, computed once per scene: per map line, how many tracked
// frames matched it (final pairs), the map's z range, and each line's state at frame k.
struct MapColoring {
  MapColorMode mode = MapColorMode::kState;
  std::vector<int> match_counts;
  int max_count = 0;
  double z_min = 0.0, z_max = 1.0;
  std::vector<std::optional<core::VisibleLine::State>> state;  // nullopt: frame k not tracked
  // The colour of map line `id`.
  render::Rgba Of(int id, const core::LineMap& map) const;
};
MapColoring ComputeMapColoring(const DebugSession& session, int k, MapColorMode mode);

// The weights layer's colour: cyan for weight 1 (inlier), yellow -> pink as it falls to 0.
render::Rgba WeightColor(double weight);

// The Huber weight the solver gives a pair at cam_from_map: r = [l . p_s, l . p_e] the
// distances (px) of the projected (undistorted pinhole) map endpoints to the observed infinite
// line l (a^2 + b^2 = 1); w = 1 for |r| <= huber_px, else huber_px / |r| (the IRLS weight of
// rho(s) = Huber(huber_px) on s = |r|^2). nullopt when an endpoint is behind the camera.
std::optional<double> PairHuberWeight(const core::Camera& camera, const core::Rigid3d& cam_from_map,
                                      const core::LineMatch& match, double huber_px);

}  // namespace lineloc::app::gui
