// Commands of the design that are not built yet. Each says so and exits with status 1; the real
// command, registered from its own file, replaces the entry here (see RegisterCommand).
#include "lineloc/app/command.h"

#include <CLI/CLI.hpp>

#include <cstdio>

namespace lineloc::app {
namespace {

CommandSpec Planned(const char* name, const char* summary, int order) {
  CommandSpec spec;
  spec.name = name;
  spec.summary = std::string(summary) + " (not built yet)";
  spec.order = order;
  spec.planned = true;
  spec.setup = [name = std::string(name)](CLI::App* sub) -> std::function<int()> {
    sub->allow_extras();
    return [name] {
      std::fprintf(stderr, "lineloc %s: not built yet in this version\n", name.c_str());
      return kExitFailure;
    };
  };
  return spec;
}

const bool kRegistered = [] {
  RegisterCommand(Planned("gui", "the interactive debugger", 1));
  RegisterCommand(Planned("track", "run the tracker over a sequence", 20));
  RegisterCommand(Planned("eval", "ATE / RPE of a trajectory against ground truth", 30));
  RegisterCommand(Planned("detect", "2D line detection on an image or a sequence", 40));
  RegisterCommand(Planned("extract-lines", "3D line map from a point cloud", 50));
  RegisterCommand(Planned("pnp", "initial pose from labelled 2D-3D point pairs", 60));
  RegisterCommand(Planned("simulate", "simulated observations and VIO prior", 70));
  RegisterCommand(Planned("synth", "a rendered synthetic sequence", 80));
  RegisterCommand(Planned("render", "headless screenshots through OSMesa", 90));
  return true;
}();

}  // namespace
}  // namespace lineloc::app
