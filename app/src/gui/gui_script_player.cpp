#include "gui_script_player.h"

#include "lineloc/app/gui/labelling_ui.h"
#include "lineloc/core/config.h"
#include "lineloc/core/option_text.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

namespace lineloc::app::gui {
namespace {

std::string Num(double v) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.6g", v);
  return text;
}

// `layer NAME on|off|OPACITY`; false for an unknown layer.
bool SetLayer(ViewToggles* t, const std::string& name, const std::string& value) {
  Layer layer;
  if (!core::ParseEnum(kLayerNames, name, &layer)) return false;
  (*t)[layer].on = value != "off";
  if (value != "on" && value != "off") (*t)[layer].opacity = std::strtof(value.c_str(), nullptr);
  return true;
}

float DistanceToSegment(const Eigen::Vector2f& p, const Eigen::Vector2f& a,
                        const Eigen::Vector2f& b) {
  const Eigen::Vector2f ab = b - a;
  const float t = std::clamp((p - a).dot(ab) / std::max(1e-6f, ab.squaredNorm()), 0.0f, 1.0f);
  return (a + t * ab - p).norm();
}

// The point of the overlay segment picked as `pick` (inside the image) farthest from every
// other segment, so a click there picks it and nothing else; nullopt when it is not drawn or
// lies within 3 px of other lines all along.
std::optional<Eigen::Vector2f> ClearPointOf(const render::Overlay2d& overlay, std::uint32_t pick) {
  std::optional<Eigen::Vector2f> best;
  float best_clearance = -1;
  for (const render::Overlay2d::Segment& s : overlay.segments) {
    if (s.pick_index != pick) continue;
    for (float t = 0.05f; t < 1.0f; t += 0.05f) {
      const Eigen::Vector2f p = s.start + t * (s.end - s.start);
      if (p.x() < 1 || p.y() < 1 || p.x() > overlay.width - 2 || p.y() > overlay.height - 2)
        continue;
      float clearance = 1e9f;
      for (const render::Overlay2d::Segment& o : overlay.segments) {
        if (o.pick_index != pick)
          clearance = std::min(clearance, DistanceToSegment(p, o.start, o.end));
      }
      if (clearance > best_clearance) best_clearance = clearance, best = p;
    }
  }
  if (best_clearance < 3.0f) return std::nullopt;  // covered by other lines everywhere
  return best;
}

render::ScriptedInput At(const Eigen::Vector2f& p, int button = -1, float wheel = 0) {
  render::ScriptedInput in;
  in.mouse_px = p;
  if (button >= 0) in.mouse_down[button] = true;
  in.wheel = wheel;
  return in;
}

}  // namespace

std::optional<render::ScriptedInput> ScriptPlayer::Next() {
  if (!started_) {
    started_ = true;
    Idle(3);  // the first layout, then the views
  }
  while (frame_ >= frames_.size()) {
    frames_.clear();
    frame_ = 0;
    if (index_ >= script_->actions.size()) return std::nullopt;
    Start(script_->actions[index_++]);
  }
  return frames_[frame_++];
}

void ScriptPlayer::Idle(int n) {
  for (int i = 0; i < n; ++i) frames_.push_back(At(mouse_));
}

void ScriptPlayer::Fail(const ScriptAction& action, const std::string& why) {
  ++failures_;
  std::fprintf(stderr, "%s:%d: %s failed: %s\n", script_->path.string().c_str(), action.line,
               ScriptVerbName(action.verb), why.c_str());
}

// The orbit view's pinhole (OpenCV axes) at the map pane's renderer size, then back to screen
// units through the pane's scale; nullopt behind the view's camera.
std::optional<Eigen::Vector2f> ScriptPlayer::MapViewScreen(const Eigen::Vector3d& p_in_map) const {
  const GuiApp& a = *app_;
  const render::Renderer& r = *a.map_pane_.renderer;
  const render::ViewCamera view = a.orbit_.View(r.width(), r.height());
  const Eigen::Vector3d p = view.cam_from_world * p_in_map;
  if (p.z() <= view.near_m) return std::nullopt;
  const Eigen::Vector2f px(
      static_cast<float>(view.intrinsics.fx * p.x() / p.z() + view.intrinsics.cx),
      static_cast<float>(view.intrinsics.fy * p.y() / p.z() + view.intrinsics.cy));
  const ImVec2 s = a.map_pane_.ScreenOf(px);
  return Eigen::Vector2f(s.x, s.y);
}

