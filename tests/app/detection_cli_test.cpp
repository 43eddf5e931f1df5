// `lineloc detect` end to end on a real EuRoC frame, and its bad-input errors.
#include "lineloc/core/io.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;
using lineloc::testing::DataDir;
using lineloc::testing::TempDir;

using DetectRun = lineloc::testing::CommandRun;

DetectRun RunDetect(const std::string& args) {
  return lineloc::testing::RunLineloc("detect " + args);
}

fs::path MicroCam0() { return DataDir() / "euroc_v101_micro/mav0/cam0"; }

fs::path FirstFrame() {
  for (const auto& entry : fs::directory_iterator(MicroCam0() / "data")) return entry.path();
  return {};
}

TEST(DetectCli, WritesLinesAndOverlayForARealFrame) {
  LINELOC_REQUIRE_DATA();
  const fs::path dir = TempDir("detect_cli_image");
  const fs::path image = FirstFrame();
  const DetectRun run = RunDetect(
      "--image " + image.string() + " --camera " + (MicroCam0() / "sensor.yaml").string() +
      " --out " + (dir / "lines").string() + " --overlay " + (dir / "overlay").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::vector<core::Segment2d> lines;
  ASSERT_TRUE(core::ReadLines2d(dir / "lines" / (image.stem().string() + ".txt"), &lines).ok());
  EXPECT_GT(lines.size(), 40u);
  for (const core::Segment2d& l : lines) EXPECT_GE(l.Length(), 25.0);
  EXPECT_GT(fs::file_size(dir / "overlay" / (image.stem().string() + ".png")), 10000u);
}

TEST(DetectCli, DatasetGivesOneFilePerFrame) {
  LINELOC_REQUIRE_DATA();
  const fs::path dir = TempDir("detect_cli_dataset");
  const DetectRun run = RunDetect("--dataset " + (DataDir() / "euroc_v101_micro").string() +
                                  " --detector fld --out " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.path().extension() == ".txt";
  EXPECT_EQ(files, 95);
  EXPECT_NE(run.output.find("95 frames"), std::string::npos) << run.output;
}

TEST(DetectCli, BadImagesAreClearErrors) {
  const fs::path dir = TempDir("detect_cli_bad");
  DetectRun run = RunDetect("--image " + (dir / "missing.png").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("missing.png"), std::string::npos) << run.output;
  std::ofstream(dir / "empty.png").close();
  run = RunDetect("--image " + (dir / "empty.png").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("empty"), std::string::npos) << run.output;
  lineloc::testing::WriteFile(dir, "notes.png", "this is text\n");
  run = RunDetect("--image " + (dir / "notes.png").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("decode"), std::string::npos) << run.output;
  run = RunDetect("--image " + (dir / "notes.png").string() + " --detector hough");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("hough"), std::string::npos) << run.output;
  run = RunDetect("");
  EXPECT_EQ(run.exit_code, 2);
}

TEST(DetectCli, ImageSizeMustMatchTheCamera) {
  LINELOC_REQUIRE_DATA();
  const fs::path dir = TempDir("detect_cli_size");
  std::string yaml;
  ASSERT_TRUE(core::ReadFileToString(MicroCam0() / "sensor.yaml", &yaml).ok());
  const std::string from = "resolution: [752, 480]";
  ASSERT_NE(yaml.find(from), std::string::npos);
  yaml.replace(yaml.find(from), from.size(), "resolution: [640, 480]");
  const fs::path camera = lineloc::testing::WriteFile(dir, "sensor.yaml", yaml);
  const DetectRun run =
      RunDetect("--image " + FirstFrame().string() + " --camera " + camera.string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("752x480"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("640x480"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace lineloc::app
