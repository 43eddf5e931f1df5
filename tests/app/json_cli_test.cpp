// --json of info, track, detect and extract-lines: the documented field names (docs/json.md)
// with values that agree with the printed summary; track --format writes what it says.
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/extraction/synthetic_cloud.h"
#include "lineloc/core/io.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;
using lineloc::testing::RunLineloc;

const fs::path kSample = fs::path(lineloc::testing::SourceDir()) / "assets/sample";

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in, nullptr, false);
}

TEST(JsonCli, InfoNamesEachFilesFacts) {
  const fs::path dir = lineloc::testing::TempDir("json_info");
  const auto run =
      RunLineloc("info " + (kSample / "room_lines.txt").string() + " " +
                 (kSample / "trajectory.tum").string() + " " + (kSample / "sequence").string() +
                 " --json " + (dir / "info.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json json = ReadJson(dir / "info.json");
  ASSERT_EQ(json["files"].size(), 3u) << json.dump(2);
  const auto& map = json["files"][0];
  EXPECT_EQ(map["kind"], "line_map");
  core::LineMap lines;
  ASSERT_TRUE(core::ReadLineMap(kSample / "room_lines.txt", &lines).ok());
  EXPECT_EQ(map["segments"], lines.size());
  EXPECT_EQ(map["bounding_box_m"]["min"].size(), 3u);
  EXPECT_EQ(json["files"][1]["kind"], "trajectory");
  EXPECT_GT(json["files"][1]["path_length_m"].get<double>(), 0.0);
  EXPECT_EQ(json["files"][2]["kind"], "dataset");
  EXPECT_EQ(json["files"][2]["layout"], "simulated");
  EXPECT_GT(json["files"][2]["frames"].get<int>(), 0);
}

TEST(JsonCli, InfoRecordsTheErrorOfABadFile) {
  const fs::path dir = lineloc::testing::TempDir("json_info_bad");
  const auto run = RunLineloc("info " + (dir / "missing.txt").string() + " --json " +
                              (dir / "info.json").string());
  EXPECT_EQ(run.exit_code, 2);
  const nlohmann::json json = ReadJson(dir / "info.json");
  EXPECT_NE(json["files"][0]["error"].get<std::string>().find("missing.txt"), std::string::npos);
}

TEST(JsonCli, TrackSummaryAndEveryTrajectoryFormat) {
  const fs::path dir = lineloc::testing::TempDir("json_track");
  const std::string base = "track --dataset " + (kSample / "sequence").string() + " --map " +
                           (kSample / "room_lines.txt").string() + " --max-frames 10";
  auto run = RunLineloc(base + " --out " + (dir / "t.tum").string() + " --json " +
                        (dir / "track.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json json = ReadJson(dir / "track.json");
  EXPECT_EQ(json["frames"], 10);
  for (const char* field :
       {"solver", "start", "prior", "ms_per_frame", "fallbacks", "fallbacks_too_few_pairs",
        "fallbacks_jump_guard", "translation_rmse_m", "rmse_frames"}) {
    EXPECT_TRUE(json.contains(field)) << field << "\n" << json.dump(2);
  }
  EXPECT_LT(json["translation_rmse_m"].get<double>(), 0.1);
  core::Trajectory tum, euroc, kitti;
  ASSERT_TRUE(core::ReadTrajectory(dir / "t.tum", &tum).ok());
  for (const char* format : {"euroc", "kitti"}) {
    run = RunLineloc(base + " --format " + format + " --out " + (dir / format).string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  ASSERT_TRUE(core::ReadEurocGroundTruth(dir / "euroc", &euroc).ok());
  ASSERT_TRUE(core::ReadKittiTrajectory(dir / "kitti", &kitti).ok());
  ASSERT_EQ(euroc.size(), tum.size());
  ASSERT_EQ(kitti.size(), tum.size());
  EXPECT_EQ(euroc.target_frame, "map");
  for (size_t i = 0; i < tum.size(); ++i) {
    EXPECT_NEAR(euroc.poses[i].time_s, tum.poses[i].time_s, 1e-6);
    EXPECT_LT((euroc.poses[i].pose.translation - tum.poses[i].pose.translation).norm(), 1e-8);
    EXPECT_LT((kitti.poses[i].pose.translation - tum.poses[i].pose.translation).norm(), 1e-8);
  }
  run = RunLineloc(base + " --format g2o --out " + (dir / "x").string());
  EXPECT_NE(run.exit_code, 0);
}

TEST(JsonCli, ExtractLinesSummary) {
  const fs::path dir = lineloc::testing::TempDir("json_extract");
  const core::SyntheticScene scene = core::MakeRoomScene();
  ASSERT_TRUE(core::WritePointCloud(dir / "room.ply", core::SampleScene(scene, 60000, {})).ok());
  const auto run = RunLineloc("extract-lines --quiet --cloud " + (dir / "room.ply").string() +
                              " --voxel 0.04 --out " + (dir / "l.txt").string() + " --json " +
                              (dir / "x.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json json = ReadJson(dir / "x.json");
  EXPECT_EQ(json["points_in"], 60000);
  core::LineMap map;
  ASSERT_TRUE(core::ReadLineMap(dir / "l.txt", &map).ok());
  EXPECT_EQ(json["segments_out"], map.size());
  EXPECT_GT(json["planes"].get<int>(), 0);
  EXPECT_FALSE(json["stages"].empty());
  EXPECT_EQ(json["stages"][0]["name"], "check");
}

TEST(JsonCli, DetectSummaryOnARealFrame) {
  LINELOC_REQUIRE_DATA();
  const fs::path dir = lineloc::testing::TempDir("json_detect");
  const fs::path cam0 = lineloc::testing::DataDir() / "euroc_v101_micro/mav0/cam0";
  fs::path image;
  for (const auto& entry : fs::directory_iterator(cam0 / "data")) image = entry.path();
  const auto run = RunLineloc("detect --image " + image.string() + " --camera " +
                              (cam0 / "sensor.yaml").string() + " --out " + dir.string() +
                              " --json " + (dir / "d.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json json = ReadJson(dir / "d.json");
  EXPECT_EQ(json["frames"], 1);
  EXPECT_EQ(json["detector"], "fld");
  std::vector<core::Segment2d> lines;
  ASSERT_TRUE(core::ReadLines2d(dir / (image.stem().string() + ".txt"), &lines).ok());
  EXPECT_EQ(json["final_segments"], lines.size());
  EXPECT_GE(json["raw_segments"].get<int>(), json["final_segments"].get<int>());
}

}  // namespace
}  // namespace lineloc::app