// A map point in the image view at the shown pose (undistorted pixels, zoom aware).
std::optional<Eigen::Vector2f> ScriptPlayer::ImageViewScreen(
    const Eigen::Vector3d& p_in_map) const {
  const GuiApp& a = *app_;
  const core::FrameResult* result = a.session_.Result(a.session_.current());
  if (!result) return std::nullopt;
  const Eigen::Vector3d c = result->cam_from_map * p_in_map;
  if (c.z() <= 0.05) return std::nullopt;
  const Eigen::Vector2d px = a.session_.inputs().dataset.camera().UndistortedPixelFromCam(c);
  const ImVec2 s = a.image_pane_.ScreenOf(px.cast<float>() + Eigen::Vector2f(0.5f, 0.5f));
  return Eigen::Vector2f(s.x, s.y);
}

std::optional<Eigen::Vector2f> ScriptPlayer::Resolve(const ScriptTarget& t,
                                                     const ScriptAction& action) {
  const GuiApp& a = *app_;
  switch (t.kind) {
    case TargetKind::kScreen:
      return Eigen::Vector2f(t.x, t.y);
    case TargetKind::kImage: {
      const ImVec2 s = a.image_pane_.ScreenOf(Eigen::Vector2f(t.x + 0.5f, t.y + 0.5f));
      return Eigen::Vector2f(s.x, s.y);
    }
    case TargetKind::kMap:
      return Eigen::Vector2f(a.map_pane_.item_min.x + t.x, a.map_pane_.item_min.y + t.y);
    case TargetKind::kWidget: {
      const auto it = a.panel_.widgets.find(t.name);
      if (it == a.panel_.widgets.end()) break;
      const Rect& r = it->second;
      return Eigen::Vector2f(r.x + t.x * r.w, r.y + t.y * r.h);
    }
    case TargetKind::kMapLine:
      if (const auto p = ClearPointOf(a.image_overlay_, kMapPickOffset + t.id)) {
        const ImVec2 s = a.image_pane_.ScreenOf(*p + Eigen::Vector2f(0.5f, 0.5f));
        return Eigen::Vector2f(s.x, s.y);
      }
      break;
    case TargetKind::kMapViewLine: {
      const core::LineMap& map = a.session_.inputs().map;
      if (t.id >= static_cast<int>(map.size())) break;
      if (const auto s = MapViewScreen(map.segments[t.id].Midpoint())) return s;
      break;
    }
    case TargetKind::kMapViewEnd:
    case TargetKind::kMapEnd: {
      const core::LineMap& map = a.session_.inputs().map;
      if (t.id >= static_cast<int>(map.size())) break;
      const Eigen::Vector3d& end = t.x < 0.5f ? map.segments[t.id].p1 : map.segments[t.id].p2;
      const auto s = t.kind == TargetKind::kMapViewEnd ? MapViewScreen(end) : ImageViewScreen(end);
      if (s) return s;
      break;
    }
    case TargetKind::kImagePoint:
      if (const auto s = ImageViewScreen(Eigen::Vector3d(t.x, t.y, t.z))) return s;
      break;
    case TargetKind::kCloudPoint: {
      const auto& cloud = a.options_.cloud;
      if (!cloud || t.id >= static_cast<int>(cloud->size())) break;
      if (const auto s = MapViewScreen(cloud->points[t.id].cast<double>())) return s;
      break;
    }
  }
  Fail(action, std::string("no such ") + TargetKindName(t.kind) + " on screen: '" + t.name +
                   (t.id >= 0 ? std::to_string(t.id) : "") + "'");
  return std::nullopt;
}

