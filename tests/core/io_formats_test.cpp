// Trajectory formats: EuRoC csv and KITTI written the way evo reads them, read back, chosen by
// content, and bad KITTI rows rejected with the file and line.
#include "lineloc/core/io.h"

#include "test_support.h"
#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace lineloc::core {
namespace {

Trajectory MakeTrajectory() {
  Trajectory trajectory;
  trajectory.target_frame = "map";
  trajectory.source_frame = "body";
  for (int i = 0; i < 5; ++i) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    trajectory.poses.push_back(
        {1403715273.262142944 + 0.05 * i, Rigid3d(q, Eigen::Vector3d(0.1 * i, -2.0, 3.5 + i))});
  }
  return trajectory;
}

std::string FirstLine(const std::filesystem::path& path, int skip = 0) {
  std::ifstream in(path);
  std::string line;
  for (int i = 0; i <= skip; ++i) std::getline(in, line);
  return line;
}

void ExpectSamePoses(const Trajectory& a, const Trajectory& b, bool compare_times) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    if (compare_times) {
      EXPECT_NEAR(a.poses[i].time_s, b.poses[i].time_s, 1e-6) << i;
    }
    EXPECT_LT((a.poses[i].pose.translation - b.poses[i].pose.translation).norm(), 1e-9) << i;
    EXPECT_LT(a.poses[i].pose.rotation.angularDistance(b.poses[i].pose.rotation), 1e-8) << i;
  }
}

TEST(TrajectoryFormats, EurocCsvRoundTripsWithFramesAndNanoseconds) {
  const auto dir = lineloc::testing::TempDir("formats_euroc");
  const Trajectory trajectory = MakeTrajectory();
  ASSERT_TRUE(WriteTrajectory(dir / "t.csv", trajectory, TrajectoryFormat::kEuroc).ok());
  EXPECT_EQ(FirstLine(dir / "t.csv"), "# body in map");
  EXPECT_EQ(FirstLine(dir / "t.csv", 2).rfind("1403715273262142976,0.000000000,-2.0", 0), 0u)
      << FirstLine(dir / "t.csv", 2);
  Trajectory read;
  ASSERT_TRUE(ReadTrajectory(dir / "t.csv", &read).ok());
  EXPECT_EQ(read.target_frame, "map");
  EXPECT_EQ(read.source_frame, "body");
  ExpectSamePoses(trajectory, read, true);
}

TEST(TrajectoryFormats, EurocCsvWithSmallStampsIsStillEuroc) {
  const auto dir = lineloc::testing::TempDir("formats_euroc_small");
  Trajectory trajectory = MakeTrajectory();
  for (size_t i = 0; i < trajectory.size(); ++i) trajectory.poses[i].time_s = 0.05 * i;
  ASSERT_TRUE(WriteTrajectory(dir / "t.csv", trajectory, TrajectoryFormat::kEuroc).ok());
  Trajectory read;
  ASSERT_TRUE(ReadTrajectory(dir / "t.csv", &read).ok());
  ExpectSamePoses(trajectory, read, true);
}

TEST(TrajectoryFormats, KittiRoundTripsPosesAndStampsRowIndices) {
  const auto dir = lineloc::testing::TempDir("formats_kitti");
  const Trajectory trajectory = MakeTrajectory();
  ASSERT_TRUE(WriteTrajectory(dir / "t.txt", trajectory, TrajectoryFormat::kKitti).ok());
  Trajectory read;
  ASSERT_TRUE(ReadTrajectory(dir / "t.txt", &read).ok());
  ExpectSamePoses(trajectory, read, false);
  for (size_t i = 0; i < read.size(); ++i) EXPECT_EQ(read.poses[i].time_s, double(i));
}

TEST(TrajectoryFormats, TumIsStillChosenForEightFields) {
  const auto dir = lineloc::testing::TempDir("formats_tum");
  const Trajectory trajectory = MakeTrajectory();
  ASSERT_TRUE(WriteTrajectory(dir / "t.tum", trajectory, TrajectoryFormat::kTum).ok());
  Trajectory read;
  ASSERT_TRUE(ReadTrajectory(dir / "t.tum", &read).ok());
  ExpectSamePoses(trajectory, read, true);
}

TEST(TrajectoryFormats, KittiRowThatIsNotARotationNamesFileAndLine) {
  const auto dir = lineloc::testing::TempDir("formats_kitti_bad");
  const auto path = lineloc::testing::WriteFile(
      dir, "bad.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n2 0 0 0 0 1 0 0 0 0 1 0\n");
  Trajectory read;
  const Status status = ReadTrajectory(path, &read);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("bad.txt:2:"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("not a rotation"), std::string::npos) << status.message();
}

TEST(TrajectoryFormats, NamesParseBothWays) {
  for (TrajectoryFormat format :
       {TrajectoryFormat::kTum, TrajectoryFormat::kEuroc, TrajectoryFormat::kKitti}) {
    TrajectoryFormat parsed;
    ASSERT_TRUE(ParseTrajectoryFormat(TrajectoryFormatName(format), &parsed));
    EXPECT_EQ(parsed, format);
  }
  TrajectoryFormat parsed;
  EXPECT_FALSE(ParseTrajectoryFormat("csv", &parsed));
}

}  // namespace
}  // namespace lineloc::core
