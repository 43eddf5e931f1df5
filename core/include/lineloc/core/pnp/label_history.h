#pragma once

#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/status.h"

#include <filesystem>
#include <string>
#include <vector>

namespace lineloc::core {

// The whole history of a labelling session: every state of the pair set, an undo cursor, and an
// append-only journal (one JSON object per line) written and flushed to disk before a step takes
// effect, so a session killed at any moment (kill -9) is replayed to its last step on reopening.
//
// Journal lines: {"op": "base", "state": S} first, then {"op": "edit", "what": text, "state": S},
// {"op": "undo"} and {"op": "redo"}, S being the pairs JSON (PointPairsToJson). A torn last line
// (a kill mid-write) is ignored.
class LabelHistory {
 public:
  // An empty journal path keeps the history in memory only.
  explicit LabelHistory(std::filesystem::path journal_path = {});

  // Replays the journal when it exists (`*replayed` = steps after the base); else starts one
  // whose base is `initial`, written with the first Edit (opening alone writes no file).
  [[nodiscard]] Status Open(const PointPairSet& initial, int* replayed = nullptr);

  // A new state after an edit described by `what`; drops the redo steps.
  [[nodiscard]] Status Edit(const PointPairSet& state, const std::string& what);
  [[nodiscard]] Status Undo();  // no-op when nothing to undo
  [[nodiscard]] Status Redo();

  bool CanUndo() const { return cursor_ > 0; }
  bool CanRedo() const { return cursor_ + 1 < static_cast<int>(states_.size()); }
  const PointPairSet& current() const { return states_[cursor_]; }
  // What the step to be undone / redone did ("" when none).
  std::string UndoWhat() const { return CanUndo() ? whats_[cursor_] : ""; }
  std::string RedoWhat() const { return CanRedo() ? whats_[cursor_ + 1] : ""; }
  int steps() const { return static_cast<int>(states_.size()) - 1; }
  const std::filesystem::path& journal_path() const { return journal_path_; }

 private:
  [[nodiscard]] Status Append(const std::string& line);
  [[nodiscard]] Status Replay(const std::string& text, int* replayed);

  std::filesystem::path journal_path_;
  std::vector<PointPairSet> states_;
  std::vector<std::string> whats_;
  int cursor_ = 0;
};

}  // namespace lineloc::core