void ScriptPlayer::Start(const ScriptAction& action) {
  GuiApp& a = *app_;
  switch (action.verb) {
    case ScriptVerb::kFrames:
      return Idle(action.count);
    case ScriptVerb::kSize:
      a.platform_->Resize(action.count, action.count2);
      return Idle(4);
    case ScriptVerb::kStep:
    case ScriptVerb::kSeek:
      a.pending_.goto_frame =
          action.verb == ScriptVerb::kSeek ? action.count : a.session_.current() + action.count;
      return Idle(2);
    case ScriptVerb::kKey: {
      render::ScriptedInput down = At(mouse_);
      if (ScriptKeyCode(action.name) == 0) {  // a character
        down.text = action.name;
      } else {
        down.keys_down.push_back(ScriptKeyChord(action.name, &down.ctrl, &down.shift));
      }
      frames_.push_back(down);
      return Idle(2);
    }
    case ScriptVerb::kClick:
    case ScriptVerb::kRightClick: {
      const auto p = Resolve(action.targets[0], action);
      if (!p) return;
      const int button = action.verb == ScriptVerb::kClick ? 0 : 1;
      mouse_ = *p;
      frames_ = {At(*p), At(*p, button), At(*p)};
      return Idle(2);
    }
    case ScriptVerb::kDrag: {
      const auto from = Resolve(action.targets[0], action);
      const auto to = Resolve(action.targets[1], action);
      if (!from || !to) return;
      const int button = action.right ? 1 : 0;
      frames_ = {At(*from), At(*from, button)};
      constexpr int kSteps = 10;
      for (int i = 1; i <= kSteps; ++i) {
        frames_.push_back(At(*from + (*to - *from) * (static_cast<float>(i) / kSteps), button));
      }
      mouse_ = *to;
      frames_.push_back(At(*to));
      return Idle(2);
    }
    case ScriptVerb::kWheel: {
      const auto p = Resolve(action.targets[0], action);
      if (!p) return;
      mouse_ = *p;
      frames_ = {At(*p), At(*p, -1, static_cast<float>(action.count))};
      return Idle(2);
    }
    case ScriptVerb::kSet: {
      const std::string section = action.name.substr(0, action.name.find('.'));
      const std::string key = action.name.substr(action.name.find('.') + 1);
      // The config file's sections, bound to the sliders' options (registration: recovery's).
      core::LinelocConfig config;
      config.tracker = a.panel_.edited;
      config.registration = config.tracker.recovery.registration;
      core::Status status = core::Status::InvalidArgument("no option " + action.name);
      for (const core::ConfigSection& s : config.Sections()) {
        if (s.name == section) status = core::SetOptionFromText(s, key, action.value);
      }
      if (!status.ok()) return Fail(action, status.message() + " (see lineloc config --dump)");
      config.tracker.recovery.registration = config.registration;
      a.panel_.edited = config.tracker;
      a.pending_.rerun = true;
      return Idle(2);
    }
    case ScriptVerb::kLayer: {
      if (!SetLayer(&a.panel_.toggles, action.name, action.value)) {
        return Fail(action, "unknown layer '" + action.name + "' (" +
                                core::AllowedNames(kLayerNames, " ") + ")");
      }
      a.scenes_dirty_ = true;
      return Idle(2);
    }
    case ScriptVerb::kColors: {
      ViewToggles& t = a.panel_.toggles;
      const bool ok =
          action.name == "map"
              ? core::ParseEnum(kMapColorModeNames, action.value, &t.map_colors)
              : core::ParseEnum(kTrajectoryColorModeNames, action.value, &t.trajectory_colors);
      if (!ok) {
        return Fail(action, "unknown " + action.name + " colour mode '" + action.value + "' (" +
                                (action.name == "map"
                                     ? core::AllowedNames(kMapColorModeNames, " ")
                                     : core::AllowedNames(kTrajectoryColorModeNames, " ")) +
                                ")");
      }
      a.scenes_dirty_ = true;
      return Idle(2);
    }
    case ScriptVerb::kScreenshot:
      if (!a.WriteScreenshot(action.value)) Fail(action, "cannot write " + action.value);
      return;
    case ScriptVerb::kDump:
      for (const auto& [name, value] : StateFields(a))
        std::printf("%s = %s\n", name.c_str(), value.c_str());
      return;
    case ScriptVerb::kAssert: {
      const auto fields = StateFields(a);
      const auto it = fields.find(action.name);
      if (it == fields.end()) return Fail(action, "unknown field '" + action.name + "'");
      std::string why;
      if (!CompareField(it->second, action.op, action.value, &why)) Fail(action, why);
      return;
    }
  }
}

