// `lineloc render` end to end: screenshots without a display, and exit 2 on bad input.
#include "lineloc/core/io.h"
#include "lineloc/core/sensor_yaml.h"
#include "lineloc/render/image.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace lineloc::app {
namespace {

using lineloc::testing::DataDir;

// Runs `lineloc render ARGS` without a display (the child inherits the unset DISPLAY).
int RunRender(const std::string& args, std::string* output) {
  unsetenv("DISPLAY");
  const lineloc::testing::CommandRun run = lineloc::testing::RunLineloc("render " + args);
  *output += run.output;
  return run.exit_code;
}

std::string Quote(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// What a map-view render shows: the background share, and pixels of the map line along x
// (direction colour (255, 90, 90)), of the line along z ((90, 90, 255)) and of the white camera
// frustums. A blank render, or one without the map lines, fails these counts.
struct ViewContent {
  double background_share = 1.0;
  int red_line = 0, blue_line = 0, white = 0;
};

ViewContent ContentOf(const render::Image& image) {
  ViewContent c;
  const std::uint8_t* corner = image.At(0, 0);
  const std::uint8_t bg[3] = {corner[0], corner[1], corner[2]};
  int background = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.At(x, y);
      background += p[0] == bg[0] && p[1] == bg[1] && p[2] == bg[2];
      c.red_line += p[0] > 200 && p[1] < 140 && p[2] < 140;
      c.blue_line += p[2] > 200 && p[0] < 140 && p[1] < 140;
      c.white += p[0] > 225 && p[1] > 225 && p[2] > 225;
    }
  }
  c.background_share = static_cast<double>(background) / (image.width * image.height);
  return c;
}

TEST(RenderCli, BadInputIsExitTwoWithAMessage) {
  const auto dir = lineloc::testing::TempDir("render_cli_bad");
  const auto map = lineloc::testing::WriteFile(dir, "map.txt", "0 0 0 1 0 0\n0 0 0 0 1 0\n");
  const auto broken = lineloc::testing::WriteFile(dir, "broken.txt", "0 0 0 1 0\n");
  struct Case {
    std::string args, expected;
  };
  const Case cases[] = {
      {"--map " + Quote(dir / "missing.txt") + " --out " + Quote(dir / "a.png"), "missing.txt"},
      {"--map " + Quote(broken) + " --out " + Quote(dir / "a.png"), "broken.txt"},
      {"--map " + Quote(map) + " --size 12xfoo --out " + Quote(dir / "a.png"), "--size"},
      {"--map " + Quote(map) + " --view image --out " + Quote(dir / "a.png"), "--dataset"},
      {"--map " + Quote(map) + " --view follow --out " + Quote(dir / "a.png"), "--trajectory"},
      {"--map " + Quote(map) + " --trajectory " + Quote(broken) + " --out " + Quote(dir / "a.png"),
       "broken.txt"},
  };
  for (const Case& c : cases) {
    std::string output;
    EXPECT_EQ(RunRender(c.args, &output), 2) << c.args << "\n" << output;
    EXPECT_NE(output.find(c.expected), std::string::npos) << c.args << "\n" << output;
  }
}

TEST(RenderCli, MapViewWithTrajectoryAndFrustumsWithoutADisplay) {
  const auto dir = lineloc::testing::TempDir("render_cli_map");
  const auto map = lineloc::testing::WriteFile(dir, "map.txt", "-2 -2 0 2 -2 0\n-2 -2 0 -2 -2 2\n");
  core::Trajectory trajectory;
  for (int i = 0; i < 20; ++i) {
    trajectory.poses.push_back(
        {0.05 * i, core::Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.1 * i, 0, 1))});
  }
  ASSERT_TRUE(core::WriteTumTrajectory(dir / "body.tum", trajectory).ok());
  core::CameraCalibration calibration;
  calibration.camera.width = 640;
  calibration.camera.height = 480;
  calibration.camera.fx = calibration.camera.fy = 400;
  calibration.camera.cx = 319.5;
  calibration.camera.cy = 239.5;
  ASSERT_TRUE(core::WriteKalibrCamera(dir / "camera.yaml", calibration).ok());
  for (const char* view : {"map", "top", "follow"}) {
    std::string output;
    const std::string args = "--view " + std::string(view) + " --map " + Quote(map) +
                             " --trajectory " + Quote(dir / "body.tum") + " --camera " +
                             Quote(dir / "camera.yaml") + " --size 320x200 --out " +
                             Quote(dir / (std::string(view) + ".png"));
    ASSERT_EQ(RunRender(args, &output), 0) << output;
    render::Image image;
    std::string error;
    ASSERT_TRUE(render::ReadImageFile(dir / (std::string(view) + ".png"), &image, &error)) << error;
    EXPECT_EQ(image.width, 320);
    EXPECT_EQ(image.height, 200);
    // Content, not only the size: the 4 m line along x is long in the orbit and top views and
    // partly in view behind the last pose (follow); the frustums are always there.
    const ViewContent c = ContentOf(image);
    EXPECT_LT(c.background_share, 0.97) << view;
    // (Measured: background 0.92-0.95, red 396 / 266 / 87, blue 217 / 67 / 96, white >= 1046;
    // the small axes gizmo alone is ~30 red pixels.)
    EXPECT_GT(c.white, 500) << view;
    EXPECT_GT(c.red_line, std::string(view) == "follow" ? 40 : 150) << view;
    EXPECT_GT(c.blue_line, 30) << view;
  }
}

TEST(RenderCli, ImageViewOfARealFrame) {
  LINELOC_REQUIRE_DATA();
  const auto dir = lineloc::testing::TempDir("render_cli_image");
  std::string output;
  const std::string dataset = "--view image --dataset " + Quote(DataDir() / "euroc_v101_micro");
  const std::string args = dataset + " --frame 40 --map " +
                           Quote(DataDir() / "euroc/V1_room/line_3d.txt") +
                           " --pose-from gt --out " + Quote(dir / "frame40.png");
  ASSERT_EQ(RunRender(args, &output), 0) << output;
  render::Image image;
  std::string error;
  ASSERT_TRUE(render::ReadImageFile(dir / "frame40.png", &image, &error)) << error;
  EXPECT_EQ(image.width, 752);
  EXPECT_EQ(image.height, 480);
  // Map lines (pure green overlay) are drawn over the grey image.
  int green = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.At(x, y);
      green += p[1] == 255 && p[0] == 40 && p[2] == 90;
    }
  }
  EXPECT_GT(green, 2000);
  output.clear();
  const std::string bad_frame = dataset + " --frame 95 --map " +
                                Quote(DataDir() / "euroc/V1_room/line_3d.txt") + " --out " +
                                Quote(dir / "never.png");
  EXPECT_EQ(RunRender(bad_frame, &output), 2) << output;
  EXPECT_NE(output.find("--frame 95"), std::string::npos) << output;
  const auto lines2d = lineloc::testing::WriteFile(dir, "lines.txt", "100 100 600 120\n");
  const auto broken2d = lineloc::testing::WriteFile(dir, "broken2d.txt", "100 100 600\n");
  output.clear();
  ASSERT_EQ(RunRender(args + " --lines2d " + Quote(lines2d), &output), 0) << output;
  output.clear();
  EXPECT_EQ(RunRender(args + " --lines2d " + Quote(broken2d), &output), 2) << output;
  EXPECT_NE(output.find("broken2d.txt:1"), std::string::npos) << output;
}

}  // namespace
}  // namespace lineloc::app
