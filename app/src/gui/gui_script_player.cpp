#include "gui_script_player.h"

#include "lineloc/app/gui/labelling_ui.h"
#include "lineloc/core/config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace lineloc::app::gui {
namespace {

// Sets the one field `key` of a section from text; `found` tells whether it exists.
class SetField final : public core::FieldVisitor {
 public:
  SetField(std::string key, std::string value) : key_(std::move(key)), value_(std::move(value)) {}
  void Field(const char* name, double* v, const char*) override {
    if (Match(name)) ok_ = Parse(&*v);
  }
  void Field(const char* name, int* v, const char*) override {
    double d = 0;
    if (Match(name) && (ok_ = Parse(&d))) *v = static_cast<int>(d);
  }
  void Field(const char* name, bool* v, const char*) override {
    if (!Match(name)) return;
    ok_ = value_ == "true" || value_ == "false" || value_ == "1" || value_ == "0";
    *v = value_ == "true" || value_ == "1";
  }
  void Field(const char* name, std::string* v, const char*) override {
    if (Match(name)) *v = value_, ok_ = true;
  }
  void Field(const char* name, const core::EnumField& v, const char*) override {
    if (!Match(name)) return;
    for (size_t i = 0; i < v.names.size(); ++i) {
      if (value_ == v.names[i]) {
        v.set(static_cast<int>(i));
        ok_ = true;
      }
    }
  }
  bool found() const { return found_; }
  bool ok() const { return ok_; }

 private:
  bool Match(const char* name) {
    if (key_ != name) return false;
    found_ = true;
    return true;
  }
  bool Parse(double* v) const {
    char* end = nullptr;
    *v = std::strtod(value_.c_str(), &end);
    return !value_.empty() && *end == '\0';
  }
  std::string key_, value_;
  bool found_ = false, ok_ = false;
};

bool* LayerToggle(ViewToggles* t, const std::string& name) {
  if (name == "lines2d") return &t->show_lines2d;
  if (name == "matches") return &t->show_matches;
  if (name == "visible") return &t->show_visible;
  if (name == "culled") return &t->show_culled;
  if (name == "gt_projection") return &t->show_groundtruth_projection;
  if (name == "prior") return &t->show_prior;
  if (name == "tracked") return &t->show_tracked;
  if (name == "groundtruth") return &t->show_groundtruth;
  return nullptr;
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
      // The orbit view's pinhole (OpenCV axes) at the pane's renderer size, then back to screen
      // units through the pane's scale.
      const render::Renderer& r = *a.map_pane_.renderer;
      const render::ViewCamera view = a.orbit_.View(r.width(), r.height());
      const Eigen::Vector3d p = view.cam_from_world * map.segments[t.id].Midpoint();
      if (p.z() <= view.near_m) break;
      const Eigen::Vector2f px(
          static_cast<float>(view.intrinsics.fx * p.x() / p.z() + view.intrinsics.cx),
          static_cast<float>(view.intrinsics.fy * p.y() / p.z() + view.intrinsics.cy));
      const ImVec2 s = a.map_pane_.ScreenOf(px);
      return Eigen::Vector2f(s.x, s.y);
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
      if (action.name == "?") {
        down.text = "?";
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
      core::LinelocConfig config;
      config.tracker = a.panel_.edited;
      SetField setter(key, action.value);
      for (const core::ConfigSection& s : config.Sections()) {
        if (s.name == section) s.visit(&setter);
      }
      if (!setter.found() || !setter.ok()) {
        return Fail(action, "no tracker option '" + action.name + "' taking '" + action.value +
                                "' (see lineloc config --dump)");
      }
      a.panel_.edited = config.tracker;
      a.pending_.rerun = true;
      return Idle(2);
    }
    case ScriptVerb::kLayer: {
      bool* toggle = LayerToggle(&a.panel_.toggles, action.name);
      if (!toggle) {
        return Fail(action, "unknown layer '" + action.name +
                                "' (lines2d matches visible culled gt_projection prior tracked "
                                "groundtruth)");
      }
      *toggle = action.value == "on";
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

}  // namespace lineloc::app::gui

namespace lineloc::app::gui {
namespace {

std::string Num(double v) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.6g", v);
  return text;
}

}  // namespace

std::map<std::string, std::string> ScriptPlayer::StateFields(const GuiApp& a) {
  std::map<std::string, std::string> f;
  const ImGuiIO& io = ImGui::GetIO();
  const ViewToggles& t = a.panel_.toggles;
  f["frame"] = Num(a.session_.current());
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
  f["hover_x"] = Num(a.shown_.hover_image_px ? a.shown_.hover_image_px->x() : -1);
  f["hover_y"] = Num(a.shown_.hover_image_px ? a.shown_.hover_image_px->y() : -1);
  const core::FrameResult* result = a.session_.Result(a.session_.current());
  f["pairs"] = Num(result ? result->trace.pairs_after_refinement : -1);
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
  for (const char* layer : {"lines2d", "matches", "visible", "culled", "gt_projection", "prior",
                            "tracked", "groundtruth"}) {
    ViewToggles copy = t;
    f[std::string("layer.") + layer] = Num(*LayerToggle(&copy, layer));
  }
  return f;
}

}  // namespace lineloc::app::gui
