// Issue 15 through the lineloc executable: the repros of the reliability review exit 2 (or 3 for
// a failed write) within seconds, with a message naming the input.
#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;
using lineloc::testing::CommandRun;
using lineloc::testing::RunLineloc;
using lineloc::testing::WriteFile;

// Runs the command and checks its exit code, its message and that it took under 20 s.
void ExpectFailsQuickly(const std::string& args, int code, const std::string& text) {
  const auto start = std::chrono::steady_clock::now();
  const CommandRun run = RunLineloc(args);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(run.exit_code, code) << args << "\n" << run.output;
  EXPECT_NE(run.output.find(text), std::string::npos) << args << "\n" << run.output;
  EXPECT_LT(seconds, 20.0) << args;
}

TEST(ReliabilityCli, GuiSizesOutOfRangeAreBadInput) {
  // 100000x100000 was SIGABRT; 4294967999x500 wrapped to 703x500 and exited 0.
  ExpectFailsQuickly("gui --size 100000x100000 --frames 1", 2, "1..8192 pixels each");
  ExpectFailsQuickly("gui --size 4294967999x500 --frames 1", 2, "'4294967999x500'");
  ExpectFailsQuickly("gui --size -5x500 --frames 1", 2, "WIDTHxHEIGHT");
  // A bad argument fails before the bundled sample is opened (rendering it takes seconds).
  const CommandRun run = RunLineloc("gui --size 100000x100000 --frames 1");
  EXPECT_EQ(run.output.find("bundled sample"), std::string::npos) << run.output;
}

TEST(ReliabilityCli, DevicesAreNotReadWithoutEnd) {
  // `info /dev/zero` and `--map /dev/zero` grew without end.
  ExpectFailsQuickly("info /dev/zero", 2, "not a regular file");
  ExpectFailsQuickly("render --map /dev/zero --out /tmp/never.png", 2, "not a regular file");
}

TEST(ReliabilityCli, EvalPlotOfAHugeCoordinateEnds) {
  // A ground-truth coordinate of 1e300 looped forever in the colour-bar ticks.
  const fs::path dir = lineloc::testing::TempDir("rel_cli_eval");
  std::string est, gt;
  for (int k = 0; k < 20; ++k) {
    const std::string t = std::to_string(k * 0.1);
    est += t + " " + std::to_string(k * 0.1) + " 0 0 0 0 0 1\n";
    gt += t + " " + (k == 7 ? std::string("1e300") : std::to_string(k * 0.1)) + " 0 0 0 0 0 1\n";
  }
  const fs::path est_path = WriteFile(dir, "est.tum", est), gt_path = WriteFile(dir, "gt.tum", gt);
  const auto start = std::chrono::steady_clock::now();
  const CommandRun run = RunLineloc("eval --est " + est_path.string() + " --gt " +
                                    gt_path.string() + " --plot " + (dir / "plot.png").string());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0);
  // Then it exited 0 with "reference path is inf m": the coordinate is out of range, line 8.
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("gt.tum:8: position (1e+300, 0, 0) is out of range"), std::string::npos)
      << run.output;
}

TEST(ReliabilityCli, AFailedWriteIsAnIoErrorWithItsOwnExitStatus) {
  // The output path is a folder that is not empty: the rename of the finished temp file fails.
  const fs::path dir = lineloc::testing::TempDir("rel_cli_write");
  fs::create_directories(dir / "busy.txt" / "inside");
  const fs::path map = WriteFile(dir, "map.txt", "0 0 0 1 0 0\n0 0 0 0 1 0\n");
  ExpectFailsQuickly("info " + map.string() + " --json " + (dir / "busy.txt").string(), 3,
                     "cannot replace the file");
}

}  // namespace
}  // namespace lineloc::app
