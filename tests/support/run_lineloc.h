#pragma once

#include <string>

namespace lineloc::testing {

struct CommandRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `<lineloc binary> args` through the shell and captures its output and exit code.
// The binary is the one CMake built (LINELOC_BINARY, defined for run_lineloc.cpp alone: a path
// of this checkout on every test file's compile line would defeat the compiler cache across
// checkouts). Arguments starting with "__xvfb__ " run it under a private Xvfb display.
CommandRun RunLineloc(const std::string& args);

// The source tree (LINELOC_SOURCE_DIR): the bundled sample is SourceDir() + "/assets/sample".
std::string SourceDir();

}  // namespace lineloc::testing