// What the layers drew: distinct colours of the map view's line map, scalars of the tracked
// trajectory, pairs drawn as inliers (Huber weight 1), and the screen pixel in the middle of 2D
// line 0 ("r g b", as shown: opacity blends it with what lies below).
void ScriptPlayer::LayerFields(const GuiApp& a, std::map<std::string, std::string>* f) {
  std::set<std::uint32_t> distinct;
  for (const render::Rgba& c : a.shown_.map_line_colors)
    distinct.insert(c.r << 24 | c.g << 16 | c.b << 8 | c.a);
  (*f)["map_distinct_colors"] = Num(distinct.size());
  (*f)["tracked_error_scalars"] = Num(a.shown_.tracked_scalars);
  (*f)["map_frustums"] = Num(a.shown_.map_frustums);
  int inliers = 0;
  const float opacity = a.panel_.toggles[Layer::kWeights].opacity;
  const render::Rgba inlier = WithOpacity(colors::kInlier, opacity);
  for (const render::Overlay2d::Segment& s : a.image_overlay_.segments) {
    if (s.pick_index < kMapPickOffset) continue;
    inliers += s.color.r == inlier.r && s.color.g == inlier.g && s.color.b == inlier.b &&
               s.color.a == inlier.a;
  }
  (*f)["weights_inliers"] = Num(inliers);
  const core::FrameInput* input = a.session_.Input(a.session_.current());
  std::string rgb = "none";
  if (input && !input->lines.empty() && a.image_pane_.item_size.x > 0) {
    // As shown on screen: the GUI's last frame at the line's middle.
    const Eigen::Vector2d m = input->lines[0].Midpoint();
    const ImVec2 at = a.image_pane_.ScreenOf(m.cast<float>() + Eigen::Vector2f(0.5f, 0.5f));
    const render::Image image = a.ui_target_->ReadColor();
    const float scale = image.width / std::max(1.0f, ImGui::GetIO().DisplaySize.x);
    const int x = static_cast<int>(at.x * scale), y = static_cast<int>(at.y * scale);
    if (x >= 0 && y >= 0 && x < image.width && y < image.height) {
      const auto p = image.At(x, y);
      rgb = Num(p[0]) + " " + Num(p[1]) + " " + Num(p[2]);
    }
  }
  (*f)["line2d0_rgb"] = rgb;
}

