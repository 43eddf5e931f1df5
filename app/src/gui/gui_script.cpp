#include "lineloc/app/gui/gui_script.h"

#include "lineloc/render/imgui_renderer.h"

#include <imgui.h>

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

namespace lineloc::app::gui {
namespace {

constexpr const char* kVerbNames[] = {"frames", "size",       "step",   "seek",  "key",
                                      "click",  "rclick",     "drag",   "wheel", "set",
                                      "layer",  "screenshot", "assert", "dump",  "colors"};
constexpr const char* kTargetNames[] = {"screen",  "image",   "map",       "widget",
                                        "mapline", "mapview", "cloudpoint"};
constexpr const char* kOps[] = {"==", "!=", "<", "<=", ">", ">=", "contains"};

bool ParseInt(const std::string& text, int* value) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') return false;
  *value = static_cast<int>(v);
  return true;
}

bool ParseFloat(const std::string& text, float* value) {
  char* end = nullptr;
  const float v = std::strtof(text.c_str(), &end);
  if (text.empty() || *end != '\0') return false;
  *value = v;
  return true;
}

// Reads one TARGET from words[*i...]; advances *i past it.
bool ParseTarget(const std::vector<std::string>& words, size_t* i, ScriptTarget* target,
                 std::string* expected) {
  *expected =
      "a target: screen X Y | image X Y | map X Y | widget NAME [FX FY] | mapline ID | mapview ID "
      "| cloudpoint INDEX";
  if (*i >= words.size()) return false;
  const std::string& kind = words[(*i)++];
  // Two numbers at words[*i], words[*i + 1], consumed when both parse.
  auto two_floats = [&](float* x, float* y) {
    float a = 0, b = 0;
    if (*i + 2 > words.size() || !ParseFloat(words[*i], &a) || !ParseFloat(words[*i + 1], &b))
      return false;
    *x = a;
    *y = b;
    *i += 2;
    return true;
  };
  for (int k = 0; k < static_cast<int>(std::size(kTargetNames)); ++k) {
    if (kind != kTargetNames[k]) continue;
    target->kind = static_cast<TargetKind>(k);
    switch (target->kind) {
      case TargetKind::kMapLine:
      case TargetKind::kMapViewLine:
      case TargetKind::kCloudPoint:
        return *i < words.size() && ParseInt(words[(*i)++], &target->id) && target->id >= 0;
      case TargetKind::kWidget:
        if (*i >= words.size()) return false;
        target->name = words[(*i)++];
        target->x = target->y = 0.5f;
        two_floats(&target->x, &target->y);  // optional
        return true;
      default:
        return two_floats(&target->x, &target->y);
    }
  }
  return false;
}

std::vector<std::string> Words(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line);
  for (std::string w; in >> w;) {
    if (w[0] == '#') break;
    words.push_back(w);
  }
  return words;
}

// The rest of one line after the verb; `expected` says what the verb wants.
bool ParseArguments(const std::vector<std::string>& w, ScriptAction* a, std::string* expected) {
  const size_t n = w.size();
  size_t i = 1;
  switch (a->verb) {
    case ScriptVerb::kFrames:
      *expected = "frames N (N >= 1)";
      return n == 2 && ParseInt(w[1], &a->count) && a->count >= 1;
    case ScriptVerb::kSize:
      *expected = "size W H (each 200..8192)";
      return n == 3 && ParseInt(w[1], &a->count) && ParseInt(w[2], &a->count2) && a->count >= 200 &&
             a->count2 >= 200 && a->count <= 8192 && a->count2 <= 8192;
    case ScriptVerb::kStep:
      *expected = "step [N]";
      return n == 1 || (n == 2 && ParseInt(w[1], &a->count));
    case ScriptVerb::kSeek:
      *expected = "seek K (K >= 0)";
      return n == 2 && ParseInt(w[1], &a->count) && a->count >= 0;
    case ScriptVerb::kKey:
      *expected =
          "key NAME: left right space f1 ? [ ] escape delete, a letter or digit, with optional "
          "ctrl+ / shift+ prefixes (ctrl+z)";
      if (n != 2) return false;
      a->name = w[1];
      return ScriptKeyChord(a->name, nullptr, nullptr) != -1;
    case ScriptVerb::kClick:
    case ScriptVerb::kRightClick: {
      ScriptTarget t;
      if (!ParseTarget(w, &i, &t, expected) || i != n) return false;
      a->targets = {t};
      return true;
    }
    case ScriptVerb::kDrag: {
      ScriptTarget from, to;
      if (!ParseTarget(w, &i, &from, expected) || !ParseTarget(w, &i, &to, expected)) return false;
      *expected = "drag TARGET TARGET [right]";
      a->right = i < n && w[i] == "right";
      a->targets = {from, to};
      return i + (a->right ? 1 : 0) == n;
    }
    case ScriptVerb::kWheel: {
      ScriptTarget t;
      if (!ParseTarget(w, &i, &t, expected)) return false;
      *expected = "wheel TARGET STEPS";
      a->targets = {t};
      return i + 1 == n && ParseInt(w[i], &a->count);
    }
    case ScriptVerb::kSet:
      *expected = "set SECTION.KEY VALUE";
      if (n != 3 || w[1].find('.') == std::string::npos) return false;
      a->name = w[1];
      a->value = w[2];
      return true;
    case ScriptVerb::kLayer: {
      *expected = "layer NAME on|off|OPACITY (0..1)";
      float opacity = 0;
      if (n != 3 || (w[2] != "on" && w[2] != "off" &&
                     !(ParseFloat(w[2], &opacity) && opacity >= 0 && opacity <= 1))) {
        return false;
      }
      a->name = w[1];
      a->value = w[2];
      return true;
    }
    case ScriptVerb::kColors:
      *expected = "colors map|trajectory MODE";
      if (n != 3 || (w[1] != "map" && w[1] != "trajectory")) return false;
      a->name = w[1];
      a->value = w[2];
      return true;
    case ScriptVerb::kScreenshot:
      *expected = "screenshot PATH";
      if (n != 2) return false;
      a->value = w[1];
      return true;
    case ScriptVerb::kDump:
      *expected = "dump (no arguments)";
      return n == 1;
    case ScriptVerb::kAssert:
      *expected = "assert FIELD OP VALUE with OP one of == != < <= > >= contains";
      if (n < 4) return false;
      a->name = w[1];
      a->op = w[2];
      a->value = w[3];
      for (size_t k = 4; k < n; ++k) a->value += " " + w[k];
      for (const char* op : kOps) {
        if (a->op == op) return true;
      }
      return false;
  }
  return false;
}

}  // namespace

