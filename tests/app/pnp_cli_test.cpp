// `lineloc pnp --json` on the authors' corridor pairs (BENCHMARKS.md C), line pairs in a pairs
// file, and `--polish` against the lines detected on a real EuRoC frame (--image).
#include "lineloc/app/track_inputs.h"
#include "lineloc/core/io.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/projection.h"
#include "lineloc/core/sensor_yaml.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace lineloc::app {
namespace {

using lineloc::testing::CommandRun;
using lineloc::testing::DataDir;
using lineloc::testing::RunLineloc;

TEST(CliPnpJson, CorridorPoseWithinFiveCentimetres) {
  LINELOC_REQUIRE_DATA();
  const auto dir = lineloc::testing::TempDir("pnp_cli_json");
  const std::string json = (dir / "pnp.json").string();
  const CommandRun run = RunLineloc(
      "pnp --pairs " + (DataDir() / "corridors/init_pnp_correspondences.txt").string() +
      " --camera " + (DataDir() / "corridors/realsense.yaml").string() + " --json " + json);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::string text;
  ASSERT_TRUE(core::ReadFileToString(json, &text).ok());
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_LE(j["rms_px"].get<double>(), 3.0) << text;
  ASSERT_EQ(j["per_pair_px"].size(), 6u);
  ASSERT_EQ(j["inliers"].size(), 6u);
  for (const auto& inlier : j["inliers"]) EXPECT_TRUE(inlier.get<bool>());
  const Eigen::Vector3d c(j["camera_center_in_map"][0].get<double>(),
                          j["camera_center_in_map"][1].get<double>(),
                          j["camera_center_in_map"][2].get<double>());
  EXPECT_LT((c - Eigen::Vector3d(-2.29, 1.55, 249.65)).norm(), 0.05) << text;
  EXPECT_EQ(j["cam_from_map"]["rotation_xyzw"].size(), 4u);
  EXPECT_EQ(j["cam_from_map"]["matrix"].size(), 4u);
  EXPECT_EQ(j["degeneracy"].get<std::string>(), "none") << text;
}

// Four line pairs (no point at all) written as a pairs file: the CLI solves them.
TEST(CliPnpJson, LinePairsInThePairsFile) {
  const auto dir = lineloc::testing::TempDir("pnp_cli_lines");
  const std::string camera_yaml =
      lineloc::testing::SourceDir() + "/assets/sample/sequence/camera.yaml";
  core::CameraCalibration calibration;
  ASSERT_TRUE(core::ReadCameraCalibration(camera_yaml, &calibration).ok());
  const core::Camera& camera = calibration.camera;
  const core::Rigid3d cam_from_map(core::QuaternionFromAxisAngle({0.1, -0.2, 0.05}),
                                   Eigen::Vector3d(0.2, 0.1, 0.3));
  const Eigen::Vector3d ends[4][2] = {{{-1, -0.5, 4}, {1, -0.6, 4.5}},
                                      {{-0.8, -0.6, 5}, {-0.7, 0.7, 5.2}},
                                      {{0.5, 0.5, 3.5}, {0.6, -0.4, 6}},
                                      {{-0.5, 0.6, 4.2}, {0.9, 0.4, 3.8}}};
  core::PointPairSet set;
  const core::Rigid3d map_from_cam = cam_from_map.Inverse();
  for (const auto& e : ends) {
    const core::Segment3d line(map_from_cam * e[0], map_from_cam * e[1]);
    const Eigen::Vector3d a = line.p1 + 0.2 * (line.p2 - line.p1),
                          b = line.p1 + 0.8 * (line.p2 - line.p1);
    set.line_pairs.push_back(
        {line, {camera.PixelFromCam(cam_from_map * a), camera.PixelFromCam(cam_from_map * b)}, -1});
  }
  ASSERT_TRUE(core::WritePointPairs(dir / "lines.json", set).ok());
  const CommandRun run = RunLineloc("pnp --pairs " + (dir / "lines.json").string() + " --camera " +
                                    camera_yaml + " --json " + (dir / "out.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("0 point + 4 line pairs"), std::string::npos) << run.output;
  std::string text;
  ASSERT_TRUE(core::ReadFileToString(dir / "out.json", &text).ok());
  const nlohmann::json j = nlohmann::json::parse(text);
  const Eigen::Vector3d c(j["camera_center_in_map"][0].get<double>(),
                          j["camera_center_in_map"][1].get<double>(),
                          j["camera_center_in_map"][2].get<double>());
  EXPECT_LT((c - map_from_cam.translation).norm(), 1e-4) << text;
  EXPECT_LT(j["rms_px"].get<double>(), 1e-3) << text;
}

// Six map line ends spread over the frame (farthest-point order over their true pixels), each
// clicked a few pixels off as a user would; raw pixels, as pairs files hold them.
core::PointPairSet ClickedPairs(const core::LineMap& map, const core::Camera& camera,
                                const core::Rigid3d& truth) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector2d>> ends;
  for (const core::Segment3d& s : map.segments) {
    for (const Eigen::Vector3d& p : {s.p1, s.p2}) {
      const Eigen::Vector3d c = truth * p;
      const Eigen::Vector2d px =
          c.z() > 0.5 ? camera.UndistortedPixelFromCam(c) : Eigen::Vector2d();
      if (c.z() > 0.5 && camera.InImage(px, -40)) ends.emplace_back(p, px);
    }
  }
  const Eigen::Vector2d offsets[6] = {{1.5, -1},  {-1.5, 1},  {1, 1.5},
                                      {-1, -1.5}, {1.5, 0.5}, {-1.5, -0.5}};
  core::PointPairSet set;
  std::vector<Eigen::Vector2d> chosen;
  while (set.pairs.size() < 6 && !ends.empty()) {
    size_t best = 0;
    double best_d = -1;
    for (size_t i = 0; i < ends.size(); ++i) {
      double d = 1e9;
      for (const Eigen::Vector2d& q : chosen) d = std::min(d, (ends[i].second - q).norm());
      if (d > best_d) best_d = d, best = i;
    }
    chosen.push_back(ends[best].second);
    const Eigen::Vector2d px = ends[best].second + offsets[set.pairs.size()];
    set.pairs.push_back({ends[best].first, camera.DistortPixel(px), -1});
  }
  return set;
}

// Issue 13: `--polish` (the GUI labelling's PolishPoseWithLines) from the CLI, the lines
// detected on the frame's image: the pose verifies and lands within 3 cm / 0.5 deg of the
// ground truth; before / after are in --json and --out writes the polished pose.
TEST(CliPnpPolish, PolishesAgainstTheLinesDetectedOnTheImage) {
  LINELOC_REQUIRE_DATA();
  const auto dir = lineloc::testing::TempDir("pnp_cli_polish");
  TrackArgs args;
  args.dataset = (DataDir() / "euroc_v101_micro").string();
  args.map = (DataDir() / "euroc/V1_room/line_3d.txt").string();
  args.max_frames = 1;
  args.detect = true;  // the dataset has no lines files (the ground truth and camera are used)
  TrackInputs inputs;
  const core::Status loaded = LoadTrackInputs(args, &inputs);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  const core::Rigid3d truth =
      core::CamFromMap(inputs.initial_map_from_body, inputs.dataset.body_from_cam());
  ASSERT_TRUE(core::WritePointPairs(dir / "pairs.json",
                                    ClickedPairs(inputs.map, inputs.dataset.camera(), truth))
                  .ok());
  const std::string cam0 = args.dataset + "/mav0/cam0";
  const std::string common = "pnp --pairs " + (dir / "pairs.json").string() + " --camera " + cam0 +
                             "/sensor.yaml --map " + args.map;
  const CommandRun no_lines = RunLineloc(common + " --polish");
  EXPECT_EQ(no_lines.exit_code, 2) << no_lines.output;
  EXPECT_NE(no_lines.output.find("--polish needs"), std::string::npos) << no_lines.output;
  const CommandRun run =
      RunLineloc(common + " --polish --image " + cam0 + "/data/1403715273262142976.png --json " +
                 (dir / "out.json").string() + " --out " + (dir / "pose.tum").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::printf("%s", run.output.c_str());
  std::string text;
  ASSERT_TRUE(core::ReadFileToString(dir / "out.json", &text).ok());
  const nlohmann::json j = nlohmann::json::parse(text);
  auto pose = [](const nlohmann::json& p) {
    const auto& q = p["rotation_xyzw"];
    const auto& t = p["translation"];
    return core::Rigid3d(
        Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                           q[2].get<double>()),
        Eigen::Vector3d(t[0].get<double>(), t[1].get<double>(), t[2].get<double>()));
  };
  const core::Rigid3d before = pose(j["cam_from_map"]);
  const nlohmann::json& polish = j["polish"];
  ASSERT_TRUE(polish["accepted"].get<bool>()) << text;
  EXPECT_TRUE(polish["verification"]["after"]["verified"].get<bool>()) << text;
  EXPECT_EQ(polish["per_pair_px_after"].size(), 6u);
  const core::Rigid3d after = pose(polish["cam_from_map_after"]);
  std::printf("PnP %.3f m / %.3f deg, polished %.3f m / %.3f deg from the ground truth\n",
              core::TranslationDistance(before.Inverse(), truth.Inverse()),
              core::RotationDistanceDeg(before, truth),
              core::TranslationDistance(after.Inverse(), truth.Inverse()),
              core::RotationDistanceDeg(after, truth));
  // Measured: PnP 8.0 cm / 1.68 deg (six clicks 1-1.8 px off), not verified (11 of 84 lines);
  // polished 1.8 cm / 0.37 deg, verified (14 of 80), 15 detected lines matched.
  EXPECT_GT(core::RotationDistanceDeg(before, truth), 1.0) << "the clicks were meant to be off";
  EXPECT_LT(core::TranslationDistance(after.Inverse(), truth.Inverse()), 0.03);
  EXPECT_LT(core::RotationDistanceDeg(after, truth), 0.5);
  core::Trajectory written;
  ASSERT_TRUE(core::ReadTumTrajectory(dir / "pose.tum", &written).ok());
  ASSERT_EQ(written.poses.size(), 1u);
  const core::Rigid3d written_cam =
      core::CamFromMap(written.poses[0].pose, inputs.dataset.body_from_cam());
  EXPECT_LT(core::RotationDistanceDeg(written_cam, after), 1e-6) << "--out: the polished pose";
}

}  // namespace
}  // namespace lineloc::app
