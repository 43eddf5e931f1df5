#include "lineloc/app/gui/gui_layers.h"

#include "lineloc/app/gui/debug_session.h"
#include "lineloc/core/projection.h"

#include <algorithm>
#include <cmath>

namespace lineloc::app::gui {

const char* LayerLabel(Layer layer) {
  switch (layer) {
    case Layer::kLines2d:
      return "2D lines";
    case Layer::kMatches:
      return "matches";
    case Layer::kVisible:
      return "map at result";
    case Layer::kCulled:
      return "culled map lines";
    case Layer::kPrediction:
      return "map at prediction";
    case Layer::kGtProjection:
      return "map at ground truth";
    case Layer::kWeights:
      return "Huber weights";
    case Layer::kMap:
      return "line map (3D)";
    case Layer::kPrior:
      return "prior";
    case Layer::kTracked:
      return "tracked";
    case Layer::kGroundTruth:
      return "ground truth";
  }
  return "?";
}

std::array<LayerState, kLayerCount> DefaultLayers() {
  std::array<LayerState, kLayerCount> layers;
  for (const Layer off :
       {Layer::kCulled, Layer::kPrediction, Layer::kGtProjection, Layer::kWeights}) {
    layers[static_cast<int>(off)].on = false;
  }
  return layers;
}

render::Rgba WithOpacity(render::Rgba color, float opacity) {
  color.a = static_cast<std::uint8_t>(std::lround(color.a * std::clamp(opacity, 0.0f, 1.0f)));
  return color;
}

render::Rgba Mix(render::Rgba a, render::Rgba b, float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  auto lerp = [t](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(std::lround(x + (y - x) * t));
  };
  return {lerp(a.r, b.r), lerp(a.g, b.g), lerp(a.b, b.b), lerp(a.a, b.a)};
}

MapColoring ComputeMapColoring(const DebugSession& session, int k, MapColorMode mode) {
  MapColoring c;
  c.mode = mode;
  const core::LineMap& map = session.inputs().map;
  c.match_counts.assign(map.size(), 0);
  c.state.assign(map.size(), std::nullopt);
  for (int f = 0; f < session.tracked(); ++f) {
    for (const core::LineMatch& m : session.Result(f)->trace.final_matches) {
      if (m.map_id >= 0 && m.map_id < static_cast<int>(map.size())) ++c.match_counts[m.map_id];
    }
  }
  c.max_count =
      c.match_counts.empty() ? 0 : *std::max_element(c.match_counts.begin(), c.match_counts.end());
  if (!map.empty()) {
    const Eigen::AlignedBox3d box = map.Bounds();
    c.z_min = box.min().z();
    c.z_max = std::max(box.max().z(), c.z_min + 1e-6);
  }
  if (const core::FrameResult* result = session.Result(k)) {
    for (const core::VisibleLine& v : result->trace.visible_lines) {
      if (v.map_id >= 0 && v.map_id < static_cast<int>(map.size())) c.state[v.map_id] = v.state;
    }
  }
  return c;
}

render::Rgba MapColoring::Of(int id, const core::LineMap& map) const {
  switch (mode) {
    case MapColorMode::kState:
      if (!state[id] || *state[id] == core::VisibleLine::kCulled) return colors::kMapCulled;
      return *state[id] == core::VisibleLine::kClipped ? colors::kMapClipped : colors::kMapVisible;
    case MapColorMode::kHeight: {
      const double z = map.segments[id].Midpoint().z();
      return render::ColorMap(static_cast<float>((z - z_min) / (z_max - z_min)));
    }
    case MapColorMode::kMatchCount:
      if (match_counts[id] == 0) return colors::kMapCulled;
      return render::ColorMap(static_cast<float>(match_counts[id]) / std::max(1, max_count));
    case MapColorMode::kNeverMatched:
      return match_counts[id] == 0 ? colors::kNeverMatched : colors::kMapCulled;
  }
  return colors::kMapCulled;
}

render::Rgba WeightColor(double weight) {
  return weight >= 1.0
             ? colors::kInlier
             : Mix(colors::kDownWeighted, colors::kMapMatched, static_cast<float>(weight));
}

std::optional<double> PairHuberWeight(const core::Camera& camera, const core::Rigid3d& cam_from_map,
                                      const core::LineMatch& match, double huber_px) {
  const auto s = core::ProjectPoint(camera, cam_from_map, match.map_segment.p1);
  const auto e = core::ProjectPoint(camera, cam_from_map, match.map_segment.p2);
  if (!s || !e) return std::nullopt;
  const Eigen::Vector3d l = match.observed.Coefficients();
  const double r = std::hypot(l.head<2>().dot(*s) + l.z(), l.head<2>().dot(*e) + l.z());
  return r <= huber_px ? 1.0 : huber_px / r;
}

}  // namespace lineloc::app::gui
