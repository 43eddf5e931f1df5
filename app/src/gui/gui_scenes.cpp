#include "lineloc/app/gui/gui_scenes.h"

#include "lineloc/app/scene_builder.h"
#include "lineloc/core/projection.h"

#include <optional>
#include <string>

namespace lineloc::app::gui {
namespace {

Eigen::Vector2f ToF(const Eigen::Vector2d& p) { return p.cast<float>(); }

void AddSegment(const core::Segment2d& s, render::Rgba color, std::uint32_t pick,
                render::Overlay2d* overlay) {
  overlay->segments.push_back({ToF(s.p1), ToF(s.p2), color, pick});
}

}  // namespace

std::string FrameCaption(const DebugSession& session, int k) {
  const core::FrameResult* result = session.Result(k);
  if (!result) return "frame " + std::to_string(k) + ": not tracked";
  char text[256];
  // The confidence, not "tracked" for any solved frame: a solve the evidence contradicts says
  // LOST (a frame registered 70 degrees off was shown as tracked).
  const core::Confidence confidence = result->trace.confidence;
  std::string state = confidence == core::Confidence::kTracked ? "tracked"
                      : confidence == core::Confidence::kWeak  ? "WEAK"
                                                               : "LOST";
  if (result->is_fallback())
    state += std::string("  FALLBACK: ") + core::FallbackName(result->fallback);
  if (result->trace.recovery.accepted) state += "  recovered";
  std::snprintf(text, sizeof(text), "frame %d/%d  pairs %d->%d  %s", k, session.frame_count() - 1,
                result->trace.pairs_before_refinement, result->trace.pairs_after_refinement,
                state.c_str());
  return text;
}

namespace {

// The camera the image view draws the map with: the scrubbed iterate's, else the result's.
core::Rigid3d ShownCamFromMap(const DebugSession& session, const core::FrameResult& result,
                              const ViewToggles& toggles) {
  const auto step = ScrubbedStep(result.trace, toggles);
  if (!step) return result.cam_from_map;
  return core::CamFromMap(step->map_from_body, session.inputs().dataset.body_from_cam());
}

}  // namespace

std::vector<IterationStep> IterationSteps(const core::FrameTrace& trace) {
  std::vector<IterationStep> steps;
  for (size_t r = 0; r < trace.rounds.size(); ++r) {
    const auto& iterates = trace.rounds[r].summary.iterates;
    for (size_t i = 0; i < iterates.size(); ++i) {
      steps.push_back(
          {static_cast<int>(r), static_cast<int>(i), iterates[i].map_from_body, iterates[i].cost});
    }
  }
  return steps;
}

std::optional<IterationStep> ScrubbedStep(const core::FrameTrace& trace,
                                          const ViewToggles& toggles) {
  if (toggles.scrub_step < 0) return std::nullopt;
  const std::vector<IterationStep> steps = IterationSteps(trace);
  if (toggles.scrub_step >= static_cast<int>(steps.size())) return std::nullopt;
  return steps[toggles.scrub_step];
}

std::string ScrubText(const core::FrameTrace& trace, const ViewToggles& toggles) {
  const auto step = ScrubbedStep(trace, toggles);
  if (!step) return "";
  char text[128];
  std::snprintf(
      text, sizeof(text), "round %d iteration %d/%d, cost %.4g", step->round, step->iterate,
      static_cast<int>(trace.rounds[step->round].summary.iterates.size()) - 1, step->cost);
  return text;
}

const std::vector<core::LineMatch>& SelectedMatches(const core::FrameResult& result,
                                                    const ViewToggles& toggles) {
  const auto& rounds = result.trace.rounds;
  if (const auto step = ScrubbedStep(result.trace, toggles)) return rounds[step->round].matches;
  if (toggles.round >= 0 && toggles.round < static_cast<int>(rounds.size())) {
    return rounds[toggles.round].matches;
  }
  return result.trace.final_matches;
}

namespace {

// The map lines of the image view at the shown pose: ground truth, prediction, then the visible
// (and culled) lines by the map colour mode; each layer faded by its opacity.
void AddMapLayers(const DebugSession& session, int k, const core::Rigid3d& cam_from_map,
                  const ViewToggles& t, render::Overlay2d* overlay) {
  const core::Camera& camera = session.inputs().dataset.camera();
  const core::LineMap& map = session.inputs().map;
  const core::FrameTrace& trace = session.Result(k)->trace;
  if (t.on(Layer::kGtProjection)) {
    if (const auto gt = session.GroundTruthCamFromMap(k)) {
      const render::Rgba color = t.Tint(Layer::kGtProjection, colors::kGroundTruthProjection);
      for (const core::Segment3d& s : map.segments)
        AddProjectedSegment(camera, *gt, s, color, 0, overlay);
    }
  }
  if (t.on(Layer::kPrediction)) {
    const core::Rigid3d predicted =
        core::CamFromMap(trace.predicted_map_from_body, session.inputs().dataset.body_from_cam());
    const render::Rgba color = t.Tint(Layer::kPrediction, colors::kPrediction);
    for (const core::VisibleLine& v : trace.visible_lines) {
      if (v.state != core::VisibleLine::kCulled)
        AddProjectedSegment(camera, predicted, v.clipped_in_map, color, 0, overlay);
    }
  }
  const MapColoring coloring = ComputeMapColoring(session, k, t.map_colors);
  for (const core::VisibleLine& v : trace.visible_lines) {
    const bool culled = v.state == core::VisibleLine::kCulled;
    const Layer layer = culled ? Layer::kCulled : Layer::kVisible;
    if (!t.on(layer)) continue;
    const render::Rgba color = v.map_id == t.selected_map_id ? colors::kSelected
                               : culled                      ? colors::kMapCulled
                                                             : coloring.Of(v.map_id, map);
    AddProjectedSegment(camera, cam_from_map, v.clipped_in_map, t.Tint(layer, color),
                        kMapPickOffset + v.map_id, overlay);
  }
}

// The pairs: their map lines (yellow) with a leader line from the 2D line's middle to the map
// line's; the Huber-weight layer recolours them inlier (weight 1) .. down-weighted (-> 0).
void AddPairLayers(const DebugSession& session, const core::FrameResult& result,
                   const core::Rigid3d& cam_from_map, const ViewToggles& t,
                   render::Overlay2d* overlay) {
  const core::Camera& camera = session.inputs().dataset.camera();
  const double huber_px = session.options().optimizer.huber_px;
  for (const core::LineMatch& m : SelectedMatches(result, t)) {
    const bool selected = m.line2d_index == t.selected_line2d || m.map_id == t.selected_map_id;
    const std::uint32_t pick = kMapPickOffset + m.map_id;
    if (t.on(Layer::kMatches)) {
      const render::Rgba color =
          t.Tint(Layer::kMatches, selected ? colors::kSelected : colors::kMapMatched);
      render::Overlay2d pair;
      if (AddProjectedSegment(camera, cam_from_map, m.map_segment, color, pick, &pair)) {
        const render::Overlay2d::Segment& s = pair.segments.back();
        overlay->segments.push_back(s);
        overlay->segments.push_back({ToF(m.observed.Midpoint()), 0.5f * (s.start + s.end),
                                     WithOpacity(color, 0.6f * t[Layer::kMatches].opacity), 0});
      }
    }
    if (!t.on(Layer::kWeights)) continue;
    const auto w = PairHuberWeight(camera, cam_from_map, m, huber_px);
    if (!w) continue;
    AddProjectedSegment(camera, cam_from_map, m.map_segment,
                        t.Tint(Layer::kWeights, WeightColor(*w)), pick, overlay);
  }
}

}  // namespace

render::Scene BuildImageViewScene(const DebugSession& session, int k, const render::Image& image,
                                  const ViewToggles& toggles, const core::FrameResult* pinned) {
  render::Scene scene;
  scene.grid.visible = false;
  scene.background = {16, 16, 20, 255};
  scene.image = image;
  const core::Camera& camera = session.inputs().dataset.camera();
  render::Overlay2d& overlay = scene.overlay;
  overlay.width = camera.width;
  overlay.height = camera.height;
  const core::FrameResult* result = session.Result(k);
  const core::FrameInput* input = session.Input(k);
  if (!result || !input) return scene;
  const core::Rigid3d cam_from_map = ShownCamFromMap(session, *result, toggles);
  AddMapLayers(session, k, cam_from_map, toggles, &overlay);
  if (pinned) {  // what-if A: its pairs' map lines at A's pose
    for (const core::LineMatch& m : pinned->trace.final_matches)
      AddProjectedSegment(camera, pinned->cam_from_map, m.map_segment, colors::kPinnedA, 0,
                          &overlay);
  }
  AddPairLayers(session, *result, cam_from_map, toggles, &overlay);
  std::vector<bool> matched(input->lines.size(), false);
  for (const core::LineMatch& m : SelectedMatches(*result, toggles)) {
    if (m.line2d_index >= 0 && m.line2d_index < static_cast<int>(matched.size()))
      matched[m.line2d_index] = true;
  }
  if (toggles.on(Layer::kLines2d) && !toggles.labelling) {
    for (size_t i = 0; i < input->lines.size(); ++i) {
      const bool selected = static_cast<int>(i) == toggles.selected_line2d;
      const render::Rgba color = selected     ? colors::kSelected
                                 : matched[i] ? colors::kLine2dMatched
                                              : colors::kLine2dUnmatched;
      AddSegment(input->lines[i], toggles.Tint(Layer::kLines2d, color),
                 static_cast<std::uint32_t>(i), &overlay);
    }
  }
  // The selected map line also when no layer drew it (culled, or its layer off), first: under
  // the other lines, so it never takes their clicks.
  const core::LineMap& map = session.inputs().map;
  const int id = toggles.selected_map_id;
  bool drawn = false;
  for (const render::Overlay2d::Segment& s : overlay.segments)
    drawn |= s.pick_index == kMapPickOffset + id;
  if (!drawn && id >= 0 && id < static_cast<int>(map.size())) {
    render::Overlay2d selected;
    AddProjectedSegment(camera, cam_from_map, map.segments[id], colors::kSelected,
                        kMapPickOffset + id, &selected);
    overlay.segments.insert(overlay.segments.begin(), selected.segments.begin(),
                            selected.segments.end());
  }
  return scene;
}

namespace {

// Translation error against ground truth of every tracked frame (0 without ground truth), m.
std::vector<float> TrackedErrors(const DebugSession& session) {
  std::vector<float> errors;
  for (int f = 0; f < session.tracked(); ++f) {
    const auto gt = session.GroundTruthCamFromMap(f);
    errors.push_back(gt ? static_cast<float>(core::TranslationDistance(
                              session.Result(f)->cam_from_map.Inverse(), gt->Inverse()))
                        : 0.0f);
  }
  return errors;
}

void AddTrajectories(const DebugSession& session, const ViewToggles& t, render::Scene* scene) {
  if (t.on(Layer::kGroundTruth)) {
    if (const auto gt = session.GroundTruthTrajectory()) {
      scene->polylines.push_back(
          TrajectoryDrawList(*gt, t.Tint(Layer::kGroundTruth, colors::kGroundTruth)));
    }
  }
  if (t.on(Layer::kPrior)) {
    if (const auto prior = session.PriorInMap())
      scene->polylines.push_back(TrajectoryDrawList(*prior, t.Tint(Layer::kPrior, colors::kPrior)));
  }
  if (t.on(Layer::kTracked) && session.tracked() > 1) {
    const bool error = t.trajectory_colors == TrajectoryColorMode::kError &&
                       session.GroundTruthTrajectory().has_value();
    scene->polylines.push_back(
        TrajectoryDrawList(session.TrackedTrajectory(), t.Tint(Layer::kTracked, colors::kTracked),
                           error ? TrackedErrors(session) : std::vector<float>()));
    if (error) scene->polylines.back().scalar_min = 0.0f;  // 0 m .. the largest error
  }
}

// The map view's share of the prediction layer (the camera at the predicted pose, orange) and
// of the weights layer (the pairs' map lines by Huber weight at the result).
void AddMapViewPrediction(const DebugSession& session, const core::FrameResult& result,
                          const ViewToggles& t, render::Scene* scene) {
  const core::Camera& camera = session.inputs().dataset.camera();
  const core::Rigid3d& body_from_cam = session.inputs().dataset.body_from_cam();
  if (t.on(Layer::kPrediction)) {
    const core::Rigid3d predicted =
        core::CamFromMap(result.trace.predicted_map_from_body, body_from_cam);
    scene->frustums.push_back(FrustumDrawList(
        camera, predicted.Inverse(), t.Tint(Layer::kPrediction, colors::kPrediction), 0.3f));
  }
  if (!t.on(Layer::kWeights)) return;
  render::Segments3d weighted;
  weighted.width_px = 5.0f;
  weighted.pick = render::PickKind::kMapLine;
  const double huber_px = session.options().optimizer.huber_px;
  for (const core::LineMatch& m : SelectedMatches(result, t)) {
    const auto w = PairHuberWeight(camera, result.cam_from_map, m, huber_px);
    if (!w) continue;
    weighted.endpoints.push_back(m.map_segment.p1.cast<float>());
    weighted.endpoints.push_back(m.map_segment.p2.cast<float>());
    weighted.pick_indices.push_back(static_cast<std::uint32_t>(m.map_id));
    weighted.colors.push_back(t.Tint(Layer::kWeights, WeightColor(*w)));
  }
  scene->segments.push_back(std::move(weighted));
}

}  // namespace

render::Scene BuildMapViewScene(const DebugSession& session, int k, const ViewToggles& toggles) {
  std::vector<core::Trajectory> none;
  const core::LineMap& map = session.inputs().map;
  MapScene map_scene = BuildMapScene(map, none);
  render::Scene scene = std::move(map_scene.scene);
  // The base map by the map colour mode (state: the frame's kept / clipped lines stand out).
  const MapColoring coloring = ComputeMapColoring(session, k, toggles.map_colors);
  for (render::Segments3d& segments : scene.segments) {
    if (!toggles.on(Layer::kMap)) segments.endpoints.clear();
    segments.colors.clear();
    for (size_t i = 0; i < segments.endpoints.size() / 2; ++i) {
      segments.colors.push_back(toggles.Tint(Layer::kMap, coloring.Of(static_cast<int>(i), map)));
    }
  }
  const core::Camera& camera = session.inputs().dataset.camera();
  const core::FrameResult* result = session.Result(k);
  if (result && toggles.on(Layer::kMatches)) {
    render::Segments3d matched;
    matched.width_px = 4.0f;
    matched.pick = render::PickKind::kMapLine;
    for (const core::LineMatch& m : SelectedMatches(*result, toggles)) {
      matched.endpoints.push_back(m.map_segment.p1.cast<float>());
      matched.endpoints.push_back(m.map_segment.p2.cast<float>());
      matched.pick_indices.push_back(static_cast<std::uint32_t>(m.map_id));
      matched.colors.push_back(toggles.Tint(Layer::kMatches, m.map_id == toggles.selected_map_id
                                                                 ? colors::kSelected
                                                                 : colors::kMapMatched));
    }
    scene.segments.push_back(std::move(matched));
  }
  if (result) AddMapViewPrediction(session, *result, toggles, &scene);
  if (toggles.selected_map_id >= 0 && toggles.selected_map_id < static_cast<int>(map.size())) {
    render::Segments3d selected;
    selected.color = colors::kSelected;
    selected.width_px = 5.0f;
    selected.pick = render::PickKind::kMapLine;
    const core::Segment3d& s = map.segments[toggles.selected_map_id];
    selected.endpoints = {s.p1.cast<float>(), s.p2.cast<float>()};
    selected.pick_indices = {static_cast<std::uint32_t>(toggles.selected_map_id)};
    scene.segments.push_back(std::move(selected));
  }
  if (result) {
    scene.frustums.push_back(
        FrustumDrawList(camera, result->cam_from_map.Inverse(), colors::kTracked, 0.35f));
  }
  if (const auto step = result ? ScrubbedStep(result->trace, toggles) : std::nullopt) {
    const core::Rigid3d cam_from_map =
        core::CamFromMap(step->map_from_body, session.inputs().dataset.body_from_cam());
    scene.frustums.push_back(
        FrustumDrawList(camera, cam_from_map.Inverse(), colors::kScrubbed, 0.35f));
  }
  if (const auto gt = session.GroundTruthCamFromMap(k)) {
    scene.frustums.push_back(FrustumDrawList(camera, gt->Inverse(), colors::kGroundTruth, 0.3f));
  }
  AddTrajectories(session, toggles, &scene);
  return scene;
}

}  // namespace lineloc::app::gui
