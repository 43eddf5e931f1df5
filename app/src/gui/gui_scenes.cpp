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
  std::snprintf(text, sizeof(text), "frame %d/%d  pairs %d->%d  %s", k, session.frame_count() - 1,
                result->trace.pairs_before_refinement, result->trace.pairs_after_refinement,
                result->is_fallback()
                    ? (std::string("FALLBACK: ") + core::FallbackName(result->fallback)).c_str()
                    : "tracked");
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

render::Scene BuildImageViewScene(const DebugSession& session, int k, const render::Image& image,
                                  const ViewToggles& toggles) {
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
  const core::FrameTrace& trace = result->trace;
  const core::Rigid3d cam_from_map = ShownCamFromMap(session, *result, toggles);
  if (toggles.show_groundtruth_projection) {
    if (const auto gt = session.GroundTruthCamFromMap(k)) {
      for (const core::Segment3d& s : session.inputs().map.segments)
        AddProjectedSegment(camera, *gt, s, colors::kGroundTruthProjection, 0, &overlay);
    }
  }
  if (toggles.show_visible) {
    // The visibility step ran at the prediction; show the map at the result instead, through the
    // final matches' 3D segments, plus every visible line re-projected at the result.
    for (const core::VisibleLine& v : trace.visible_lines) {
      if (v.state == core::VisibleLine::kCulled && !toggles.show_culled) continue;
      const render::Rgba color = v.map_id == toggles.selected_map_id     ? colors::kSelected
                                 : v.state == core::VisibleLine::kCulled ? colors::kMapCulled
                                                                         : colors::kMapVisible;
      AddProjectedSegment(camera, cam_from_map, v.clipped_in_map, color, kMapPickOffset + v.map_id,
                          &overlay);
    }
  }
  std::vector<bool> matched(input->lines.size(), false);
  for (const core::LineMatch& m : SelectedMatches(*result, toggles)) {
    if (m.line2d_index >= 0 && m.line2d_index < static_cast<int>(matched.size())) {
      matched[m.line2d_index] = true;
    }
    if (!toggles.show_matches) continue;
    const bool selected =
        m.line2d_index == toggles.selected_line2d || m.map_id == toggles.selected_map_id;
    AddProjectedSegment(camera, cam_from_map, m.map_segment,
                        selected ? colors::kSelected : colors::kMapMatched,
                        kMapPickOffset + m.map_id, &overlay);
  }
  if (toggles.show_lines2d && !toggles.labelling) {
    for (size_t i = 0; i < input->lines.size(); ++i) {
      const bool selected = static_cast<int>(i) == toggles.selected_line2d;
      AddSegment(input->lines[i],
                 selected ? colors::kSelected
                          : (matched[i] ? colors::kLine2dMatched : colors::kLine2dUnmatched),
                 static_cast<std::uint32_t>(i), &overlay);
    }
  }
  // The selected map line also when the visibility step dropped it (else it is drawn above in
  // the selection colour), first: under the other lines, so it never takes their clicks.
  const core::LineMap& map = session.inputs().map;
  bool drawn = !toggles.show_visible;
  for (const core::VisibleLine& v : trace.visible_lines)
    drawn |= v.map_id == toggles.selected_map_id;
  if (!drawn && toggles.selected_map_id >= 0 &&
      toggles.selected_map_id < static_cast<int>(map.size())) {
    render::Overlay2d selected;
    AddProjectedSegment(camera, cam_from_map, map.segments[toggles.selected_map_id],
                        colors::kSelected, kMapPickOffset + toggles.selected_map_id, &selected);
    overlay.segments.insert(overlay.segments.begin(), selected.segments.begin(),
                            selected.segments.end());
  }
  return scene;
}

render::Scene BuildMapViewScene(const DebugSession& session, int k, const ViewToggles& toggles) {
  std::vector<core::Trajectory> none;
  MapScene map_scene = BuildMapScene(session.inputs().map, none);
  render::Scene scene = std::move(map_scene.scene);
  // The base map in one dim colour, so the frame's matched lines stand out.
  for (render::Segments3d& segments : scene.segments) {
    segments.colors.clear();
    segments.color = colors::kMapCulled;
  }
  const core::Camera& camera = session.inputs().dataset.camera();
  const core::FrameResult* result = session.Result(k);
  if (result) {
    render::Segments3d matched;
    matched.color = colors::kMapMatched;
    matched.width_px = 4.0f;
    matched.pick = render::PickKind::kMapLine;
    for (const core::LineMatch& m : SelectedMatches(*result, toggles)) {
      matched.endpoints.push_back(m.map_segment.p1.cast<float>());
      matched.endpoints.push_back(m.map_segment.p2.cast<float>());
      matched.pick_indices.push_back(static_cast<std::uint32_t>(m.map_id));
      matched.colors.push_back(m.map_id == toggles.selected_map_id ? colors::kSelected
                                                                   : colors::kMapMatched);
    }
    scene.segments.push_back(std::move(matched));
  }
  const core::LineMap& map = session.inputs().map;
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
  if (toggles.show_groundtruth) {
    if (const auto gt = session.GroundTruthTrajectory()) {
      scene.polylines.push_back(TrajectoryDrawList(*gt, colors::kGroundTruth));
    }
  }
  if (toggles.show_prior) {
    if (const auto prior = session.PriorInMap()) {
      scene.polylines.push_back(TrajectoryDrawList(*prior, colors::kPrior));
    }
  }
  if (toggles.show_tracked && session.tracked() > 1) {
    scene.polylines.push_back(TrajectoryDrawList(session.TrackedTrajectory(), colors::kTracked));
  }
  return scene;
}

}  // namespace lineloc::app::gui
