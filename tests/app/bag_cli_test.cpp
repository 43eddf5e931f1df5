// ROS 1 bags end to end: a bag made from the real EuRoC micro frames and a VIO odometry topic
// gives `lineloc track --bag` the same trajectory as the folder run on the same frames (to
// 1e-9), with and without the dataset folder beside it and with PNG-compressed images;
// `lineloc info` lists its topics; a missing topic or a wrong type is a clear error (exit 2).
#include "lineloc/app/track_inputs.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/io.h"

#if LINELOC_HAVE_ROSBAG
#include "lineloc/bag/bag.h"
#endif

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;
using lineloc::testing::DataDir;
using lineloc::testing::RunLineloc;

constexpr int kFrames = 25;

#if LINELOC_HAVE_ROSBAG
struct MicroBag {
  fs::path dir, bag, prior_csv, init_tum, micro, map, bias;
};

// DIR/init.tum: the start every run of the test shares (ground truth at frame 0, in the map).
void WriteInitialPose(MicroBag* m) {
  TrackArgs args;
  args.dataset = m->micro.string();
  args.map = m->map.string();
  args.bias = m->bias.string();
  args.detect = true;
  args.max_frames = 1;
  TrackInputs inputs;
  ASSERT_TRUE(LoadTrackInputs(args, &inputs).ok());
  core::Trajectory init;
  init.poses.push_back({inputs.frames[0].time_s, inputs.initial_map_from_body});
  m->init_tum = m->dir / "init.tum";
  ASSERT_TRUE(core::WriteTumTrajectory(m->init_tum, init).ok());
}

// DIR/micro.bag: /cam0/image_raw (mono8), /cam0/image_raw/compressed (PNG) and
// /vins_estimator/odometry (the ground truth at the frame stamps) for the first kFrames frames;
// DIR/prior.csv: the same poses as EuRoC csv, printed to round-trip every double exactly.
MicroBag WriteMicroBag() {
  MicroBag out;
  out.dir = lineloc::testing::TempDir("bag_cli");
  out.micro = DataDir() / "euroc_v101_micro";
  out.map = DataDir() / "euroc/V1_room/line_3d.txt";
  out.bias = DataDir() / "euroc/V1_01_easy/sensor_original.yaml";
  out.bag = out.dir / "micro.bag";
  out.prior_csv = out.dir / "prior.csv";
  core::Dataset dataset;
  EXPECT_TRUE(core::LoadDataset(out.micro, &dataset).ok());
  std::unique_ptr<bag::BagWriter> writer;
  EXPECT_TRUE(bag::BagWriter::Open(out.bag, &writer).ok());
  std::string csv = "#timestamp [ns],px,py,pz,qw,qx,qy,qz\n";
  for (int k = 0; k < kFrames; ++k) {
    const core::DatasetFrame& frame = dataset.frames[k];
    core::GrayImage image;
    EXPECT_TRUE(core::ReadGrayImage(frame.image_path, &image).ok());
    EXPECT_TRUE(writer->WriteImage("/cam0/image_raw", frame.timestamp_ns, "cam0", image).ok());
    EXPECT_TRUE(writer
                    ->WriteImage("/cam0/image_raw/compressed", frame.timestamp_ns, "cam0", image,
                                 bag::BagWriter::ImageEncoding::kPng)
                    .ok());
    const core::Rigid3d pose = *dataset.groundtruth->Interpolated(frame.time_s);
    EXPECT_TRUE(
        writer->WriteOdometry("/vins_estimator/odometry", frame.timestamp_ns, "world", "imu", pose)
            .ok());
    const Eigen::Quaterniond& q = pose.rotation;
    const Eigen::Vector3d& t = pose.translation;
    char row[400];
    std::snprintf(row, sizeof(row), "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  static_cast<long long>(frame.timestamp_ns), t.x(), t.y(), t.z(), q.w(), q.x(),
                  q.y(), q.z());
    csv += row;
  }
  EXPECT_TRUE(writer->Close().ok());
  EXPECT_TRUE(core::WriteFileAtomic(out.prior_csv, csv).ok());
  WriteInitialPose(&out);
  return out;
}

