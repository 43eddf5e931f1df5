#include "lineloc/app/command.h"
#include "lineloc/app/describe.h"
#include "lineloc/core/config.h"

#include <CLI/CLI.hpp>

#include <cstdio>

namespace lineloc::app {
namespace {

std::function<int()> SetupInfo(CLI::App* sub) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto config_path = std::make_shared<std::string>();
  sub->add_option("files", *files,
                  "line maps, 2D line files, trajectories (TUM / EuRoC csv), dataset folders, "
                  "camera files or lineloc configs")
      ->required();
  sub->add_option("--config", *config_path,
                  "lineloc config file (section `dataset`, for dataset folders)");
  return [files, config_path] {
    core::LinelocConfig config;
    if (!config_path->empty()) {
      const core::Status status = config.Load(*config_path);
      if (!status.ok()) return ReportError(status.message());
    }
    int code = kExitOk;
    for (const std::string& file : *files) {
      std::string text;
      const core::Status status = DescribePath(file, &text, config.dataset);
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
