// protocol C of bench/README.md, GUI part: pairs labelled by simulated clicks on a synthetic frame
// (the sample sequence, started from a wrong pose) are autosaved and give back the true pose;
// the same with a cloud point among them (`--cloud`, pick mode "cloud point").
#include "lineloc/app/gui/debug_session.h"
#include "lineloc/app/gui/gui_app.h"
#include "lineloc/app/gui/labelling_ui.h"
#include "lineloc/app/gui/pair_labeller.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/sensor_yaml.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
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

// The sample sequence and map, started 25 cm and 4 degrees off (the overlay is visibly wrong).
bool LoadSampleFromAWrongStart(TrackArgs* args, TrackInputs* inputs,
                               core::Rigid3d* true_cam_from_map) {
  args->dataset = lineloc::testing::SourceDir() + "/assets/sample/sequence";
  args->map = lineloc::testing::SourceDir() + "/assets/sample/room_lines.txt";
  if (!LoadTrackInputs(*args, inputs).ok()) return false;
  const core::Rigid3d true_map_from_body = inputs->initial_map_from_body;
  *true_cam_from_map = (true_map_from_body * inputs->dataset.body_from_cam()).Inverse();
  inputs->initial_map_from_body =
      true_map_from_body * core::Rigid3d(core::QuaternionFromAxisAngle({0.0, 0.07, 0.0}),
                                         Eigen::Vector3d(0.15, -0.2, 0.05));
  return true;
}

// Headless at 1400x900, labelling on, pairs in dir/pairs.json.
GuiOptions LabellingOptions(const std::filesystem::path& dir) {
  GuiOptions options;
  options.backend = GuiBackend::kOsmesa;
  options.width = 1400;
  options.height = 900;
  options.labelling = true;
  options.pairs_path = (dir / "pairs.json").string();
  return options;
}

TEST(GuiLabelling, SimulatedClicksRecoverTheTruePose) {
  const auto dir = lineloc::testing::TempDir("gui_labelling");
  TrackArgs args;
  TrackInputs inputs;
  core::Rigid3d true_cam_from_map;
  ASSERT_TRUE(LoadSampleFromAWrongStart(&args, &inputs, &true_cam_from_map));
  GuiOptions options = LabellingOptions(dir);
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

// Issue 13, item 1: a cloud point as a pair's 3D side. `lineloc gui --cloud` draws the cloud in
// the map view; pick mode "cloud point" (key C) takes the cloud point under the cursor from the ID
// buffer (hover highlights and reads it out), then a click in the image completes the pair, saved
// with "source": "cloud". Scripted headless (OSMesa) on the sample's box room, with a cloud
// scanned off its walls, floor and ceiling (points on no map line), from a wrong start.

// A grid of `spacing_m` on the six faces of the map's bounding box (the sample is a box room):
// what a scan of its walls, floor and ceiling holds, mostly off the map's lines.
core::PointCloud BoxRoomCloud(const core::LineMap& map, double spacing_m) {
  const Eigen::AlignedBox3d box = map.Bounds();
  core::PointCloud cloud;
  const Eigen::Vector3d lo = box.min(), size = box.sizes();
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (const double side : {lo[axis], lo[axis] + size[axis]}) {
      for (double a = spacing_m / 2; a < size[u]; a += spacing_m) {
        for (double b = spacing_m / 2; b < size[v]; b += spacing_m) {
          Eigen::Vector3d p;
          p[axis] = side;
          p[u] = lo[u] + a;
          p[v] = lo[v] + b;
          cloud.points.push_back(p.cast<float>());
        }
      }
    }
  }
  return cloud;
}

struct Step {
  enum Kind { kKey, kHover, kMapClick, kImageClick } kind = kKey;
  int key = 0;
  Eigen::Vector3d map_point = Eigen::Vector3d::Zero();
  Eigen::Vector2d image_px = Eigen::Vector2d::Zero();  // undistorted
};

Step KeyStep(int key) {
  return {Step::kKey, key, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero()};
}
Step MapStep(Step::Kind kind, const Eigen::Vector3d& p) {
  return {kind, 0, p, Eigen::Vector2d::Zero()};
}
Step ImageStep(const Eigen::Vector2d& px) {
  return {Step::kImageClick, 0, Eigen::Vector3d::Zero(), px};
}

