// The lineloc executable end to end: output and exit codes.
#include "lineloc/app/describe.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <string>

namespace lineloc::app {
namespace {

using lineloc::testing::DataDir;

using lineloc::testing::CommandRun;
using lineloc::testing::RunLineloc;

TEST(Cli, HelpListsCommands) {
  const CommandRun run = RunLineloc("--help");
  EXPECT_EQ(run.exit_code, 0);
  for (const char* name : {"info", "config", "track", "render", "gui"}) {
    EXPECT_NE(run.output.find(name), std::string::npos) << name;
  }
  EXPECT_EQ(RunLineloc("info --help").exit_code, 0);
}

TEST(Cli, UnknownCommandIsBadInput) {
  const CommandRun run = RunLineloc("frobnicate");
  EXPECT_EQ(run.exit_code, 2) << run.output;
}

TEST(Cli, InfoOnTheRealMapAndDataset) {
  LINELOC_REQUIRE_DATA();
  CommandRun run = RunLineloc((DataDir() / "euroc/V1_room/line_3d.txt").string());
  EXPECT_NE(run.exit_code, 0) << "a file without a subcommand is not a command";
  run = RunLineloc("info " + (DataDir() / "euroc/V1_room/line_3d.txt").string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("891 segments"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("bounding box"), std::string::npos) << run.output;
  run = RunLineloc("info " + (DataDir() / "euroc_v101_micro").string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("95 frames of 752x480"), std::string::npos) << run.output;
  run = RunLineloc("info " + (DataDir() / "euroc/V1_02_medium/groundtruth.csv").string());
  EXPECT_NE(run.output.find("path length"), std::string::npos) << run.output;
}

TEST(Cli, BrokenMapExitsWithTwoAndNamesTheLine) {
  const auto dir = lineloc::testing::TempDir("cli_broken");
  const auto path = lineloc::testing::WriteFile(dir, "line_3d.txt", "1 2 3 4 5 6\n1 2 3 4 5\n");
  const CommandRun run = RunLineloc("info " + path.string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("line_3d.txt:2: expected 6 numbers, got 5"), std::string::npos)
      << run.output;
}

TEST(Cli, ConfigDumpIsValidConfig) {
  const auto dir = lineloc::testing::TempDir("cli_config");
  const CommandRun dump = RunLineloc("config --dump");
  ASSERT_EQ(dump.exit_code, 0);
  const auto path = lineloc::testing::WriteFile(dir, "c.yaml", dump.output);
  EXPECT_EQ(RunLineloc("config --check " + path.string()).exit_code, 0);
  EXPECT_EQ(RunLineloc("info " + path.string()).exit_code, 0);
}

}  // namespace
}  // namespace lineloc::app

namespace lineloc::app {
namespace {

TEST(CliPnp, CorridorPairsAndPairsFromAnotherMap) {
  LINELOC_REQUIRE_DATA();
  const std::string pairs = (DataDir() / "corridors/init_pnp_correspondences.txt").string();
  const std::string camera = (DataDir() / "corridors/realsense.yaml").string();
  CommandRun run = RunLineloc("pnp --pairs " + pairs + " --camera " + camera + " --map " +
                              (DataDir() / "corridors/line_3d.txt").string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("map lines fully in view: 451 of 1547"), std::string::npos)
      << run.output;
  run = RunLineloc("pnp --pairs " + pairs + " --camera " + camera + " --map " +
                   (DataDir() / "euroc/V1_room/line_3d.txt").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("another map"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace lineloc::app
