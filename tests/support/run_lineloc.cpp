#include "run_lineloc.h"

#include <array>
#include <cstdio>
#include <sys/wait.h>

namespace lineloc::testing {

CommandRun RunLineloc(const std::string& args) {
  CommandRun run;
  const std::string command = std::string(LINELOC_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) run.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

}  // namespace lineloc::testing