std::map<std::string, std::string> ScriptPlayer::StateFields(const GuiApp& a) {
  std::map<std::string, std::string> f;
  const ImGuiIO& io = ImGui::GetIO();
  const ViewToggles& t = a.panel_.toggles;
  f["frame"] = Num(a.session_.current());
  // Where the script's pointer is (screen units): after `click TARGET`, that target's position,
  // for driving a real window at the same size (docs/gui/real_labelling.py).
  const bool mouse = ImGui::IsMousePosValid(&io.MousePos);  // -1: no pointer yet
  f["mouse_x"] = Num(mouse ? io.MousePos.x : -1);
  f["mouse_y"] = Num(mouse ? io.MousePos.y : -1);
  f["tracked"] = Num(a.session_.tracked());
  f["frame_count"] = Num(a.session_.frame_count());
  f["playing"] = Num(a.panel_.playing);
  f["selected_map_id"] = Num(t.selected_map_id);
  f["selected_line2d"] = Num(t.selected_line2d);
  f["help"] = Num(a.help_open_);
  f["display_w"] = Num(io.DisplaySize.x);
  f["display_h"] = Num(io.DisplaySize.y);
  int fb_w = 0, fb_h = 0;
  a.platform_->FramebufferSize(&fb_w, &fb_h);
  f["fb_w"] = Num(fb_w);
  f["fb_h"] = Num(fb_h);
  f["image_zoom"] = Num(a.viewport_.zoom);
  f["image_centre_x"] = Num(a.viewport_.centre.x());
  f["image_centre_y"] = Num(a.viewport_.centre.y());
  f["map_yaw"] = Num(a.orbit_.yaw_deg);
  f["map_pitch"] = Num(a.orbit_.pitch_deg);
  f["side_ratio"] = Num(a.ratios_.side);
  f["image_ratio"] = Num(a.ratios_.image);
  f["stale_frames"] = Num(a.shown_.stale_frames);
  f["panel_frame"] = Num(a.shown_.panel_frame);
  f["view_frame"] = Num(a.shown_.view_frame);
  f["overflow_px"] = Num(a.shown_.overflow_px);
  f["overflow_window"] = a.shown_.overflow_role;
  f["inspector_rows"] = Num(a.shown_.inspector_rows);
  f["caption"] = a.shown_.caption;
  f["message"] = a.panel_.message;
  f["idle_wait"] = Num(a.IdleWait());
  // The compositor and the map view's level of detail (GuiApp::Frame).
  std::string gates;
  for (const std::string& name : GateFilterNames()) gates += (gates.empty() ? "" : " ") + name;
  f["inspector_gates"] = gates;  // the gate filter's entries
  f["redrawn_px"] = Num(a.shown_.redrawn.area());
  f["redrawn_total_px"] = Num(a.shown_.redrawn_total_px);
  f["map_lod"] = Num(a.map_lod_);
  f["map_points"] = Num(a.map_pane_.renderer->stats().points);
  f["map_points_drawn"] = Num(a.map_pane_.renderer->stats().points_drawn);
  f["hover_x"] = Num(a.shown_.hover_image_px ? a.shown_.hover_image_px->x() : -1);
  f["hover_y"] = Num(a.shown_.hover_image_px ? a.shown_.hover_image_px->y() : -1);
  const core::FrameResult* result = a.session_.Result(a.session_.current());
  f["pairs"] = Num(result ? result->trace.pairs_after_refinement : -1);
  // The final re-match's candidates per gate, as the inspector's gate filter counts them
  // (`gate.NAME`, e.g. gate.close-second).
  for (int g = 0; g <= core::CandidateRecord::kCloseSecond; ++g) {
    const auto gate = static_cast<core::CandidateRecord::Gate>(g);
    int count = 0;
    if (result) {
      for (const core::CandidateRecord& c : result->trace.final_candidates) count += c.gate == gate;
    }
    f[std::string("gate.") + core::GateName(gate)] = Num(count);
  }
  f["confidence"] = result ? core::ConfidenceName(result->trace.confidence) : "none";
  f["recent_weak"] = Num(result ? result->trace.evidence.recent_weak : -1);
  f["recovery"] = !result || !result->trace.recovery.attempted ? "none"
                  : result->trace.recovery.accepted            ? "accepted"
                                                               : "refused";
  // Its plausibility (the frame panel's "registered ... from the tracker's pose" line).
  const core::RecoveryAttempt* attempt = result ? &result->trace.recovery : nullptr;
  f["recovery_jump_m"] = Num(attempt ? attempt->jump_m : -1);
  f["recovery_jump_deg"] = Num(attempt ? attempt->jump_deg : -1);
  f["recovery_max_jump_m"] = Num(attempt ? attempt->max_jump_m : -1);
  f["recovery_max_jump_deg"] = Num(attempt ? attempt->max_jump_deg : -1);
  f["recovery_dead_reckoning_m"] = Num(attempt ? attempt->dead_reckoning_jump_m : -1);
  // Registrations run and whether the judged one started at the dead reckoning or at the one
  // from the solid anchor (with that anchor's distance and limit, -1 / 0: not used).
  f["recovery_starts"] = Num(attempt ? attempt->starts : 0);
  // The one distance field the attempt built for all its starts (0: no attempt).
  f["recovery_field_ms"] = Num(attempt ? attempt->field_ms : 0);
  f["recovery_from_dead_reckoning"] = Num(attempt ? int(attempt->from_dead_reckoning) : 0);
  f["recovery_from_solid_anchor"] = Num(attempt ? int(attempt->from_solid_anchor) : 0);
  f["recovery_solid_anchor_m"] = Num(attempt ? attempt->solid_anchor_jump_m : -1);
  f["recovery_solid_anchor_max_m"] = Num(attempt ? attempt->solid_anchor_max_jump_m : 0);
  // The position search: its radius (0: not run) and whether the judged start came from it.
  f["recovery_position_search_m"] = Num(attempt ? attempt->position_search_radius_m : 0);
  f["recovery_from_position_search"] = Num(attempt ? int(attempt->from_position_search) : 0);
  // Its window hypotheses (the panel's "window hypotheses" line): tried, the best one (a shift:
  // its length and camera-frame parts; or the registered pose: shift 0, registered 1), the
  // moved and the unmoved window's scores.
  f["recovery_window_tried"] = Num(attempt ? int(attempt->window_tried) : 0);
  // The hypothesis at the registered pose: the turn from the nearest anchor (-1: not considered)
  // and the limit it was held to.
  f["recovery_window_registration_turn_deg"] =
      Num(attempt ? attempt->window_registration_turn_deg : -1);
  f["recovery_window_registration_limit_deg"] =
      Num(attempt ? attempt->window_registration_limit_deg : 0);
  f["recovery_window_registered"] = Num(attempt ? int(attempt->window_registered) : 0);
  const Eigen::Vector3d shift = attempt ? attempt->window_shift_cam : Eigen::Vector3d::Zero();
  f["recovery_window_shift_m"] = Num(shift.norm());
  f["recovery_window_shift_x_m"] = Num(shift.x());
  f["recovery_window_shift_y_m"] = Num(shift.y());
  f["recovery_window_shift_z_m"] = Num(shift.z());
  f["recovery_window_score"] = Num(attempt ? attempt->window_score : -1);
  f["recovery_window_base_score"] = Num(attempt ? attempt->window_base_score : -1);
  f["recovery_window_accepted"] = Num(attempt ? int(attempt->window_accepted) : 0);
  // The iteration scrubber: the step, how many there are, its round, iterate and cost.
  f["scrub_step"] = Num(t.scrub_step);
  f["scrub_steps"] = Num(result ? IterationSteps(result->trace).size() : 0);
  const auto step = result ? ScrubbedStep(result->trace, t) : std::nullopt;
  f["scrub_round"] = Num(step ? step->round : -1);
  f["scrub_iterate"] = Num(step ? step->iterate : -1);
  f["scrub_cost"] = Num(step ? step->cost : result ? result->trace.final_cost : 0.0);
  // Where the image view drew the map lines: the mean of their projected endpoints.
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (const render::Overlay2d::Segment& s : a.image_overlay_.segments) {
    if (s.pick_index < kMapPickOffset) continue;
    sum += (s.start + s.end).cast<double>();
    n += 2;
  }
  f["map_overlay_mean_x"] = Num(n ? sum.x() / n : -1);
  f["map_overlay_mean_y"] = Num(n ? sum.y() / n : -1);
  // Labelling (PairLabeller): pairs, the pending pick, selection, history, file, last message.
  const PairLabeller& labeller = a.labelling_->labeller();
  f["label.pairs"] = Num(labeller.pairs().size());
  f["label.pending"] = Num(labeller.pending().has_value());
  f["label.selected"] = Num(labeller.selected());
  f["label.can_undo"] = Num(labeller.history().CanUndo());
  f["label.can_redo"] = Num(labeller.history().CanRedo());
  f["label.file"] = labeller.autosave_path().string();
  f["label.message"] = a.labelling_->message();
  f["label.solved"] = Num(a.labelling_->solved_cam_from_map().has_value());
  f["label.hover_map_id"] = Num(a.labelling_->hover_map_id());
  f["label.hover_cloud_index"] = Num(a.labelling_->hover_cloud_index());
  f["label.hover"] = a.labelling_->hover_text();
  f["label.last_snap"] = SnapKindName(a.labelling_->last_snap().kind);
  f["label.pick_mode"] = MapPickModeName(a.labelling_->pick_mode);
  f["label.pending_cloud_index"] = Num(labeller.pending() ? labeller.pending()->cloud_index : -1);
  f["label.cloud_pairs"] = Num(
      std::count_if(labeller.pairs().pairs.begin(), labeller.pairs().pairs.end(),
                    [](const core::PointPair& p) { return p.source == core::PairSource::kCloud; }));
  // The tiles: inside the display, and together covering all of it (nothing unpainted).
  bool inside = true;
  double area = 0;
  for (const auto& [role, r] : a.shown_.windows) {
    f["window." + role + ".x"] = Num(r.x);
    f["window." + role + ".y"] = Num(r.y);
    f["window." + role + ".w"] = Num(r.w);
    f["window." + role + ".h"] = Num(r.h);
    if (role == "help" || role == "sections") continue;  // not tiles
    inside &= r.x >= -0.5f && r.y >= -0.5f && r.right() <= io.DisplaySize.x + 0.5f &&
              r.bottom() <= io.DisplaySize.y + 0.5f;
    area += static_cast<double>(r.w) * r.h;
  }
  f["layout_inside"] = Num(inside);
  // Where each named widget was (screen units): for scripts, and for real clicks (xdotool).
  for (const auto& [name, r] : a.panel_.widgets) {
    f["widget." + name] = Num(r.x) + " " + Num(r.y) + " " + Num(r.w) + " " + Num(r.h);
  }
  // Every tile where the layout puts it (a drag that moved a window breaks this).
  const GuiLayout& l = a.shown_.layout;
  const std::pair<const char*, Rect> tiles[] = {{"side", l.side},
                                                {"image", l.image},
                                                {"map", l.map},
                                                {"timeline", l.timeline},
                                                {"status", l.status}};
  bool matches = true;
  for (const auto& [role, want] : tiles) {
    const auto it = a.shown_.windows.find(role);
    matches &= it != a.shown_.windows.end() && std::abs(it->second.x - want.x) < 0.5f &&
               std::abs(it->second.y - want.y) < 0.5f && std::abs(it->second.w - want.w) < 0.5f &&
               std::abs(it->second.h - want.h) < 0.5f;
  }
  f["layout_matches"] = Num(matches);
  f["coverage"] =
      Num(area / std::max(1.0, static_cast<double>(io.DisplaySize.x) * io.DisplaySize.y));
  for (const auto& [name, open] : a.shown_.sections) f["section." + ScriptName(name)] = Num(open);
  for (const auto& [layer, name] : kLayerNames) {
    f[std::string("layer.") + name] = Num(t[layer].on);
    f[std::string("layer.") + name + ".opacity"] = Num(t[layer].opacity);
  }
  // The sliders' options, as the session file writes them (equal text: equal options).
  f["edited_options_hash"] = Num(
      static_cast<double>(std::hash<std::string>()(TrackerOptionsJson(a.panel_.edited)) % 999983));
  // Each slider option as `option.SECTION.KEY` (numbers as numbers, booleans 1 / 0).
  const nlohmann::json options = nlohmann::json::parse(TrackerOptionsJson(a.panel_.edited));
  for (const auto& [section, fields] : options.items()) {
    for (const auto& [key, value] : fields.items()) {
      f["option." + section + "." + key] = value.is_boolean()  ? Num(value.get<bool>())
                                           : value.is_number() ? Num(value.get<double>())
                                           : value.is_string() ? value.get<std::string>()
                                                               : value.dump();
    }
  }
  // What-if A/B: A pinned, both columns and the pose delta B - A.
  const WhatIf& w = a.what_if_;
  f["ab_pinned"] = Num(w.a.has_value());
  const core::FrameResult* ra = w.result_a ? &*w.result_a : nullptr;
  f["ab_a_pairs"] = Num(ra ? ra->trace.pairs_after_refinement : -1);
  f["ab_a_cost"] = Num(ra ? ra->trace.final_cost : -1);
  f["ab_b_pairs"] = Num(result ? result->trace.pairs_after_refinement : -1);
  f["ab_b_cost"] = Num(result ? result->trace.final_cost : -1);
  f["ab_delta_m"] = Num(ra && result ? core::TranslationDistance(ra->cam_from_map.Inverse(),
                                                                 result->cam_from_map.Inverse())
                                     : -1);
  f["map_colors"] = core::NameOf(kMapColorModeNames, t.map_colors);
  f["trajectory_colors"] = core::NameOf(kTrajectoryColorModeNames, t.trajectory_colors);
  LayerFields(a, &f);
  return f;
}

}  // namespace lineloc::app::gui
