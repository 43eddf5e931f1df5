#pragma once

// Runs a parsed GUI script against the app: input actions become per-frame mouse and key
// states (press, hold, release, with a settle frame after each), direct actions (seek, set,
// layer, size, screenshot, assert) act between frames on the app's state.

#include "gui_app_internal.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lineloc::app::gui {

class ScriptPlayer {
 public:
  ScriptPlayer(GuiApp* app, const GuiScriptFile* script) : app_(app), script_(script) {}
  // The input of the next GUI frame; nullopt when the script has ended.
  std::optional<render::ScriptedInput> Next();
  // False when an assert failed (each failure is printed with its line).
  bool ok() const { return failures_ == 0; }

  // The state `assert` reads, by field name (docs/gui.md lists them).
  static std::map<std::string, std::string> StateFields(const GuiApp& app);

 private:
  // The fields of the layers and colour modes (part of StateFields).
  static void LayerFields(const GuiApp& app, std::map<std::string, std::string>* fields);

 private:
  // Expands the action at index_ into frames_ (input actions) or performs it (direct ones).
  void Start(const ScriptAction& action);
  std::optional<Eigen::Vector2f> Resolve(const ScriptTarget& target, const ScriptAction& action);
  std::optional<Eigen::Vector2f> MapViewScreen(const Eigen::Vector3d& p_in_map) const;
  void Fail(const ScriptAction& action, const std::string& why);
  void Idle(int n);

  GuiApp* app_;
  const GuiScriptFile* script_;
  size_t index_ = 0;
  std::vector<render::ScriptedInput> frames_;  // queued input frames of the current action
  size_t frame_ = 0;
  Eigen::Vector2f mouse_ = {-1.0f, -1.0f};  // where the mouse rests between actions
  int failures_ = 0;
  bool started_ = false;
};

}  // namespace lineloc::app::gui
