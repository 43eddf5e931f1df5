#include "lineloc/app/gui/gui_session.h"

#include "lineloc/core/io.h"
#include "lineloc/core/option_text.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace lineloc::app::gui {
namespace {

using nlohmann::json;

// The config sections of the tracker's options, bound to `o` (registration: its recovery's).
std::vector<core::ConfigSection> TrackerSections(core::TrackerOptions* o) {
  return {core::MakeSection("visibility", "", &o->visibility),
          core::MakeSection("matcher", "", &o->matcher),
          core::MakeSection("optimizer", "", &o->optimizer),
          core::MakeSection("tracker", "", o),
          core::MakeSection("vio", "", &o->vio),
          core::MakeSection("confidence", "", &o->confidence),
          core::MakeSection("recovery", "", &o->recovery),
          core::MakeSection("registration", "", &o->recovery.registration)};
}

// Writes the visited fields as JSON values (enums by name).
class JsonWriter final : public core::FieldVisitor {
 public:
  explicit JsonWriter(json* out) : out_(out) {}
  void Field(const char* name, double* v, const char*) override { (*out_)[name] = *v; }
  void Field(const char* name, int* v, const char*) override { (*out_)[name] = *v; }
  void Field(const char* name, bool* v, const char*) override { (*out_)[name] = *v; }
  void Field(const char* name, std::string* v, const char*) override { (*out_)[name] = *v; }
  void Field(const char* name, const core::EnumField& v, const char*) override {
    (*out_)[name] = v.current >= 0 ? v.names[v.current] : "unknown";
  }

 private:
  json* out_;
};

json OptionsJson(core::TrackerOptions options) {
  json j = json::object();
  for (const core::ConfigSection& s : TrackerSections(&options)) {
    json section = json::object();
    JsonWriter writer(&section);
    s.visit(&writer);
    j[s.name] = section;
  }
  return j;
}

// The string fields of TrackArgs a session keeps, paths made absolute.
std::vector<std::pair<const char*, std::string*>> InputStrings(TrackArgs* a) {
  return {{"dataset", &a->dataset},
          {"bag", &a->bag},
          {"image_topic", &a->image_topic},
          {"prior_bag", &a->prior_bag},
          {"prior_topic", &a->prior_topic},
          {"camera", &a->camera},
          {"map", &a->map},
          {"prior", &a->prior},
          {"lines_dir", &a->lines_dir},
          {"detector", &a->detector},
          {"init", &a->init},
          {"config", &a->config},
          {"bias", &a->bias},
          {"solver", &a->solver}};
}

bool IsPathKey(const std::string& key) {
  return key != "image_topic" && key != "prior_topic" && key != "detector" && key != "init" &&
         key != "solver";
}

json InputsJson(TrackArgs args) {
  json j = json::object();
  for (const auto& [key, value] : InputStrings(&args)) {
    const bool path = IsPathKey(key) && !value->empty() && *value != "none";
    j[key] = path ? std::filesystem::absolute(*value).lexically_normal().string() : *value;
  }
  j["detect"] = args.detect;
  j["max_frames"] = args.max_frames;
  j["register_first"] = args.register_first;
  return j;
}

}  // namespace

std::string TrackerOptionsJson(const core::TrackerOptions& options) {
  return OptionsJson(options).dump();
}

std::string GuiSessionJson(const GuiSession& s) {
  json j;
  j["lineloc_gui_session"] = kGuiSessionVersion;
  j["inputs"] = InputsJson(s.inputs);
  j["options"] = {{"opened", OptionsJson(s.opened)}, {"edited", OptionsJson(s.edited)}};
  j["frame"] = s.frame;
  j["window"] = {s.width, s.height};
  j["layout"] = {{"side", s.layout.side}, {"image", s.layout.image}};
  j["image_view"] = {{"zoom", s.image_zoom},
                     {"centre", {s.image_centre.x(), s.image_centre.y()}},
                     {"loupe", s.loupe}};
  const Eigen::Vector3d& t = s.orbit.target;
  j["map_view"] = {{"target", {t.x(), t.y(), t.z()}},
                   {"distance", s.orbit.distance_m},
                   {"yaw", s.orbit.yaw_deg},
                   {"pitch", s.orbit.pitch_deg}};
  json layers = json::object();
  for (const auto& [layer, name] : kLayerNames) {
    layers[name] = {{"on", s.toggles[layer].on}, {"opacity", s.toggles[layer].opacity}};
  }
  j["layers"] = layers;
  j["map_colors"] = core::NameOf(kMapColorModeNames, s.toggles.map_colors);
  j["trajectory_colors"] = core::NameOf(kTrajectoryColorModeNames, s.toggles.trajectory_colors);
  j["round"] = s.toggles.round;
  j["scrub_step"] = s.toggles.scrub_step;
  j["selected_map_id"] = s.toggles.selected_map_id;
  j["selected_line2d"] = s.toggles.selected_line2d;
  return j.dump(2) + "\n";
}