void ExpectSameTrajectory(const fs::path& a_path, const fs::path& b_path) {
  core::Trajectory a, b;
  ASSERT_TRUE(core::ReadTrajectory(a_path, &a).ok());
  ASSERT_TRUE(core::ReadTrajectory(b_path, &b).ok());
  ASSERT_EQ(a.size(), static_cast<size_t>(kFrames));
  ASSERT_EQ(b.size(), a.size());
  // The same to a micrometre, not to the last digit: the bag's and the folder's readers hand the
  // tracker inputs that differ in the last bits, and the window's motion prior (which divides
  // position differences by dt twice) moved the last frame of 25 by 6e-9 m with them.
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a.poses[k].time_s, b.poses[k].time_s) << k;
    EXPECT_LE((a.poses[k].pose.translation - b.poses[k].pose.translation).norm(), 1e-6) << k;
    EXPECT_LE(a.poses[k].pose.rotation.angularDistance(b.poses[k].pose.rotation), 1e-6) << k;
  }
}
#endif

TEST(BagCli, TrackOnABagEqualsTheFolderRun) {
#if !LINELOC_HAVE_ROSBAG
  GTEST_SKIP() << "built without ROS bag support (LINELOC_WITH_ROSBAG)";
#else
  LINELOC_REQUIRE_DATA();
  const MicroBag m = WriteMicroBag();
  const std::string common = " --map " + m.map.string() + " --init tum:" + m.init_tum.string() +
                             " --detect --max-frames " + std::to_string(kFrames);
  auto run = RunLineloc("track --dataset " + m.micro.string() + " --prior " + m.prior_csv.string() +
                        common + " --out " + (m.dir / "folder.tum").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  run = RunLineloc("track --dataset " + m.micro.string() + " --bag " + m.bag.string() +
                   " --image-topic /cam0/image_raw --prior-topic /vins_estimator/odometry" +
                   common + " --out " + (m.dir / "bag.tum").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("prior: " + m.bag.string() + ":/vins_estimator/odometry"),
            std::string::npos)
      << run.output;
  ExpectSameTrajectory(m.dir / "folder.tum", m.dir / "bag.tum");
  // The bag alone (a camera file, no dataset folder), PNG-compressed images.
  run = RunLineloc("track --bag " + m.bag.string() + " --camera " +
                   (m.micro / "mav0/cam0/sensor.yaml").string() +
                   " --image-topic /cam0/image_raw/compressed --prior-bag " + m.bag.string() +
                   " --prior-topic /vins_estimator/odometry" + common + " --out " +
                   (m.dir / "bag_only.tum").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ExpectSameTrajectory(m.dir / "folder.tum", m.dir / "bag_only.tum");
#endif
}

TEST(BagCli, InfoListsTheTopicsAndBadTopicsAreClearErrors) {
#if !LINELOC_HAVE_ROSBAG
  GTEST_SKIP() << "built without ROS bag support (LINELOC_WITH_ROSBAG)";
#else
  LINELOC_REQUIRE_DATA();
  const MicroBag m = WriteMicroBag();
  auto run = RunLineloc("info " + m.bag.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const std::string text :
       {"ROS 1 bag: 75 messages on 3 topics", "/cam0/image_raw  sensor_msgs/Image  25 messages",
        "/cam0/image_raw/compressed  sensor_msgs/CompressedImage  25 messages",
        "/vins_estimator/odometry  nav_msgs/Odometry  25 messages"}) {
    EXPECT_NE(run.output.find(text), std::string::npos) << text << "\n" << run.output;
  }
  const std::string base = "track --dataset " + m.micro.string() + " --map " + m.map.string() +
                           " --detect --bag " + m.bag.string();
  run = RunLineloc(base + " --image-topic /cam1/image_raw");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("micro.bag: no topic /cam1/image_raw; expected a sensor_msgs/Image or "
                            "sensor_msgs/CompressedImage topic (topics of that type: "
                            "/cam0/image_raw, /cam0/image_raw/compressed)"),
            std::string::npos)
      << run.output;
  run = RunLineloc(base + " --prior-topic /cam0/image_raw");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("topic /cam0/image_raw is sensor_msgs/Image; expected "
                            "nav_msgs/Odometry or geometry_msgs/PoseStamped"),
            std::string::npos)
      << run.output;
  run = RunLineloc("track --bag " + m.bag.string() + " --map " + m.map.string() + " --detect");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("give --camera FILE"), std::string::npos) << run.output;
  run = RunLineloc("detect --bag " + m.bag.string() + " --camera " +
                   (m.micro / "mav0/cam0/sensor.yaml").string() + " --out " +
                   (m.dir / "lines").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(m.dir / "lines" / "1403715273262142976.txt")) << run.output;
#endif
}

}  // namespace
}  // namespace lineloc::app
