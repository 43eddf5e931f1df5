#include "run_lineloc.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>

namespace lineloc::testing {

CommandRun RunLineloc(const std::string& args) {
  CommandRun run;
  // "__xvfb__ ARGS" runs the binary under a private Xvfb display (xvfb-run -a).
  const std::string kXvfb = "__xvfb__ ";
  const bool xvfb = args.rfind(kXvfb, 0) == 0;
  const std::string command = (xvfb ? "xvfb-run -a -n 120 -s '-screen 0 1280x800x24' " : "") +
                              std::string(LINELOC_BINARY) + " " +
                              (xvfb ? args.substr(kXvfb.size()) : args) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::string SourceDir() { return LINELOC_SOURCE_DIR; }

}  // namespace lineloc::testing
