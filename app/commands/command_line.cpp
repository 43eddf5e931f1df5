#include "lineloc/app/command.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <map>

namespace lineloc::app {
namespace {

std::vector<CommandSpec>& Registry() {
  static std::vector<CommandSpec> registry;
  return registry;
}

}  // namespace

bool RegisterCommand(CommandSpec spec) {
  std::vector<CommandSpec>& registry = Registry();
  auto it = std::find_if(registry.begin(), registry.end(),
                         [&](const CommandSpec& c) { return c.name == spec.name; });
  if (it != registry.end()) {
    std::fprintf(stderr, "lineloc: command '%s' registered twice\n", spec.name.c_str());
    std::abort();
  }
  registry.push_back(std::move(spec));
  return true;
}

const std::vector<CommandSpec>& RegisteredCommands() { return Registry(); }

int ReportError(const std::string& message) {
  std::fprintf(stderr, "lineloc: error: %s\n", message.c_str());
  return kExitBadInput;
}

int ReportError(const core::Status& status) {
  ReportError(status.message());
  return status.code() == core::Status::Code::kIoError ? kExitIoError : kExitBadInput;
}

int RunCommandLine(int argc, char** argv) {
  CLI::App app{
      "lineloc: monocular camera localisation in prior LiDAR line maps, and a visual debugger "
      "for it.",
      "lineloc"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", "lineloc 0.1.0");
  std::vector<CommandSpec> commands = RegisteredCommands();
  std::sort(commands.begin(), commands.end(),
            [](const CommandSpec& a, const CommandSpec& b) { return a.order < b.order; });
  std::map<CLI::App*, std::function<int()>> runners;
  for (const CommandSpec& spec : commands) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.summary);
    runners[sub] = spec.setup(sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  for (auto& [sub, run] : runners) {
    if (sub->parsed()) return run();
  }
  // No subcommand: the default is the GUI when it exists, help otherwise.
  for (auto& [sub, run] : runners) {
    if (sub->get_name() == "gui") return run();
  }
  std::printf("%s", app.help().c_str());
  return kExitOk;
}

}  // namespace lineloc::app
