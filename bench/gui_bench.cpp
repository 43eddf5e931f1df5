// `lineloc-bench gui` (P5): frame time of the whole GUI (lineloc gui: side panel, image view,
// map view, timeline, status bar) on the EuRoC V1_01 micro frames with the V1_room map, plus a
// seeded 1M-point cloud and 10k extra lines in the map view, with the camera moving (a left drag
// in the map view every frame: the map view is rendered again) and still (no input). Against the
// naive GUI loop in the same process: every frame rebuilds and re-uploads both views' scenes and
// renders both and composites the whole GUI (GuiOptions::naive_redraw). Ours re-renders a view
// only when it changed, composites only the GUI pixels that changed (render/ui_damage.h) and
// draws a cloud's level of detail while the camera moves (GuiOptions::moving_points). Runs
// alternate ours / naive so machine load hits both.
#include "lineloc/app/gui/gui_app.h"
#include "lineloc/app/track_inputs.h"
#include "lineloc/render/gl.h"

#include "bench.h"
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <random>

namespace lineloc::bench {
namespace {

namespace gui = app::gui;
using app::TrackArgs;
using app::TrackInputs;

// Points and lines inside the map's box, seeded: a stand-in for the LiDAR cloud behind the map.
std::shared_ptr<render::Scene> Extras(const core::LineMap& map, int points, int lines) {
  const Eigen::AlignedBox3d box = map.Bounds();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto inside = [&] {
    return Eigen::Vector3d(
               box.min() +
               (box.max() - box.min()).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng))))
        .cast<float>();
  };
  auto scene = std::make_shared<render::Scene>();
  render::PointCloud cloud;
  cloud.points.reserve(points);
  for (int i = 0; i < points; ++i) cloud.points.push_back(inside());
  cloud.color = {150, 150, 160, 255};
  scene->clouds.push_back(std::move(cloud));
  render::Segments3d set;
  for (int i = 0; i < lines; ++i) {
    const Eigen::Vector3f a = inside();
    set.endpoints.push_back(a);
    set.endpoints.push_back(a + (inside() - a) * 0.05f);
  }
  set.color = {120, 200, 120, 255};
  scene->segments.push_back(std::move(set));
  return scene;
}

struct Run {
  bool naive = false, moving = false;
  std::vector<double> ms;  // per frame, after the warm-up
};

// One GUI run of `frames` timed frames: the time between the starts of two frames is one frame
// (update, draw, render, present), glFinish included.
Run TimeGui(const TrackInputs& inputs, gui::GuiOptions options, bool naive, bool moving,
            int frames) {
  constexpr int kWarmup = 8;
  Run run{naive, moving, {}};
  options.naive_redraw = naive;
  options.frames = kWarmup + frames + 1;
  Stopwatch clock;
  double last = 0.0;
  options.script = [&](const gui::GuiProbe& probe) {
    if (probe.frame > 0) render::gl.Finish();  // the last frame's GL work counts in its time
    const double now = clock.ElapsedMs();
    if (probe.frame > kWarmup) run.ms.push_back(now - last);
    last = now;
    render::ScriptedInput in;
    // The map view's middle: below the image view, right of the side panel.
    const Eigen::Vector2f centre(0.64f * options.width, 0.68f * options.height);
    in.mouse_px = centre;
    if (moving && probe.frame >= 4) {  // a left drag back and forth: the orbit turns every frame
      in.mouse_down[0] = true;
      in.mouse_px.x() += static_cast<float>(((probe.frame * 6) % 200) - 100);
    }
    return in;
  };
  gui::RunGui(inputs, options);
  return run;
}

int RunGuiBench(int argc, char** argv) {
  CLI::App app{"P5: GUI frame time, moving and still, vs the naive redraw-everything loop",
               "lineloc-bench gui"};
  const char* env = std::getenv("LINELOC_DATA");
  std::string data = env ? env : "", backend = "osmesa", json_path, camera = "both";
  int points = 1000000, lines = 10000, frames = 30, rounds = 2;
  size_t moving_points = gui::GuiOptions().moving_points;
  app.add_option("--data", data, "the data folder (LINELOC_DATA): euroc_v101_micro, euroc/V1_room");
  app.add_option("--backend", backend, "osmesa (headless) or glfw (a window, e.g. under Xvfb)");
  app.add_option("--points", points, "points of the extra cloud");
  app.add_option("--lines", lines, "extra lines");
  app.add_option("--frames", frames, "timed frames per run");
  app.add_option("--rounds", rounds, "rounds of (ours, naive) x (moving, still)");
  app.add_option("--moving-points", moving_points,
                 "ours: cloud points drawn while the camera moves (0: all)");
  app.add_option("--camera", camera, "moving, still or both (default): which runs to time")
      ->check(CLI::IsMember({"moving", "still", "both"}));
  app.add_option("--json", json_path, "write the named fields here");
  CLI11_PARSE(app, argc, argv);
  if (data.empty())
    return std::fprintf(stderr, "lineloc-bench gui: give --data or LINELOC_DATA\n"), 2;
  TrackArgs args;
  args.dataset = data + "/euroc_v101_micro";
  args.map = data + "/euroc/V1_room/line_3d.txt";
  args.detector = "fld";
  TrackInputs inputs;
  const core::Status status = LoadTrackInputs(args, &inputs);
  if (!status.ok())
    return std::fprintf(stderr, "lineloc-bench gui: %s\n", status.message().c_str()), 2;
  gui::GuiOptions options;
  if (!core::ParseEnum(gui::kGuiBackendNames, backend, &options.backend)) {
    return std::fprintf(stderr, "lineloc-bench gui: --backend osmesa or glfw\n"), 2;
  }
  options.map_extras = Extras(inputs.map, points, lines);
  options.moving_points = moving_points;
  std::vector<Run> runs;
  for (int r = 0; r < rounds; ++r) {
    for (const bool moving : {true, false}) {
      if (camera != "both" && moving != (camera == "moving")) continue;
      for (const bool naive : {false, true}) {
        Run run = TimeGui(inputs, options, naive, moving, frames);
        if (r == 0) {
          runs.push_back(std::move(run));
        } else {
          for (Run& kept : runs) {
            if (kept.naive == naive && kept.moving == moving)
              kept.ms.insert(kept.ms.end(), run.ms.begin(), run.ms.end());
          }
        }
      }
    }
  }
  nlohmann::json json = {{"width", options.width},         {"height", options.height},
                         {"map_lines", inputs.map.size()}, {"points", points},
                         {"extra_lines", lines},           {"backend", backend},
                         {"moving_points", moving_points}};
  std::printf("%-6s %-7s %8s %8s %7s\n", "loop", "camera", "p50 ms", "p99 ms", "frames");
  for (const Run& run : runs) {
    const std::string key =
        std::string(run.naive ? "naive" : "ours") + (run.moving ? "_moving" : "_still");
    json[key + "_ms_p50"] = Percentile(run.ms, 50);
    json[key + "_ms_p99"] = Percentile(run.ms, 99);
    json[key + "_frames"] = run.ms.size();
    std::printf("%-6s %-7s %8.1f %8.1f %7zu\n", run.naive ? "naive" : "ours",
                run.moving ? "moving" : "still", Percentile(run.ms, 50), Percentile(run.ms, 99),
                run.ms.size());
  }
  if (!json_path.empty() && !WriteJson(json_path, json)) return 1;
  return 0;
}

const bool kRegistered = RegisterBench(
    {"gui", "P5: GUI frame time (V1 map + 1M points + 10k lines), moving and still, vs naive",
     &RunGuiBench});

}  // namespace
}  // namespace lineloc::bench
