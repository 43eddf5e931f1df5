// `lineloc gui`: the interactive debugger. Without --dataset it opens the bundled sample: a
// rendered room sequence (camera images, VIO prior, true edges as the map) generated on first use
// from assets/sample/synth.yaml and cached; lines are detected live (FLD).
#include "lineloc/app/command.h"
#include "lineloc/app/gui/gui_app.h"
#include "lineloc/app/synth_sequence.h"
#include "lineloc/app/track_inputs.h"
#include "lineloc/core/limits.h"

#include "assets_dir.h"
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace lineloc::app {
namespace {

struct GuiArgs {
  TrackArgs track;
  gui::GuiOptions gui;
  std::string size;
  std::string backend = "auto";
  std::string script;
  std::string session, save_session;
  std::string cloud;  // --cloud FILE
};

// `--session FILE`: its inputs replace the command line's (unless the command line names a
// sequence), its window size is used unless --size is given. A file that cannot be read is
// reported and the GUI opens on the command line's inputs, with the message in its status bar.
void ReadSessionArgs(GuiArgs* args) {
  if (args->session.empty()) return;
  gui::GuiSession session;
  const core::Status status = gui::ReadGuiSession(args->session, &session);
  if (!status.ok()) {
    std::fprintf(stderr, "lineloc: error: %s\n", status.message().c_str());
    args->gui.startup_message = status.message();
    return;
  }
  if (args->track.dataset.empty() && args->track.bag.empty()) args->track = session.inputs;
  if (args->size.empty()) {
    args->gui.width = session.width;
    args->gui.height = session.height;
  }
  if (args->save_session.empty()) args->gui.session_path = args->session;
  args->gui.session = std::move(session);
}

int RunGuiCommand(GuiArgs args) {
  ReadSessionArgs(&args);
  const bool sequence = !args.track.dataset.empty() || !args.track.bag.empty();
  if (sequence == args.track.map.empty()) {
    return ReportError(
        "lineloc gui: give --map and --dataset (or --bag), or neither for the sample");
  }
  if (!core::ParseEnum(gui::kGuiBackendNames, args.backend, &args.gui.backend)) {
    return ReportError("--backend '" + args.backend + "': expected one of " +
                       core::AllowedNames(gui::kGuiBackendNames, ", "));
  }
  if (!args.size.empty()) {
    const core::Status status =
        core::limits::ParseImageSize(args.size, 1, 8192, &args.gui.width, &args.gui.height);
    if (!status.ok()) return ReportError("--size " + status.message());
  }
  if (args.gui.width < 320 || args.gui.height < 240) {
    return ReportError("--size: at least 320x240");
  }
  if (!args.script.empty()) {
    gui::GuiScriptFile script;
    const core::Status parsed = gui::ParseGuiScript(args.script, &script);
    if (!parsed.ok()) return ReportError(parsed.message());
    args.gui.script_file = std::move(script);
  }
  if (!args.save_session.empty()) {
    args.gui.session_path = args.save_session;
    args.gui.save_session_at_end = true;
  }
  if (!args.cloud.empty()) {
    auto cloud = std::make_shared<core::PointCloud>();
    const core::Status read = core::ReadPointCloud(args.cloud, cloud.get());
    if (!read.ok()) return ReportError("--cloud " + read.message());
    std::printf("cloud %s: %zu points\n", args.cloud.c_str(), cloud->size());
    args.gui.cloud = std::move(cloud);
  }
  // The sample is rendered (seconds on first use) only once the arguments are known to be good.
  if (!sequence) {
    RenderedSample sample;
    const core::Status status =
        EnsureRenderedSample(AssetsDir() / "sample" / "synth.yaml", &sample);
    if (!status.ok()) return ReportError("the bundled sample: " + status.message());
    if (sample.generated) std::printf("rendered the bundled sample in %.1f s\n", sample.seconds);
    args.track.dataset = sample.dataset.string();
    args.track.map = sample.map.string();
    if (args.track.detector.empty() && args.track.lines_dir.empty()) args.track.detector = "fld";
    std::printf("opening the bundled sample %s\n", args.track.dataset.c_str());
  }
  args.gui.track_args = args.track;
  TrackInputs inputs;
  const core::Status status = LoadTrackInputs(args.track, &inputs);
  if (!status.ok()) return ReportError(status);
  if (args.gui.session) inputs.options = args.gui.session->opened;
  return gui::RunGui(std::move(inputs), args.gui);
}

std::function<int()> SetupGui(CLI::App* sub) {
  auto args = std::make_shared<GuiArgs>();
  AddTrackInputOptions(sub, &args->track, false);
  sub->add_option("--backend", args->backend,
                  core::AllowedNames(gui::kGuiBackendNames) +
                      " (auto: a window when there is a display, else headless)")
      ->capture_default_str();
  sub->add_option("--size", args->size, "window or screenshot size WIDTHxHEIGHT (1600x900)");
  sub->add_option("--frame", args->gui.start_frame, "frame shown first (tracked up to it)");
  sub->add_option("--frames", args->gui.frames,
                  "GUI frames to run, then quit (headless default 2; window 0 = until closed)");
  sub->add_option("--screenshot", args->gui.screenshot, "write a PNG of the whole GUI at the end");
  sub->add_option("--script", args->script,
                  "run a GUI script (docs/gui.md: step, seek, key, click, drag, set, layer, "
                  "screenshot, assert), then quit; exit 1 when an assert fails");
  sub->add_option("--pairs", args->gui.pairs_path,
                  "labelled 2D-3D pairs: loaded at start if present, autosaved after every change")
      ->capture_default_str();
  sub->add_option("--session", args->session,
                  "reopen a saved GUI session (inputs, options, frame, views, layers, layout)");
  sub->add_option("--save-session", args->save_session,
                  "the session file \"save session\" writes; also written when the GUI ends");
  sub->add_option("--moving-points", args->gui.moving_points,
                  "cloud points drawn while the map camera moves (all once it stops; 0: always "
                  "all)")
      ->capture_default_str();
  sub->add_option("--moving-lines", args->gui.moving_lines,
                  "segments of each set over 4096 drawn while the map camera moves (0: all)")
      ->capture_default_str();
  sub->add_flag("--full-redraw", args->gui.naive_redraw,
                "render both views and composite the whole GUI every frame (the naive loop, "
                "for comparisons; default: only what changed)");
  sub->add_option("--cloud", args->cloud,
                  "point cloud (.pcd / .ply, map frame) drawn in the map view; labelling can "
                  "pick its points (pick mode \"cloud point\", key C)");
  sub->add_flag("--label", args->gui.labelling,
                "start in pair-labelling mode (initial pose by PnP)");
  return [args] { return RunGuiCommand(*args); };
}

const bool kRegistered = RegisterCommand(
    {"gui", "the interactive debugger (default; the bundled sample without arguments)", 1,
     &SetupGui});

}  // namespace
}  // namespace lineloc::app
