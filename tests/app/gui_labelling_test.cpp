// protocol C of bench/README.md, GUI part: pairs labelled by simulated clicks on a synthetic frame
// (the sample sequence, started from a wrong pose) are autosaved and give back the true pose.
#include "lineloc/app/gui/debug_session.h"
#include "lineloc/app/gui/gui_app.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/sensor_yaml.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <vector>

namespace lineloc::app::gui {
namespace {

struct Click {
  Eigen::Vector2d from_px;  // where the map point shows at the tracked (wrong) pose
  Eigen::Vector2d to_px;    // where it truly is
};

// Corners of the sample room that frame 0 sees, at both poses, well inside the image.
std::vector<Click> PlanClicks(const DebugSession& session, const core::Rigid3d& true_cam_from_map) {
  const core::Camera& camera = session.inputs().dataset.camera();
  const core::FrameResult* result = session.Result(0);
  std::vector<Click> clicks;
  std::vector<Eigen::Vector3d> used;
  for (const core::VisibleLine& v : result->trace.visible_lines) {
    if (v.state != core::VisibleLine::kKept) continue;
    const core::Segment3d& s = session.inputs().map.segments[v.map_id];
    for (const Eigen::Vector3d& p : {s.p1, s.p2}) {
      bool seen = false;
      for (const auto& u : used) seen |= (u - p).norm() < 0.3;
      const Eigen::Vector3d a = result->cam_from_map * p, b = true_cam_from_map * p;
      if (seen || a.z() < 0.3 || b.z() < 0.3) continue;
      const Eigen::Vector2d pa = camera.UndistortedPixelFromCam(a),
                            pb = camera.UndistortedPixelFromCam(b);
      if (!camera.InImage(pa, -30) || !camera.InImage(pb, -30)) continue;
      clicks.push_back({pa, pb});
      used.push_back(p);
    }
  }
  return clicks;
}

TEST(GuiLabelling, SimulatedClicksRecoverTheTruePose) {
  const auto dir = lineloc::testing::TempDir("gui_labelling");
  TrackArgs args;
  args.dataset = lineloc::testing::SourceDir() + "/assets/sample/sequence";
  args.map = lineloc::testing::SourceDir() + "/assets/sample/room_lines.txt";
  TrackInputs inputs;
  ASSERT_TRUE(LoadTrackInputs(args, &inputs).ok());
  const core::Rigid3d true_map_from_body = inputs.initial_map_from_body;
  const core::Rigid3d true_cam_from_map =
      (true_map_from_body * inputs.dataset.body_from_cam()).Inverse();
  // Start 25 cm and 4 degrees off, so the overlay is visibly wrong.
  inputs.initial_map_from_body =
      true_map_from_body * core::Rigid3d(core::QuaternionFromAxisAngle({0.0, 0.07, 0.0}),
                                         Eigen::Vector3d(0.15, -0.2, 0.05));
  GuiOptions options;
  options.backend = GuiBackend::kOsmesa;
  options.width = 1400;
  options.height = 900;
  options.labelling = true;
  options.pairs_path = (dir / "pairs.json").string();
  std::vector<Click> clicks;
  options.frames = 3 + 4 * 8;
  options.script = [&](const GuiProbe& probe) {
    render::ScriptedInput input;
    if (probe.frame < 2) return input;  // layout and first frame
    if (clicks.empty()) clicks = PlanClicks(*probe.session, true_cam_from_map);
    const int step = probe.frame - 2, pair = step / 4, phase = step % 4;
    if (pair >= static_cast<int>(std::min<size_t>(clicks.size(), 8))) return input;
    const Eigen::Vector2d& target = phase < 2 ? clicks[pair].from_px : clicks[pair].to_px;
    if (const auto screen = probe.screen_from_image(target)) input.mouse_px = *screen;
    input.mouse_down[0] = phase == 0 || phase == 2;
    return input;
  };
  ASSERT_EQ(RunGui(std::move(inputs), options), 0);
  ASSERT_GE(clicks.size(), 6u) << "the sample frame shows too few corners";
  core::PointPairSet pairs;
  const core::Status read = core::ReadPointPairs(dir / "pairs.json", &pairs);
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_GE(pairs.pairs.size(), 6u) << "every completed pair is autosaved";
  core::CameraCalibration calibration;
  ASSERT_TRUE(core::ReadCameraCalibration(args.dataset + "/camera.yaml", &calibration).ok());
  core::Rigid3d cam_from_map;
  core::PnpSummary summary;
  const core::Status solved =
      core::SolvePnp(pairs, calibration.camera, core::PnpOptions(), &cam_from_map, &summary);
  ASSERT_TRUE(solved.ok()) << solved.message();
  EXPECT_LT(core::TranslationDistance(cam_from_map.Inverse(), true_cam_from_map.Inverse()), 0.03)
      << summary.BriefReport();
  EXPECT_LT(core::RotationDistanceDeg(cam_from_map, true_cam_from_map), 0.5)
      << summary.BriefReport();
  EXPECT_LT(summary.rms_px_refined, 1.5);
}

}  // namespace
}  // namespace lineloc::app::gui
