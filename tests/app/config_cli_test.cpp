// The config file end to end: every command that uses a component takes --config and its
// section reaches the component (a value in the file changes what the command does).
#include "lineloc/core/io.h"
#include "lineloc/core/sensor_yaml.h"
#include "lineloc/core/tracking/synthetic_scene.h"

#include "euroc_camera.h"
#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;
using lineloc::testing::CommandRun;
using lineloc::testing::DataDir;
using lineloc::testing::RunLineloc;
using lineloc::testing::WriteFile;

// An EuRoC folder whose data.csv names two images that are not there, and a map for it.
struct ImagelessEuroc {
  fs::path dir = lineloc::testing::TempDir("config_cli_euroc");
  fs::path map = dir / "map.txt";
  fs::path keep_going = WriteFile(dir, "no_check.yaml", "dataset:\n  check_images_exist: false\n");
  fs::path pose = WriteFile(dir, "pose.tum", "0 0 0 0 0 0 0 1\n");  // body in map at t = 0

  ImagelessEuroc() {
    core::CameraCalibration calibration;
    calibration.camera = lineloc::testing::EurocCam0();
    calibration.body_from_cam = core::MakeSyntheticBodyFromCam();
    fs::create_directories(dir / "mav0/cam0/data");
    EXPECT_TRUE(core::WriteKalibrCamera(dir / "mav0/cam0/sensor.yaml", calibration).ok());
    WriteFile(dir, "mav0/cam0/data.csv", "#timestamp [ns],filename\n100,100.png\n200,200.png\n");
    EXPECT_TRUE(core::WriteLineMap(map, core::MakeSyntheticRoomMap(3, 12)).ok());
  }
  std::string Folder() const { return dir.string(); }
  std::string Config() const { return " --config " + keep_going.string(); }
};

constexpr const char* kMissingAtLoad = "data.csv:2: names";

TEST(ConfigCli, DatasetSectionReachesInfoDetectRenderAndTrack) {
  const ImagelessEuroc euroc;
  // info: the image check fails the folder; with the check off it is described.
  CommandRun run = RunLineloc("info " + euroc.Folder());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find(kMissingAtLoad), std::string::npos) << run.output;
  run = RunLineloc("info " + euroc.Folder() + euroc.Config());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("2 frames"), std::string::npos) << run.output;
  // detect, render and track fail later, at the image itself, once the load-time check is off.
  const std::string commands[] = {
      "detect --dataset " + euroc.Folder(),
      "render --view image --map " + euroc.map.string() + " --out " +
          (euroc.dir / "out.png").string() + " --pose-from " + euroc.pose.string() + " --dataset " +
          euroc.Folder(),
      "track --detect --map " + euroc.map.string() + " --dataset " + euroc.Folder(),
  };
  for (const std::string& command : commands) {
    run = RunLineloc(command);
    EXPECT_EQ(run.exit_code, 2) << command << "\n" << run.output;
    EXPECT_NE(run.output.find(kMissingAtLoad), std::string::npos) << command << "\n" << run.output;
    run = RunLineloc(command + euroc.Config());
    EXPECT_NE(run.exit_code, 0) << command << "\n" << run.output;
    EXPECT_EQ(run.output.find(kMissingAtLoad), std::string::npos) << command << "\n" << run.output;
    EXPECT_NE(run.output.find("100.png"), std::string::npos) << command << "\n" << run.output;
  }
}

TEST(ConfigCli, PnpSectionReachesPnpAndFlagsOverrideIt) {
  LINELOC_REQUIRE_DATA();
  const fs::path dir = lineloc::testing::TempDir("config_cli_pnp");
  const std::string common = "pnp --pairs " +
                             (DataDir() / "corridors/init_pnp_correspondences.txt").string() +
                             " --camera " + (DataDir() / "corridors/realsense.yaml").string();
  const fs::path strict = WriteFile(dir, "strict.yaml", "pnp:\n  max_rms_px: 0.01\n");
  EXPECT_EQ(RunLineloc(common).exit_code, 0);
  CommandRun run = RunLineloc(common + " --config " + strict.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("RMS"), std::string::npos) << run.output;
  run = RunLineloc(common + " --config " + strict.string() + " --max-rms 50");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  const fs::path bad = WriteFile(dir, "bad.yaml", "pnp:\n  min_pairs: 2\n");
  run = RunLineloc(common + " --config " + bad.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("pnp.min_pairs"), std::string::npos) << run.output;
}

TEST(ConfigCli, EnumOptionsAreNamesAndABadNameListsTheAllowedOnes) {
  const fs::path dir = lineloc::testing::TempDir("config_cli_enum");
  const CommandRun dump = RunLineloc("config --dump");
  ASSERT_EQ(dump.exit_code, 0);
  EXPECT_NE(dump.output.find("  solver: fast  # "), std::string::npos) << dump.output;
  EXPECT_NE(dump.output.find("(fast | reference)"), std::string::npos) << dump.output;
  EXPECT_NE(dump.output.find("  detector: fld  # "), std::string::npos) << dump.output;
  EXPECT_NE(dump.output.find("(edlines | lsd | fld | edgedrawing)"), std::string::npos);
  EXPECT_NE(dump.output.find("  undistortion: endpoints  # "), std::string::npos);
  const fs::path bad = WriteFile(dir, "bad.yaml", "tracker:\n  window_size: 3\n  solver: quick\n");
  const CommandRun run = RunLineloc("config --check " + bad.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("bad.yaml:3: tracker.solver must be one of fast, reference, not "
                            "'quick'"),
            std::string::npos)
      << run.output;
  const CommandRun flag = RunLineloc("detect --image x.png --detector hough");
  EXPECT_EQ(flag.exit_code, 2) << flag.output;
  EXPECT_NE(flag.output.find("edlines, lsd, fld, edgedrawing"), std::string::npos) << flag.output;
  const CommandRun backend = RunLineloc("gui --backend vulkan");
  EXPECT_EQ(backend.exit_code, 2) << backend.output;
  EXPECT_NE(backend.output.find("auto, glfw, osmesa"), std::string::npos) << backend.output;
}

}  // namespace
}  // namespace lineloc::app
