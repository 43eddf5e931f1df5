#pragma once

#include "lineloc/core/status.h"

#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace lineloc::app {

// Exit codes of every lineloc command.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;   // the command ran but its result is a failure (e.g. a gate)
constexpr int kExitBadInput = 2;  // bad files, options or data: a message names what and where
constexpr int kExitIoError = 3;   // a write failed (disk full, permissions); the old file is kept

// A subcommand: `setup` declares its options on `sub` and returns the function that runs it
// after parsing. Commands register themselves from their own source file:
//
//   const bool kRegistered = RegisterCommand({"info", "Describe files", 10, &SetupInfo});
struct CommandSpec {
  std::string name;
  std::string summary;
  int order = 100;  // position in --help
  std::function<std::function<int()>(CLI::App* sub)> setup;
};

bool RegisterCommand(CommandSpec spec);
const std::vector<CommandSpec>& RegisteredCommands();

// Runs the lineloc command line; returns the process exit code.
int RunCommandLine(int argc, char** argv);

// "lineloc: error: message" on stderr; returns kExitBadInput.
int ReportError(const std::string& message);
// The same for a Status: kExitIoError for Status::IoError, kExitBadInput otherwise.
int ReportError(const core::Status& status);

}  // namespace lineloc::app
