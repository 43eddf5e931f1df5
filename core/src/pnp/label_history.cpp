#include "lineloc/core/pnp/label_history.h"

#include "lineloc/core/io.h"

#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

namespace lineloc::core {
namespace {

nlohmann::json StateJson(const PointPairSet& state) {
  return nlohmann::json::parse(PointPairsToJson(state));
}

}  // namespace

LabelHistory::LabelHistory(std::filesystem::path journal_path)
    : journal_path_(std::move(journal_path)), states_(1), whats_(1) {}

Status LabelHistory::Open(const PointPairSet& initial, int* replayed) {
  states_.assign(1, initial);
  whats_.assign(1, "");
  cursor_ = 0;
  if (replayed) *replayed = 0;
  std::error_code ec;
  if (journal_path_.empty()) return Status::Ok();
  if (std::filesystem::exists(journal_path_, ec)) {
    std::string text;
    LINELOC_RETURN_IF_ERROR(ReadFileToString(journal_path_, &text));
    int steps = 0;
    LINELOC_RETURN_IF_ERROR(Replay(text, &steps));
    if (replayed) *replayed = steps;
  }
  // A new journal is written with the first edit (Edit): opening writes nothing.
  return Status::Ok();
}

Status LabelHistory::Replay(const std::string& text, int* replayed) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    const bool last = in.peek() == std::char_traits<char>::eof();
    if (j.is_discarded() || !j.is_object() || !j.contains("op")) {
      if (last) break;  // torn by a kill mid-write: the step never took effect
      return Status::ParseError(journal_path_, number, "expected a JSON journal record");
    }
    const std::string op = j.value("op", "");
    if (op == "base" || op == "edit") {
      PointPairSet state;
      if (!j.contains("state")) {
        return Status::ParseError(journal_path_, number, "expected a \"state\"");
      }
      LINELOC_RETURN_IF_ERROR(PointPairsFromJson(j["state"].dump(), journal_path_, &state)
                                  .WithContext("journal line " + std::to_string(number)));
      if (op == "base") {
        states_.assign(1, state);
        whats_.assign(1, "");
        cursor_ = 0;
        continue;
      }
      states_.resize(cursor_ + 1);
      whats_.resize(cursor_ + 1);
      states_.push_back(state);
      whats_.push_back(j.value("what", ""));
      ++cursor_;
    } else if (op == "undo") {
      if (CanUndo()) --cursor_;
    } else if (op == "redo") {
      if (CanRedo()) ++cursor_;
    } else {
      return Status::ParseError(journal_path_, number, "unknown journal op '" + op + "'");
    }
    ++*replayed;
  }
  return Status::Ok();
}

Status LabelHistory::Edit(const PointPairSet& state, const std::string& what) {
  std::error_code ec;
  if (!journal_path_.empty() && !std::filesystem::exists(journal_path_, ec)) {
    // The first edit of a new journal: its base first (what Open started from).
    const nlohmann::json base = {{"op", "base"}, {"state", StateJson(states_.front())}};
    LINELOC_RETURN_IF_ERROR(Append(base.dump()));
  }
  nlohmann::json record = {{"op", "edit"}, {"what", what}, {"state", StateJson(state)}};
  LINELOC_RETURN_IF_ERROR(Append(record.dump()));
  states_.resize(cursor_ + 1);
  whats_.resize(cursor_ + 1);
  states_.push_back(state);
  whats_.push_back(what);
  ++cursor_;
  return Status::Ok();
}

Status LabelHistory::Undo() {
  if (!CanUndo()) return Status::Ok();
  LINELOC_RETURN_IF_ERROR(Append(R"({"op": "undo"})"));
  --cursor_;
  return Status::Ok();
}

Status LabelHistory::Redo() {
  if (!CanRedo()) return Status::Ok();
  LINELOC_RETURN_IF_ERROR(Append(R"({"op": "redo"})"));
  ++cursor_;
  return Status::Ok();
}

// One write(2) of the whole line to an O_APPEND descriptor, then fsync: the record is either
// entirely in the file or (torn by a crash mid-write) an unparseable last line.
Status LabelHistory::Append(const std::string& line) {
  if (journal_path_.empty()) return Status::Ok();
  const std::string record = line + "\n";
  const int fd = ::open(journal_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    return Status::Unavailable(journal_path_.string() +
                               ": cannot open the labelling journal: " + std::strerror(errno));
  }
  const ssize_t written = ::write(fd, record.data(), record.size());
  const int saved_errno = errno;
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (written != static_cast<ssize_t>(record.size()) || !synced) {
    return Status::Unavailable(journal_path_.string() + ": cannot write the labelling journal: " +
                               std::strerror(saved_errno));
  }
  return Status::Ok();
}

}  // namespace lineloc::core
