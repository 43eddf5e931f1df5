// lineloc_bag: bags written with the rosbag API and read back (images in every encoding lineloc
// writes, odometry and stamped poses, the topic summary), and the errors for a missing topic, a
// topic of the wrong type and a file that is not a bag.
#include "lineloc/bag/bag.h"

#include "test_support.h"
#include <gtest/gtest.h>

#include <string>

namespace lineloc::bag {
namespace {

namespace fs = std::filesystem;
constexpr std::int64_t kStart = 1403715273262142976;  // EuRoC V1_01 cam0, first frame
constexpr std::int64_t kPeriod = 50000000;            // 20 Hz

core::GrayImage Pattern(int k) {
  core::GrayImage image;
  image.width = 40;
  image.height = 30;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) image.pixels.push_back((x * 7 + y * 3 + k * 11) % 256);
  }
  return image;
}

core::Rigid3d Pose(int k) {
  return core::Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitZ())),
                       Eigen::Vector3d(0.5 * k, -1.0, 1.25));
}

// /cam0/image_raw (mono8), /cam0/image_bgr (bgr8), /cam0/image_raw/compressed (PNG),
// /vins_estimator/odometry and /pose, 4 messages each.
fs::path WriteTestBag(const std::string& name) {
  const fs::path path = lineloc::testing::TempDir(name) / "test.bag";
  std::unique_ptr<BagWriter> writer;
  EXPECT_TRUE(BagWriter::Open(path, &writer).ok());
  for (int k = 0; k < 4; ++k) {
    const std::int64_t stamp = kStart + k * kPeriod;
    EXPECT_TRUE(writer->WriteImage("/cam0/image_raw", stamp, "cam0", Pattern(k)).ok());
    EXPECT_TRUE(writer
                    ->WriteImage("/cam0/image_bgr", stamp, "cam0", Pattern(k),
                                 BagWriter::ImageEncoding::kBgr8)
                    .ok());
    EXPECT_TRUE(writer
                    ->WriteImage("/cam0/image_raw/compressed", stamp, "cam0", Pattern(k),
                                 BagWriter::ImageEncoding::kPng)
                    .ok());
    EXPECT_TRUE(
        writer->WriteOdometry("/vins_estimator/odometry", stamp, "world", "imu", Pose(k)).ok());
    EXPECT_TRUE(writer->WritePoseStamped("/pose", stamp, "", Pose(k)).ok());
  }
  EXPECT_TRUE(writer->Close().ok());
  return path;
}

TEST(BagIo, InfoListsTopicsTypesCountsAndTimes) {
  const fs::path path = WriteTestBag("bag_info");
  BagInfo info;
  ASSERT_TRUE(ReadBagInfo(path, &info).ok());
  ASSERT_EQ(info.topics.size(), 5u);
  EXPECT_EQ(info.messages, 20u);
  EXPECT_EQ(info.topics[0].topic, "/cam0/image_bgr");
  EXPECT_EQ(info.topics[2].topic, "/cam0/image_raw/compressed");
  EXPECT_EQ(info.topics[2].type, kCompressedImageType);
  EXPECT_EQ(info.topics[4].topic, "/vins_estimator/odometry");
  EXPECT_EQ(info.topics[4].type, kOdometryType);
  EXPECT_EQ(info.topics[4].messages, 4u);
  EXPECT_NEAR(info.start_s, kStart * 1e-9, 1e-6);
  EXPECT_NEAR(info.end_s - info.start_s, 0.15, 1e-6);
}

TEST(BagIo, ImagesOfEveryEncodingReadBackExactly) {
  const fs::path path = WriteTestBag("bag_images");
  for (const char* topic : {"/cam0/image_raw", "/cam0/image_bgr", "/cam0/image_raw/compressed"}) {
    std::unique_ptr<ImageTopic> reader;
    ASSERT_TRUE(ImageTopic::Open(path, topic, &reader).ok()) << topic;
    ASSERT_EQ(reader->stamps_ns().size(), 4u);
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(reader->stamps_ns()[k], kStart + k * kPeriod);
      core::GrayImage image;
      ASSERT_TRUE(reader->Read(k, &image).ok()) << topic << " " << k;
      EXPECT_EQ(image.width, 40);
      EXPECT_EQ(image.height, 30);
      EXPECT_EQ(image.pixels, Pattern(k).pixels) << topic << " " << k;
    }
    core::GrayImage image;
    EXPECT_FALSE(reader->Read(4, &image).ok());
  }
}

TEST(BagIo, OdometryAndPoseStampedReadAsTrajectories) {
  const fs::path path = WriteTestBag("bag_poses");
  for (const char* topic : {"/vins_estimator/odometry", "/pose"}) {
    core::Trajectory trajectory;
    ASSERT_TRUE(ReadBagPoses(path, topic, &trajectory).ok()) << topic;
    ASSERT_EQ(trajectory.size(), 4u);
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(trajectory.poses[k].time_s, static_cast<double>(kStart + k * kPeriod) * 1e-9);
      EXPECT_LT((trajectory.poses[k].pose.translation - Pose(k).translation).norm(), 1e-12);
      EXPECT_LT(trajectory.poses[k].pose.rotation.angularDistance(Pose(k).rotation), 1e-12);
    }
  }
  core::Trajectory odometry, stamped;
  ASSERT_TRUE(ReadBagPoses(path, "/vins_estimator/odometry", &odometry).ok());
  EXPECT_EQ(odometry.target_frame, "world");
  EXPECT_EQ(odometry.source_frame, "imu");
  ASSERT_TRUE(ReadBagPoses(path, "/pose", &stamped).ok());
  EXPECT_EQ(stamped.target_frame, "vio");
}

TEST(BagIo, MissingTopicAndWrongTypeNameTheAlternatives) {
  const fs::path path = WriteTestBag("bag_errors");
  std::unique_ptr<ImageTopic> reader;
  core::Status status = ImageTopic::Open(path, "/cam1/image_raw", &reader);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("no topic /cam1/image_raw"), std::string::npos)
      << status.message();
  EXPECT_NE(status.message().find("/cam0/image_raw/compressed"), std::string::npos)
      << status.message();
  status = ImageTopic::Open(path, "/vins_estimator/odometry", &reader);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("is nav_msgs/Odometry; expected sensor_msgs/Image or "
                                  "sensor_msgs/CompressedImage"),
            std::string::npos)
      << status.message();
  core::Trajectory trajectory;
  status = ReadBagPoses(path, "/cam0/image_raw", &trajectory);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("topics of that type: /pose, /vins_estimator/odometry"),
            std::string::npos)
      << status.message();
}

TEST(BagIo, NotABagAndMissingFileAreErrorsNamingTheFile) {
  const fs::path dir = lineloc::testing::TempDir("bag_not_a_bag");
  const fs::path text = lineloc::testing::WriteFile(dir, "notes.bag", "not a bag\n");
  BagInfo info;
  core::Status status = ReadBagInfo(text, &info);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("notes.bag: not a readable ROS 1 bag"), std::string::npos)
      << status.message();
  status = ReadBagInfo(dir / "missing.bag", &info);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("missing.bag: no such bag file"), std::string::npos)
      << status.message();
}

}  // namespace
}  // namespace lineloc::bag