core::Status WriteGuiSession(const std::filesystem::path& path, const GuiSession& session) {
  return core::WriteFileAtomic(path, GuiSessionJson(session));
}

namespace {

// Reads the keys of a session object, naming the key path and the expectation on error.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const core::Status& status() const { return status_; }

  // A number (any JSON number) into *v; absent keys keep *v.
  template <typename T>
  void Number(const json& j, const std::string& key, const std::string& where, T* v,
              double lo = -1e300, double hi = 1e300) {
    if (!j.contains(key) || !status_.ok()) return;
    const json& x = j[key];
    if (!x.is_number() || x.get<double>() < lo || x.get<double>() > hi ||
        (std::is_integral_v<T> && !x.is_number_integer())) {
      return Fail(where + key, std::is_integral_v<T> ? "an integer" : "a number", lo, hi);
    }
    *v = x.get<T>();
  }
  void Bool(const json& j, const std::string& key, const std::string& where, bool* v) {
    if (!j.contains(key) || !status_.ok()) return;
    if (!j[key].is_boolean()) return Fail(where + key, "true or false");
    *v = j[key].get<bool>();
  }
  void String(const json& j, const std::string& key, const std::string& where, std::string* v) {
    if (!j.contains(key) || !status_.ok()) return;
    if (!j[key].is_string()) return Fail(where + key, "a string");
    *v = j[key].get<std::string>();
  }
  // An array of n numbers.
  void Numbers(const json& j, const std::string& key, const std::string& where, int n,
               double* out) {
    if (!j.contains(key) || !status_.ok()) return;
    const json& x = j[key];
    bool ok = x.is_array() && static_cast<int>(x.size()) == n;
    for (int i = 0; ok && i < n; ++i) ok = x[i].is_number();
    if (!ok) return Fail(where + key, "an array of " + std::to_string(n) + " numbers");
    for (int i = 0; i < n; ++i) out[i] = x[i].get<double>();
  }
  template <typename E, std::size_t N>
  void Enum(const json& j, const std::string& key, const core::EnumName<E> (&table)[N], E* v) {
    std::string text;
    String(j, key, "", &text);
    if (!status_.ok() || text.empty()) return;
    if (!core::ParseEnum(table, text, v)) Fail(key, "one of " + core::AllowedNames(table, ", "));
  }
  void Options(const json& j, const std::string& where, core::TrackerOptions* o);
  void Fail(const std::string& key, const std::string& expected, double lo = -1e300,
            double hi = 1e300) {
    std::string range;
    if (lo > -1e300) range = " in [" + Text(lo) + ", " + Text(hi) + "]";
    status_ = core::Status::InvalidArgument(file_ + ": " + key + ": expected " + expected + range);
  }

 private:
  static std::string Text(double v) {
    char text[32];
    std::snprintf(text, sizeof(text), "%g", v);
    return text;
  }
  std::string file_;
  core::Status status_;
};

void Reader::Options(const json& j, const std::string& where, core::TrackerOptions* o) {
  if (!status_.ok()) return;
  if (!j.is_object()) return Fail(where, "an object of sections");
  for (const core::ConfigSection& section : TrackerSections(o)) {
    if (!j.contains(section.name)) continue;
    const json& s = j[section.name];
    if (!s.is_object()) return Fail(where + section.name, "an object of option: value");
    for (const auto& [key, value] : s.items()) {
      const std::string text = value.is_string() ? value.get<std::string>() : value.dump();
      const core::Status set = core::SetOptionFromText(section, key, text);
      if (!set.ok()) {
        status_ = core::Status::InvalidArgument(file_ + ": " + where + set.message());
        return;
      }
    }
  }
  for (const auto& [name, value] : j.items()) {
    bool known = false;
    for (const core::ConfigSection& section : TrackerSections(o)) known |= section.name == name;
    if (!known) return Fail(where + name, "a tracker section (visibility matcher optimizer ...)");
  }
}