const char* ScriptVerbName(ScriptVerb verb) { return kVerbNames[static_cast<int>(verb)]; }
const char* TargetKindName(TargetKind kind) { return kTargetNames[static_cast<int>(kind)]; }

int ScriptKeyCode(const std::string& name) {
  if (name == "left") return ImGuiKey_LeftArrow;
  if (name == "right") return ImGuiKey_RightArrow;
  if (name == "space") return ImGuiKey_Space;
  if (name == "escape") return ImGuiKey_Escape;
  if (name == "f1") return render::kRawKeyF1;
  if (name == "?" || name == "[" || name == "]") return 0;  // typed as text
  if (name == "delete") return ImGuiKey_Delete;
  if (name.size() == 1 && std::isalnum(static_cast<unsigned char>(name[0]))) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
    // Z and Y are read through ImGui's key map (undo / redo); other letters and digits by
    // their ASCII code, which is also their GLFW key code.
    if (c == 'Z') return ImGuiKey_Z;
    if (c == 'Y') return ImGuiKey_Y;
    return c;
  }
  return -1;
}

int ScriptKeyChord(const std::string& chord, bool* ctrl, bool* shift) {
  std::string rest = chord;
  bool c = false, s = false;
  for (bool more = true; more;) {
    more = false;
    if (rest.rfind("ctrl+", 0) == 0 && rest.size() > 5) rest = rest.substr(5), c = more = true;
    if (rest.rfind("shift+", 0) == 0 && rest.size() > 6) rest = rest.substr(6), s = more = true;
  }
  if (ctrl) *ctrl = c;
  if (shift) *shift = s;
  if (rest == "?" && (c || s)) return -1;  // typed text takes no modifiers
  return ScriptKeyCode(rest);
}

core::Status ParseGuiScriptText(const std::string& text, const std::string& name,
                                GuiScriptFile* out) {
  out->path = name;
  out->actions.clear();
  std::istringstream in(text);
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const std::vector<std::string> words = Words(line);
    if (words.empty()) continue;
    ScriptAction action;
    action.line = line_number;
    int verb = -1;
    for (int v = 0; v < static_cast<int>(std::size(kVerbNames)); ++v) {
      if (words[0] == kVerbNames[v]) verb = v;
    }
    const std::string where = name + ":" + std::to_string(line_number) + ": ";
    if (verb < 0) {
      return core::Status::InvalidArgument(where + "unknown action '" + words[0] +
                                           "'; expected one of frames size step seek key click "
                                           "rclick drag wheel set layer colors screenshot assert "
                                           "dump");
    }
    action.verb = static_cast<ScriptVerb>(verb);
    std::string expected;
    if (!ParseArguments(words, &action, &expected)) {
      return core::Status::InvalidArgument(where + "expected " + expected + ", got '" + line + "'");
    }
    out->actions.push_back(std::move(action));
  }
  return core::Status::Ok();
}

core::Status ParseGuiScript(const std::filesystem::path& path, GuiScriptFile* out) {
  std::ifstream in(path);
  if (!in) return core::Status::NotFound(path.string() + ": cannot open the GUI script");
  std::stringstream text;
  text << in.rdbuf();
  return ParseGuiScriptText(text.str(), path.string(), out);
}

bool CompareField(const std::string& actual, const std::string& op, const std::string& expected,
                  std::string* why) {
  char* end_a = nullptr;
  char* end_e = nullptr;
  const double a = std::strtod(actual.c_str(), &end_a);
  const double e = std::strtod(expected.c_str(), &end_e);
  const bool numbers = !actual.empty() && !expected.empty() && *end_a == '\0' && *end_e == '\0';
  bool holds = false;
  if (op == "contains") {
    holds = actual.find(expected) != std::string::npos;
  } else if (numbers) {
    holds = op == "=="   ? a == e
            : op == "!=" ? a != e
            : op == "<"  ? a < e
            : op == "<=" ? a <= e
            : op == ">"  ? a > e
                         : a >= e;
  } else if (op == "==" || op == "!=") {
    holds = (actual == expected) == (op == "==");
  }
  if (!holds) *why = "'" + actual + "' " + op + " '" + expected + "' does not hold";
  return holds;
}

}  // namespace lineloc::app::gui
