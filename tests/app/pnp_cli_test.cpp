// `lineloc pnp --json` on the authors' corridor pairs (BENCHMARKS.md C), and line pairs in a
// pairs file.
#include "lineloc/core/io.h"
#include "lineloc/core/pnp/pnp.h"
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

}  // namespace
}  // namespace lineloc::app
