// `lineloc detect` end to end on a real EuRoC frame, and its bad-input errors.
#include "lineloc/core/io.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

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

// A three-frame EuRoC folder of the real frames first..first+2; `broken_third` replaces the third
// image by text.
fs::path SmallEuroc(const fs::path& dir, size_t first, bool broken_third) {
  const fs::path cam0 = dir / "mav0/cam0";
  fs::create_directories(cam0 / "data");
  fs::copy_file(MicroCam0() / "sensor.yaml", cam0 / "sensor.yaml");
  std::vector<fs::path> images;
  for (const auto& entry : fs::directory_iterator(MicroCam0() / "data")) {
    images.push_back(entry.path());
  }
  std::sort(images.begin(), images.end());  // data.csv needs increasing timestamps
  images.erase(images.begin(), images.begin() + static_cast<std::ptrdiff_t>(first));
  images.resize(3);
  std::string csv = "#timestamp [ns],filename\n";
  for (size_t k = 0; k < images.size(); ++k) {
    const std::string name = images[k].filename().string();
    if (k == 2 && broken_third) {
      lineloc::testing::WriteFile(cam0 / "data", name, "not a png\n");
    } else {
      fs::copy_file(images[k], cam0 / "data" / name);
    }
    csv += images[k].stem().string() + "," + name + "\n";
  }
  lineloc::testing::WriteFile(cam0, "data.csv", csv);
  return dir;
}

int CountFiles(const fs::path& dir, const std::string& extension) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    files += entry.path().extension() == extension;
  }
  return files;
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
  EXPECT_EQ(CountFiles(dir, ".txt"), 95);
  EXPECT_TRUE(fs::exists(dir / "detect_output.json"));  // the marker of a detect output folder
  EXPECT_NE(run.output.find("95 frames"), std::string::npos) << run.output;
}

// Issue 15: a dataset run's folders are built beside --out / --overlay and renamed at the end.
TEST(DetectCli, DatasetOutputFoldersAreReplacedWholeOrNotAtAll) {
  LINELOC_REQUIRE_DATA();
  const fs::path dir = TempDir("detect_cli_atomic");
  const fs::path good = SmallEuroc(dir / "good", 0, false);
  const fs::path bad = SmallEuroc(dir / "bad", 3, true);  // other frames: would add files
  const std::string outs =
      " --detector fld --out " + (dir / "lines").string() + " --overlay " + (dir / "png").string();
  DetectRun run = RunDetect("--dataset " + good.string() + outs);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(CountFiles(dir / "lines", ".txt"), 3);
  EXPECT_EQ(CountFiles(dir / "png", ".png"), 3);

  // A run that fails at its third frame leaves the first run's folders whole.
  run = RunDetect("--dataset " + bad.string() + outs);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_EQ(CountFiles(dir / "lines", ".txt"), 3);
  EXPECT_EQ(CountFiles(dir / "png", ".png"), 3);
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }
  // A rerun replaces its own output; a folder holding anything else is refused, untouched.
  run = RunDetect("--dataset " + good.string() + outs);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  const fs::path other = dir / "notes";
  lineloc::testing::WriteFile(other, "todo.txt", "mine\n");
  run = RunDetect("--dataset " + good.string() + " --detector fld --out " + other.string());
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find(other.string()), std::string::npos) << run.output;
  std::string kept;
  ASSERT_TRUE(core::ReadFileToString(other / "todo.txt", &kept).ok());
  EXPECT_EQ(kept, "mine\n");
  EXPECT_EQ(CountFiles(other, ".txt"), 1);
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
