#include "lineloc/app/command.h"
#include "lineloc/app/describe.h"

#include <CLI/CLI.hpp>

#include <cstdio>

namespace lineloc::app {
namespace {

std::function<int()> SetupInfo(CLI::App* sub) {
  auto files = std::make_shared<std::vector<std::string>>();
  sub->add_option("files", *files,
                  "line maps, 2D line files, trajectories (TUM / EuRoC csv), dataset folders, "
                  "camera files or lineloc configs")
      ->required();
  return [files] {
    int code = kExitOk;
    for (const std::string& file : *files) {
      std::string text;
      const core::Status status = DescribePath(file, &text);
      if (!status.ok()) {
        code = ReportError(status.message());
        continue;
      }
      std::printf("%s: %s", file.c_str(), text.c_str());
    }
    return code;
  };
}

const bool kRegistered = RegisterCommand(
    {"info", "say what each file holds (line map, dataset, trajectory, camera, config)", 10,
     &SetupInfo});

}  // namespace
}  // namespace lineloc::app
