// `lineloc track --register-first`: a start 5 degrees / 20 cm off is registered on the first
// frame (wide basin) and then tracks. Plain tracking recovers from it only after its first frames
// (since the tenth pass the window moved onto a refused registration catches it at frame 2:
// 0.045 m RMSE over the 40 frames), and without recovery not at all (0.21 m, ending lost).
#include "lineloc/core/io.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <cstdio>

namespace lineloc::app {
namespace {

double RmseFromSummary(const std::string& output) {
  const size_t at = output.find("unaligned, ");
  if (at == std::string::npos) return -1.0;
  double rmse = -1.0;
  std::sscanf(output.c_str() + output.find("): ", at) + 3, "%lf", &rmse);
  return rmse;
}

TEST(TrackRegisterFirst, RecoversARoughStart) {
  const auto dir = lineloc::testing::TempDir("track_register_first");
  const std::string sequence = lineloc::testing::SourceDir() + "/assets/sample/sequence";
  core::Trajectory truth;
  ASSERT_TRUE(core::ReadTumTrajectory(sequence + "/groundtruth.tum", &truth).ok());
  core::Trajectory start;
  // Turned 5 degrees about the vertical in place, and moved 20 cm (the 5 deg / 20 cm
  // basin).
  const core::Rigid3d& true_start = truth.poses[0].pose;
  const core::Rigid3d rough(
      core::QuaternionFromAxisAngle({0, 0, 5.0 * core::kDegToRad}) * true_start.rotation,
      true_start.translation + Eigen::Vector3d(0.14, -0.14, 0.04));
  start.poses.push_back({truth.poses[0].time_s, rough});
  ASSERT_TRUE(core::WriteTumTrajectory(dir / "start.tum", start).ok());
  const std::string args =
      "track --dataset " + sequence + " --map " + lineloc::testing::SourceDir() +
      "/assets/sample/room_lines.txt --max-frames 40 --init tum:" + (dir / "start.tum").string();
  {
    std::FILE* f = std::fopen((dir / "no_recovery.yaml").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("recovery:\n  enabled: false\n", f);
    std::fclose(f);
  }
  const auto unrecovered =
      lineloc::testing::RunLineloc(args + " --config " + (dir / "no_recovery.yaml").string());
  const auto plain = lineloc::testing::RunLineloc(args);
  const auto registered = lineloc::testing::RunLineloc(args + " --register-first");
  ASSERT_EQ(unrecovered.exit_code, 0) << unrecovered.output;
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  ASSERT_EQ(registered.exit_code, 0) << registered.output;
  EXPECT_NE(registered.output.find("first frame registered"), std::string::npos)
      << registered.output;
  const double unrecovered_rmse = RmseFromSummary(unrecovered.output);
  const double plain_rmse = RmseFromSummary(plain.output);
  const double registered_rmse = RmseFromSummary(registered.output);
  EXPECT_GT(unrecovered_rmse, 0.1) << unrecovered.output;
  EXPECT_NE(plain.output.find("recoveries 1 of"), std::string::npos) << plain.output;
  EXPECT_GT(plain_rmse, registered_rmse) << plain.output;
  EXPECT_GT(registered_rmse, 0.0) << registered.output;
  EXPECT_LT(registered_rmse, 0.03) << registered.output;
}

}  // namespace
}  // namespace lineloc::app
