// `lineloc synth` end to end: the folder it writes is read as it is by info, extract-lines and
// track --detector fld (the whole chain: images -> detected lines -> tracking with the prior);
// deterministic per seed; bad options exit 2.
#include "lineloc/core/extraction/line_extraction.h"
#include "lineloc/core/io.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;
using lineloc::testing::RunLineloc;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// "translation RMSE vs ground truth (...): 0.0183 m" from `lineloc track`.
double TrackedRmse(const std::string& output) {
  const size_t at = output.find("translation RMSE vs ground truth");
  if (at == std::string::npos) return 1e9;
  return std::atof(output.c_str() + output.find("): ", at) + 3);
}

TEST(CliSynth, AFolderThatInfoExtractAndTrackReadAsItIs) {
  const fs::path dir = lineloc::testing::TempDir("cli_synth");
  const std::string out = (dir / "office").string();
  const auto synth = RunLineloc("synth --out " + out + " --scene office --frames 40 --seed 2");
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  for (const char* file :
       {"mav0/cam0/data.csv", "mav0/cam0/sensor.yaml", "mav0/cam0/data/1000000000.png",
        "mav0/state_groundtruth_estimate0/data.csv", "groundtruth.tum", "prior.tum",
        "true_lines.txt", "scan.ply", "synth.yaml"}) {
    EXPECT_TRUE(fs::exists(fs::path(out) / file)) << file;
  }
  const auto info = RunLineloc("info " + out + " " + out + "/scan.ply " + out + "/true_lines.txt");
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("40 frames of 752x480"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("radial-tangential"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("point cloud:"), std::string::npos) << info.output;

  const auto extract =
      RunLineloc("extract-lines --quiet --cloud " + out + "/scan.ply --out " + out + "/map.txt");
  ASSERT_EQ(extract.exit_code, 0) << extract.output;
  core::LineMap extracted, truth;
  ASSERT_TRUE(core::ReadLineMap(out + "/map.txt", &extracted).ok());
  ASSERT_TRUE(core::ReadLineMap(out + "/true_lines.txt", &truth).ok());
  const core::LineMapAccuracy accuracy = core::EvaluateLineMap(extracted, truth);
  EXPECT_GT(accuracy.recall, 0.6) << accuracy.recall;
  EXPECT_GT(accuracy.precision, 0.6) << accuracy.precision;

  // The prior (dataset's prior.tum) drifts; tracking on detected lines must do better, with the
  // true edges and with the extracted map.
  for (const std::string map : {"true_lines.txt", "map.txt"}) {
    const auto track = RunLineloc("track --dataset " + out + " --map " + out + "/" + map +
                                  " --detector fld --out " + out + "/tracked.tum");
    ASSERT_EQ(track.exit_code, 0) << track.output;
    EXPECT_LT(TrackedRmse(track.output), 0.05) << map << "\n" << track.output;
  }
}

// "prior ATE 0.0301 m (unaligned)" from `lineloc synth`.
double PriorAte(const std::string& output) {
  const size_t at = output.find("prior ATE ");
  return at == std::string::npos ? -1.0 : std::atof(output.c_str() + at + 10);
}

// The whole chain on a seed the extractor and tracker were not tuned on, as the README runs it:
// synth -> extract-lines with the scanner's viewpoints -> track --detector fld with the extracted
// map and the dataset's prior. A 12 s flight at --supersample 1 keeps it to a minute of CPU; the
// goals of issue 14 (docs/synth.md) are measured on 90 s flights by `lineloc-bench e2e`.
TEST(CliSynth, EndToEndWithTheExtractedMapOnAnUnseenSeed) {
  const fs::path dir = lineloc::testing::TempDir("cli_synth_e2e");
  const std::string out = (dir / "office").string();
  const auto synth =
      RunLineloc("synth --out " + out + " --scene office --frames 240 --supersample 1 --seed 7");
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  const auto extract =
      RunLineloc("extract-lines --quiet --cloud " + out + "/scan.ply" + " --viewpoints " + out +
                 "/scan_viewpoints.txt --out " + out + "/map.txt");
  ASSERT_EQ(extract.exit_code, 0) << extract.output;
  core::LineMap extracted, truth, scanned;
  ASSERT_TRUE(core::ReadLineMap(out + "/map.txt", &extracted).ok());
  ASSERT_TRUE(core::ReadLineMap(out + "/true_lines.txt", &truth).ok());
  ASSERT_TRUE(core::ReadLineMap(out + "/scanned_lines.txt", &scanned).ok());
  // Issue 14's extraction goal: recall (of what the scanner saw) and precision >= 0.9.
  EXPECT_GE(core::EvaluateLineMap(extracted, scanned).recall, 0.9);
  EXPECT_GE(core::EvaluateLineMap(extracted, truth).precision, 0.9);

  const auto track = RunLineloc("track --dataset " + out + " --map " + out +
                                "/map.txt --detector fld --out " + out + "/tracked.tum");
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const double prior = PriorAte(synth.output), tracked = TrackedRmse(track.output);
  ASSERT_GT(prior, 0.0) << synth.output;
  EXPECT_LE(tracked, 0.03) << track.output;
  EXPECT_LE(tracked, 0.5 * prior) << "prior " << prior << "\n" << track.output;
}

TEST(CliSynth, DeterministicPerSeed) {
  const fs::path dir = lineloc::testing::TempDir("cli_synth_seed");
  for (const char* run : {"a", "b"}) {
    const auto synth = RunLineloc("synth --out " + (dir / run).string() +
                                  " --scene corridor --frames 2 --scan-step-deg 2 --seed 5");
    ASSERT_EQ(synth.exit_code, 0) << synth.output;
  }
  const auto other = RunLineloc("synth --out " + (dir / "c").string() +
                                " --scene corridor --frames 2 --scan-step-deg 2 --seed 6");
  ASSERT_EQ(other.exit_code, 0) << other.output;
  const std::string frame = "mav0/cam0/data/1050000000.png";
  EXPECT_EQ(ReadBytes(dir / "a" / frame), ReadBytes(dir / "b" / frame));
  EXPECT_EQ(ReadBytes(dir / "a" / "scan.ply"), ReadBytes(dir / "b" / "scan.ply"));
  EXPECT_NE(ReadBytes(dir / "a" / frame), ReadBytes(dir / "c" / frame));
}

// --bag-out: the same sequence as a ROS 1 bag (images + the prior as odometry); tracking the bag
// gives the folder run's trajectory.
TEST(CliSynth, BagOutReplaysAsTheFolder) {
#if !LINELOC_HAVE_ROSBAG
  GTEST_SKIP() << "built without ROS bag support (LINELOC_WITH_ROSBAG)";
#else
  const fs::path dir = lineloc::testing::TempDir("cli_synth_bag");
  const std::string out = (dir / "seq").string(), bag = (dir / "seq.bag").string();
  const auto synth = RunLineloc("synth --out " + out + " --scene room --frames 8 --seed 3" +
                                " --scan-step-deg 0 --supersample 1 --bag-out " + bag);
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  EXPECT_FALSE(fs::exists(bag + ".partial"));
  const auto info = RunLineloc("info " + bag);
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("/cam0/image_raw"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("/vins_estimator/odometry"), std::string::npos) << info.output;
  const std::string common = " --map " + out + "/true_lines.txt --detector fld --out ";
  auto run = RunLineloc("track --dataset " + out + common + (dir / "folder.tum").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  run = RunLineloc("track --dataset " + out + " --bag " + bag +
                   " --image-topic /cam0/image_raw --prior-topic /vins_estimator/odometry" +
                   common + (dir / "bag.tum").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  core::Trajectory a, b;
  ASSERT_TRUE(core::ReadTrajectory(dir / "folder.tum", &a).ok());
  ASSERT_TRUE(core::ReadTrajectory(dir / "bag.tum", &b).ok());
  ASSERT_EQ(a.size(), 8u);
  ASSERT_EQ(b.size(), a.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_NEAR(a.poses[k].time_s, b.poses[k].time_s, 1e-9) << k;
    EXPECT_LE((a.poses[k].pose.translation - b.poses[k].pose.translation).norm(), 1e-6) << k;
  }
#endif
}

TEST(CliSynth, BadOptionsExitWithTwo) {
  const fs::path dir = lineloc::testing::TempDir("cli_synth_bad");
  const auto scene = RunLineloc("synth --out " + (dir / "x").string() + " --scene garage");
  EXPECT_EQ(scene.exit_code, 2);
  EXPECT_NE(scene.output.find("office, room, corridor"), std::string::npos) << scene.output;
  const auto frames = RunLineloc("synth --out " + (dir / "x").string() + " --frames 0");
  EXPECT_EQ(frames.exit_code, 2);
  EXPECT_NE(frames.output.find("frames must be in [1, 100000]"), std::string::npos)
      << frames.output;
  EXPECT_EQ(RunLineloc("synth --scene room").exit_code, 2);  // --out is required
}

}  // namespace
}  // namespace lineloc::app