render::ScriptedInput Input(const Step& step, int phase, const GuiProbe& probe) {
  render::ScriptedInput input;
  if (step.kind == Step::kKey) {
    if (phase == 1) input.keys_down = {step.key};
    return input;
  }
  const auto screen = step.kind == Step::kImageClick ? probe.screen_from_image(step.image_px)
                                                     : probe.screen_from_map(step.map_point);
  if (screen) input.mouse_px = *screen;
  // A hover comes from 15 px to the right: ImGui sees the pointer move (no delta after a jump
  // from nowhere).
  if (screen && step.kind == Step::kHover && phase == 0) input.mouse_px.x() += 15.0f;
  input.mouse_down[0] = phase == 1 && step.kind != Step::kHover;
  return input;
}

// The cloud point a user would click: its true pixel well inside the image and not near a
// detected feature (snapping would move the click), 6 px apart on screen from every other cloud
// point in the map view (the ID buffer gives the nearest one), at least 0.5 m from every map line.
int PlanCloudPoint(const GuiProbe& probe, const core::PointCloud& cloud,
                   const core::Rigid3d& truth) {
  const DebugSession& s = *probe.session;
  const core::Camera& camera = s.inputs().dataset.camera();
  std::vector<std::optional<Eigen::Vector2f>> screen;
  for (const Eigen::Vector3f& p : cloud.points)
    screen.push_back(probe.screen_from_map(p.cast<double>()));
  int counts[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.points[i].cast<double>(), c = truth * p;
    if (!screen[i] || c.z() < 0.5) continue;
    const Eigen::Vector2d px = camera.UndistortedPixelFromCam(c);
    if (!camera.InImage(px, -60)) continue;
    ++counts[0];
    if (SnapToDetectedLines(px, s.Input(0)->lines, 8.0).kind != SnapKind::kNone) continue;
    ++counts[1];
    double nearest_line = 1e9;
    for (const core::Segment3d& l : s.inputs().map.segments) {
      nearest_line = std::min(nearest_line, l.DistanceToSegment(p));
    }
    if (nearest_line < 0.5) continue;
    ++counts[2];
    bool apart = true;
    for (size_t j = 0; j < cloud.size() && apart; ++j) {
      apart = j == i || !screen[j] || (*screen[j] - *screen[i]).norm() > 6.0f;
    }
    if (apart) return static_cast<int>(i);
  }
  std::printf("PlanCloudPoint: %d in the image, %d not snapped, %d off the lines, none apart\n",
              counts[0], counts[1], counts[2]);
  return -1;
}

