#include "lineloc/app/command.h"
#include "lineloc/core/config.h"

#include <CLI/CLI.hpp>

#include <cstdio>

namespace lineloc::app {
namespace {

struct ConfigArgs {
  bool dump = false;
  std::string check;
};

std::function<int()> SetupConfig(CLI::App* sub) {
  auto args = std::make_shared<ConfigArgs>();
  sub->add_flag("--dump", args->dump, "print every option with its default as YAML");
  sub->add_option("--check", args->check, "validate a config file");
  return [args] {
    core::LinelocConfig config;
    if (!args->check.empty()) {
      const core::Status status = config.Load(args->check);
      if (!status.ok()) return ReportError(status);
      std::printf("%s: valid\n", args->check.c_str());
      return kExitOk;
    }
    if (args->dump) {
      std::printf("%s", core::DumpSections(config.Sections()).c_str());
      return kExitOk;
    }
    return ReportError("lineloc config: give --dump or --check FILE");
  };
}

const bool kRegistered = RegisterCommand(
    {"config", "print the default configuration or check a config file", 15, &SetupConfig});

}  // namespace
}  // namespace lineloc::app
