#include "lineloc/app/command.h"
#include "lineloc/app/describe.h"
#include "lineloc/core/config.h"
#include "lineloc/core/io.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>

namespace lineloc::app {
namespace {

struct InfoArgs {
  std::vector<std::string> files;
  std::string json_path;
  std::string config_path;  // section dataset, for dataset folders
};

// --json: {"files": [{"path": ..., "kind": ..., ...} or {"path": ..., "error": ...}]}.
int RunInfo(const InfoArgs& args) {
  core::LinelocConfig config;
  if (!args.config_path.empty()) {
    const core::Status status = config.Load(args.config_path);
    if (!status.ok()) return ReportError(status);
  }
  int code = kExitOk;
  nlohmann::ordered_json report = {{"files", nlohmann::ordered_json::array()}};
  for (const std::string& file : args.files) {
    std::string text;
    nlohmann::ordered_json fields;
    const core::Status status = DescribePath(file, &text, &fields, config.dataset);
    nlohmann::ordered_json entry = {{"path", file}};
    if (!status.ok()) {
      code = ReportError(status);
      entry["error"] = status.message();
    } else {
      std::printf("%s: %s", file.c_str(), text.c_str());
      entry.update(fields);
    }
    report["files"].push_back(std::move(entry));
  }
  if (!args.json_path.empty()) {
    const core::Status status = core::WriteFileAtomic(args.json_path, report.dump(2) + "\n");
    if (!status.ok()) return ReportError(status);
  }
  return code;
}

std::function<int()> SetupInfo(CLI::App* sub) {
  auto args = std::make_shared<InfoArgs>();
  sub->add_option("files", args->files,
                  "line maps, 2D line files, trajectories (TUM / EuRoC csv / KITTI), dataset "
                  "folders, camera files or lineloc configs")
      ->required();
  sub->add_option("--json", args->json_path,
                  "also write the facts as JSON here (fields: docs/json.md)");
  sub->add_option("--config", args->config_path,
                  "lineloc config file (section `dataset`, for dataset folders)");
  return [args] { return RunInfo(*args); };
}

const bool kRegistered = RegisterCommand(
    {"info", "say what each file holds (line map, dataset, trajectory, camera, config)", 10,
     &SetupInfo});

}  // namespace
}  // namespace lineloc::app