TEST(GuiLabellingCloud, PicksACloudPointInTheMapViewAndSolvesWithIt) {
  const auto dir = lineloc::testing::TempDir("gui_labelling_cloud");
  TrackArgs args;
  TrackInputs inputs;
  core::Rigid3d truth;
  ASSERT_TRUE(LoadSampleFromAWrongStart(&args, &inputs, &truth));
  // Through the file reader `--cloud` uses.
  ASSERT_TRUE(core::WritePointCloud(dir / "room.ply", BoxRoomCloud(inputs.map, 0.3)).ok());
  auto cloud = std::make_shared<core::PointCloud>();
  ASSERT_TRUE(core::ReadPointCloud(dir / "room.ply", cloud.get()).ok());
  const core::LineMap map = inputs.map;
  const core::Camera camera = inputs.dataset.camera();
  GuiOptions options = LabellingOptions(dir);
  options.cloud = cloud;
  if (const char* shot = std::getenv("LINELOC_CLOUD_SCREENSHOT")) options.screenshot = shot;
  std::vector<Step> steps;
  int target = -1, hovered = -1, pending = -1;
  std::string hover_text;
  constexpr int kSteps = 18, kFrames = 3;
  // Zoom the map view in first (the wheel over the room's centre): the grid's points lie apart.
  constexpr int kZoom = 8;
  const Eigen::Vector3d centre = map.Bounds().center();
  options.frames = 3 + kZoom + kFrames * kSteps;
  options.script = [&](const GuiProbe& probe) {
    if (probe.frame < 2) return render::ScriptedInput();
    if (probe.frame < 2 + kZoom) {
      render::ScriptedInput input;
      if (const auto screen = probe.screen_from_map(centre)) input.mouse_px = *screen;
      input.wheel = probe.frame % 2 == 0 ? 1.0f : 0.0f;
      return input;
    }
    const int start = 2 + kZoom;
    if (probe.frame == start) {
      target = PlanCloudPoint(probe, *cloud, truth);
      if (target < 0) return render::ScriptedInput();
      const Eigen::Vector3d p = cloud->points[target].cast<double>();
      steps = {KeyStep('C'), MapStep(Step::kHover, p), MapStep(Step::kMapClick, p),
               ImageStep(camera.UndistortedPixelFromCam(truth * p)), KeyStep('E')};
      const std::vector<Click> clicks = PlanClicks(*probe.session, truth);
      for (size_t k = 0; k < std::min<size_t>(clicks.size(), 5); ++k) {
        steps.push_back(ImageStep(clicks[k].from_px));  // picks the map line end shown there
        steps.push_back(ImageStep(clicks[k].to_px));
      }
      steps.push_back(KeyStep('S'));
    }
    const int i = (probe.frame - start) / kFrames, phase = (probe.frame - start) % kFrames;
    if (i == 2 && phase == 0) hovered = probe.labelling->hover_cloud_index();
    if (i == 2 && phase == 0) hover_text = probe.labelling->hover_text();
    if (i == 3 && phase == 0 && probe.labelling->labeller().pending()) {
      pending = probe.labelling->labeller().pending()->cloud_index;
    }
    if (i >= static_cast<int>(steps.size())) return render::ScriptedInput();
    return Input(steps[i], phase, probe);
  };
  ASSERT_EQ(RunGui(std::move(inputs), options), 0);
  ASSERT_GE(target, 0) << "no cloud point to click";
  ASSERT_LE(steps.size(), static_cast<size_t>(kSteps));
  EXPECT_EQ(hovered, target) << "hovering did not highlight the cloud point";
  EXPECT_NE(hover_text.find("cloud point " + std::to_string(target) + " ("), std::string::npos)
      << hover_text;
  EXPECT_EQ(pending, target) << "the click did not pick the cloud point";
  core::PointPairSet pairs;
  const core::Status read = core::ReadPointPairs(dir / "pairs.json", &pairs);
  ASSERT_TRUE(read.ok()) << read.message();
  ASSERT_EQ(pairs.pairs.size(), 6u);
  EXPECT_EQ(pairs.pairs[0].source, core::PairSource::kCloud);
  EXPECT_EQ(pairs.pairs[0].map_line_id, -1);
  EXPECT_LT((pairs.pairs[0].point_in_map - cloud->points[target].cast<double>()).norm(), 1e-6);
  for (size_t i = 1; i < pairs.pairs.size(); ++i) {
    EXPECT_EQ(pairs.pairs[i].source, core::PairSource::kMapLine);
  }
  // The map check takes it (it is on no line: the check for map points would refuse it).
  const core::Status on_map =
      core::CheckPairsAgainstMap(pairs, map, dir / "pairs.json", core::PnpOptions());
  EXPECT_TRUE(on_map.ok()) << on_map.message();
  // Reopened (what the next `lineloc gui --pairs` does): the cloud pair is kept, no note.
  PairLabeller reopened(map, camera, dir / "pairs.json", args.map);
  std::string note;
  ASSERT_TRUE(reopened.Load(&note).ok());
  EXPECT_EQ(reopened.pairs().pairs.size(), 6u) << note;
  EXPECT_EQ(reopened.pairs().pairs[0].source, core::PairSource::kCloud);
  core::Rigid3d cam_from_map;
  core::PnpSummary summary;
  const core::Status solved =
      core::SolvePnp(pairs, camera, core::PnpOptions(), &cam_from_map, &summary);
  ASSERT_TRUE(solved.ok()) << solved.message();
  EXPECT_LT(core::TranslationDistance(cam_from_map.Inverse(), truth.Inverse()), 0.03)
      << summary.BriefReport();
  EXPECT_LT(core::RotationDistanceDeg(cam_from_map, truth), 0.5) << summary.BriefReport();
  EXPECT_LT(summary.errors_px[0], 1.5) << summary.BriefReport();
}

}  // namespace
}  // namespace lineloc::app::gui
