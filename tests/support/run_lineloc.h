#pragma once

#include <string>

namespace lineloc::testing {

struct CommandRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `<lineloc binary> args` through the shell and captures its output and exit code.
// The binary is the one CMake built (LINELOC_BINARY, defined for tests/app). Arguments
// starting with "__xvfb__ " run it under a private Xvfb display (xvfb-run -a).
CommandRun RunLineloc(const std::string& args);

}  // namespace lineloc::testing
