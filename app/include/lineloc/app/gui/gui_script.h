#pragma once

// `lineloc gui --script FILE`: a documented list of GUI actions, one per line, run headless
// (OSMesa) or in a window. The base of the GUI tests and of reproducible bug reports.
//
//   # comment                      blank lines and comments are skipped
//   frames N                       run N GUI frames with no input
//   size W H                       resize the window (headless: the display) to W x H
//   step [N]                       go N frames forward (default 1), as the > button does
//   seek K                         go to frame K
//   key NAME                       press and release a key: left right space f1 ? [ ] escape
//                                  delete, a letter or digit; prefixes ctrl+ shift+ (key ctrl+z)
//   click TARGET                   left click (press, release) at a target, see below
//   rclick TARGET                  right click
//   drag TARGET TARGET [right]     press at the first, move to the second, release
//   wheel TARGET STEPS             mouse wheel at a target (positive: zoom in)
//   set SECTION.KEY VALUE          a tracker option as in the config file, then re-run the frame
//   layer NAME on|off|O            a layer on / off, or on at opacity O (0..1), docs/gui.md
//   colors map|trajectory MODE     colour mode: map state|height|match_count|never_matched,
//                                  trajectory solid|error
//   screenshot PATH                PNG of the whole GUI as it is now
//   assert FIELD OP VALUE          OP: == != < <= > >= contains; fails the run (exit 1)
//   dump                           print every state field and its value (for writing asserts)
//
// TARGET: `screen X Y` (screen units), `image X Y` (undistorted image pixels), `map X Y`
// (map-view pixels from its top left), `widget NAME [FX FY]` (a named control, at fractions of
// its box, default its centre), `mapline ID` (the middle of map line ID as drawn in the image
// view), `mapview ID` (the middle of map line ID in the map view). FIELD: a name from
// `GuiApp::StateFields` (docs/gui.md lists them).

#include "lineloc/core/status.h"

#include <filesystem>
#include <string>
#include <vector>

namespace lineloc::app::gui {

enum class ScriptVerb {
  kFrames,
  kSize,
  kStep,
  kSeek,
  kKey,
  kClick,
  kRightClick,
  kDrag,
  kWheel,
  kSet,
  kLayer,
  kScreenshot,
  kAssert,
  kDump,
  kColors,
};
const char* ScriptVerbName(ScriptVerb verb);

enum class TargetKind { kScreen, kImage, kMap, kWidget, kMapLine, kMapViewLine, kCloudPoint };
const char* TargetKindName(TargetKind kind);

struct ScriptTarget {
  TargetKind kind = TargetKind::kScreen;
  float x = 0.5f, y = 0.5f;  // screen/image/map coordinates, or fractions of a widget's box
  std::string name;          // widget name
  int id = -1;               // map line id
};

struct ScriptAction {
  ScriptVerb verb = ScriptVerb::kFrames;
  int line = 0;    // 1-based line in the script file
  int count = 1;   // frames, step, seek (frame), wheel steps, size width
  int count2 = 0;  // size height
  std::vector<ScriptTarget> targets;
  bool right = false;           // drag with the right button
  std::string name, op, value;  // key name; set key/value; layer name/state; assert field/op/value
};

struct GuiScriptFile {
  std::filesystem::path path;
  std::vector<ScriptAction> actions;
};

// Parses a script; errors name the file and line and what was expected.
[[nodiscard]] core::Status ParseGuiScript(const std::filesystem::path& path, GuiScriptFile* out);
[[nodiscard]] core::Status ParseGuiScriptText(const std::string& text, const std::string& name,
                                              GuiScriptFile* out);

// Key names of `key`: left, right, space, f1, escape, delete, a letter or digit (as the
// labelling shortcuts read them); ?, [ and ] are typed as text (code 0). -1 for an unknown name.
int ScriptKeyCode(const std::string& name);
// A key name with optional `ctrl+` / `shift+` prefixes (`ctrl+z`, `ctrl+shift+z`): its code as
// ScriptKeyCode, the modifiers in *ctrl / *shift (either may be null). -1 when unknown.
int ScriptKeyChord(const std::string& chord, bool* ctrl, bool* shift);

// `assert` comparison: numbers numerically when both sides parse as numbers, else as text
// (== != contains). False with a reason in `why` when it does not hold.
bool CompareField(const std::string& actual, const std::string& op, const std::string& expected,
                  std::string* why);

}  // namespace lineloc::app::gui