// Line of byte offset `at` in `text`, 1-based.
int LineAt(const std::string& text, std::size_t at) {
  return 1 +
         static_cast<int>(std::count(text.begin(), text.begin() + std::min(at, text.size()), '\n'));
}

}  // namespace

core::Status ReadGuiSession(const std::filesystem::path& path, GuiSession* session) {
  std::string text;
  LINELOC_RETURN_IF_ERROR(core::ReadFileToString(path, &text));
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    return core::Status::ParseError(path, LineAt(text, e.byte == 0 ? 0 : e.byte - 1),
                                    std::string("not JSON: ") + e.what());
  }
  Reader r(path.string());
  if (!j.is_object() || !j.contains("lineloc_gui_session")) {
    r.Fail("lineloc_gui_session", "a GUI session object with \"lineloc_gui_session\": 1");
    return r.status();
  }
  int version = 0;
  r.Number(j, "lineloc_gui_session", "", &version, kGuiSessionVersion, kGuiSessionVersion);
  GuiSession s;
  if (j.contains("inputs")) {
    const json& in = j["inputs"];
    for (const auto& [key, value] : InputStrings(&s.inputs)) r.String(in, key, "inputs.", value);
    r.Bool(in, "detect", "inputs.", &s.inputs.detect);
    r.Number(in, "max_frames", "inputs.", &s.inputs.max_frames, 0, 1e9);
    r.Bool(in, "register_first", "inputs.", &s.inputs.register_first);
  }
  if (j.contains("options")) {
    const json& o = j["options"];
    if (o.contains("opened")) r.Options(o["opened"], "options.opened.", &s.opened);
    s.edited = s.opened;
    if (o.contains("edited")) r.Options(o["edited"], "options.edited.", &s.edited);
  }
  r.Number(j, "frame", "", &s.frame, 0, 1e9);
  double window[2] = {1600, 900};
  r.Numbers(j, "window", "", 2, window);
  s.width = static_cast<int>(window[0]);
  s.height = static_cast<int>(window[1]);
  if (j.contains("layout")) {
    r.Number(j["layout"], "side", "layout.", &s.layout.side, 0.1, 0.9);
    r.Number(j["layout"], "image", "layout.", &s.layout.image, 0.1, 0.9);
  }
  if (j.contains("image_view")) {
    const json& v = j["image_view"];
    r.Number(v, "zoom", "image_view.", &s.image_zoom, 1, 32);
    double centre[2] = {-1, -1};
    r.Numbers(v, "centre", "image_view.", 2, centre);
    s.image_centre = Eigen::Vector2f(static_cast<float>(centre[0]), static_cast<float>(centre[1]));
    r.Bool(v, "loupe", "image_view.", &s.loupe);
  }
  if (j.contains("map_view")) {
    const json& v = j["map_view"];
    r.Numbers(v, "target", "map_view.", 3, s.orbit.target.data());
    r.Number(v, "distance", "map_view.", &s.orbit.distance_m, 1e-3, 1e6);
    r.Number(v, "yaw", "map_view.", &s.orbit.yaw_deg);
    r.Number(v, "pitch", "map_view.", &s.orbit.pitch_deg, -90, 90);
  }
  if (j.contains("layers")) {
    for (const auto& [layer, name] : kLayerNames) {
      if (!j["layers"].contains(name)) continue;
      const std::string where = std::string("layers.") + name + ".";
      r.Bool(j["layers"][name], "on", where, &s.toggles[layer].on);
      r.Number(j["layers"][name], "opacity", where, &s.toggles[layer].opacity, 0, 1);
    }
  }
  r.Enum(j, "map_colors", kMapColorModeNames, &s.toggles.map_colors);
  r.Enum(j, "trajectory_colors", kTrajectoryColorModeNames, &s.toggles.trajectory_colors);
  r.Number(j, "round", "", &s.toggles.round, -1, 1e6);
  r.Number(j, "scrub_step", "", &s.toggles.scrub_step, -1, 1e9);
  r.Number(j, "selected_map_id", "", &s.toggles.selected_map_id, -1, 1e9);
  r.Number(j, "selected_line2d", "", &s.toggles.selected_line2d, -1, 1e9);
  if (r.status().ok() && (s.width < 320 || s.height < 240)) r.Fail("window", "at least [320, 240]");
  if (!r.status().ok()) return r.status();
  *session = std::move(s);
  return core::Status::Ok();
}

}  // namespace lineloc::app::gui
