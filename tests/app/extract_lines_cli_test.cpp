// `lineloc extract-lines` end to end: output file, summary, exit codes for bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

#include "lineloc/core/io.h"
#include "lineloc/core/point_cloud.h"
#include "lineloc/core/synthetic_cloud.h"
#include "test_support.h"

namespace lineloc::app {
namespace {

struct ExtractRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

ExtractRun RunExtractLines(const std::string& args) {
  ExtractRun run;
  const std::string command = std::string(LINELOC_BINARY) + " extract-lines " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) run.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

TEST(CliExtractLines, RoomCloudGivesALineMapAndASummary) {
  const auto dir = lineloc::testing::TempDir("cli_extract");
  const core::SyntheticScene scene = core::MakeRoomScene();
  ASSERT_TRUE(core::WritePointCloud(dir / "room.ply", core::SampleScene(scene, 150000, {})).ok());
  const ExtractRun run = RunExtractLines("--cloud " + (dir / "room.ply").string() + " --voxel 0.03 --out " +
                                         (dir / "line_3d.txt").string());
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
  EXPECT_NE(run.output.find("missing.pcd: no such point cloud file"), std::string::npos) << run.output;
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
