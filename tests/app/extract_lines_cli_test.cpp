// `lineloc extract-lines` end to end: output file, summary, exit codes for bad input.
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/extraction/synthetic_cloud.h"
#include "lineloc/core/io.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace lineloc::app {
namespace {

using ExtractRun = lineloc::testing::CommandRun;

ExtractRun RunExtractLines(const std::string& args) {
  return lineloc::testing::RunLineloc("extract-lines " + args);
}

TEST(CliExtractLines, RoomCloudGivesALineMapAndASummary) {
  const auto dir = lineloc::testing::TempDir("cli_extract");
  const core::SyntheticScene scene = core::MakeRoomScene();
  ASSERT_TRUE(core::WritePointCloud(dir / "room.ply", core::SampleScene(scene, 150000, {})).ok());
  const ExtractRun run = RunExtractLines("--cloud " + (dir / "room.ply").string() +
                                         " --voxel 0.03 --out " + (dir / "line_3d.txt").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* text : {"[1/7] check ... done", "[7/7] merge ... done", "points in:      150000",
                           "planes:", "segments out:", "normals"}) {
    EXPECT_NE(run.output.find(text), std::string::npos) << text << "\n" << run.output;
  }
  core::LineMap map;
  ASSERT_TRUE(core::ReadLineMap(dir / "line_3d.txt", &map).ok());
  EXPECT_GE(map.size(), 40u);
}

TEST(CliExtractLines, BadInputExitsWithTwo) {
  const auto dir = lineloc::testing::TempDir("cli_extract_bad");
  const std::string out = " --out " + (dir / "out.txt").string();
  ExtractRun run = RunExtractLines("--cloud " + (dir / "missing.pcd").string() + out);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("missing.pcd: no such point cloud file"), std::string::npos)
      << run.output;
  const auto garbage = lineloc::testing::WriteFile(dir, "garbage.pcd", "not a cloud\n");
  run = RunExtractLines("--cloud " + garbage.string() + out);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("garbage.pcd:1:"), std::string::npos) << run.output;
  core::PointCloud nan_cloud;
  nan_cloud.points.assign(5, Eigen::Vector3f::Constant(std::nanf("")));
  ASSERT_TRUE(core::WritePointCloud(dir / "nan.pcd", nan_cloud).ok());
  run = RunExtractLines("--cloud " + (dir / "nan.pcd").string() + out);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("all 5 points are NaN or Inf"), std::string::npos) << run.output;
  run = RunExtractLines("--cloud " + (dir / "nan.pcd").string() + " --voxel -1" + out);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("voxel_size_m"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.txt"));
}

}  // namespace
}  // namespace lineloc::app
