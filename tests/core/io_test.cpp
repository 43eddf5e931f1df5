#include "lineloc/core/io.h"

#include "lineloc/core/config.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/sensor_yaml.h"

#include "test_support.h"
#include <gtest/gtest.h>

namespace lineloc::core {
namespace {

using lineloc::testing::DataDir;
using lineloc::testing::TempDir;
using lineloc::testing::WriteFile;

TEST(LineMapIo, ReadsTheRealV1Map) {
  LINELOC_REQUIRE_DATA();
  LineMap map;
  ASSERT_TRUE(ReadLineMap(DataDir() / "euroc/V1_room/line_3d.txt", &map).ok());
  EXPECT_EQ(map.size(), 891u);
  const Eigen::AlignedBox3d box = map.Bounds();
  EXPECT_LT(box.min().x(), -4.0);
  EXPECT_GT(box.max().y(), 4.0);
}

TEST(LineMapIo, RoundTrip) {
  const auto dir = TempDir("linemap_roundtrip");
  LineMap map;
  map.segments.push_back({{1.5, -2.25, 3}, {4, 5.125, -6}});
  ASSERT_TRUE(WriteLineMap(dir / "map.txt", map).ok());
  LineMap back;
  ASSERT_TRUE(ReadLineMap(dir / "map.txt", &back).ok());
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(back.segments[0].p2.isApprox(map.segments[0].p2));
}

struct BrokenCase {
  const char* content;
  const char* expected_message;
};

TEST(LineMapIo, ReportsFileLineAndExpectation) {
  const auto dir = TempDir("linemap_broken");
  const BrokenCase cases[] = {
      {"1 2 3 4 5 6\n1 2 3 4 5\n", "bad.txt:2: expected 6 numbers, got 5"},
      {"1 2 3 4 5 6\n\n# c\n1 2 3 nan 5 6\n",
       "bad.txt:4: field 4 is 'nan', expected a finite number"},
      {"1 2 3 4 5 inf\n", "bad.txt:1: field 6 is 'inf'"},
      {"1 2 3 4 5 6 7\n", "bad.txt:1: expected 6 numbers, got 7"},
      {"", "bad.txt: no line segments"},
      {"1 2 x 4 5 6\n", "field 3 is 'x'"},
  };
  for (const BrokenCase& c : cases) {
    const auto path = WriteFile(dir, "bad.txt", c.content);
    LineMap map;
    const Status status = ReadLineMap(path, &map);
    EXPECT_FALSE(status.ok());
    EXPECT_NE(status.message().find(c.expected_message), std::string::npos) << status.message();
  }
  LineMap map;
  EXPECT_EQ(ReadLineMap(dir / "missing.txt", &map).code(), Status::Code::kNotFound);
}

TEST(Lines2dIo, RoundTripAndEmpty) {
  const auto dir = TempDir("lines2d");
  std::vector<Segment2d> lines = {{{1, 2}, {3, 4}}, {{10.5, 20.25}, {30, 40}}};
  ASSERT_TRUE(WriteLines2d(dir / "f.txt", lines).ok());
  std::vector<Segment2d> back;
  ASSERT_TRUE(ReadLines2d(dir / "f.txt", &back).ok());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(back[1].p1.isApprox(lines[1].p1));
  ASSERT_TRUE(ReadLines2d(WriteFile(dir, "empty.txt", ""), &back).ok());
  EXPECT_TRUE(back.empty());
  const Status bad = ReadLines2d(WriteFile(dir, "bad.txt", "1 2 3\n"), &back);
  EXPECT_NE(bad.message().find("bad.txt:1: expected 4 numbers, got 3"), std::string::npos);
}

TEST(TrajectoryIo, TumRoundTripKeepsFrames) {
  const auto dir = TempDir("tum");
  Trajectory t;
  t.target_frame = "map";
  t.source_frame = "body";
  t.poses.push_back({1.5, Rigid3d(QuaternionFromAxisAngle({0.1, 0.2, 0.3}), {1, 2, 3})});
  t.poses.push_back({1.6, Rigid3d(QuaternionFromAxisAngle({0.1, 0.2, 0.4}), {1, 2, 4})});
  ASSERT_TRUE(WriteTumTrajectory(dir / "t.tum", t).ok());
  Trajectory back;
  ASSERT_TRUE(ReadTumTrajectory(dir / "t.tum", &back).ok());
  EXPECT_EQ(back.target_frame, "map");
  EXPECT_EQ(back.source_frame, "body");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR(back.poses[1].time_s, 1.6, 1e-9);
  EXPECT_LT(RotationDistanceDeg(back.poses[0].pose, t.poses[0].pose), 1e-6);
  std::string text;
  ASSERT_TRUE(ReadFileToString(dir / "t.tum", &text).ok());
  EXPECT_EQ(text.rfind("# body in map:", 0), 0u);
  EXPECT_EQ(text.find(" \n"), std::string::npos) << "no trailing delimiter";
}

TEST(TrajectoryIo, RejectsUnsortedAndBadQuaternions) {
  const auto dir = TempDir("tum_bad");
  Trajectory t;
  Status s = ReadTumTrajectory(WriteFile(dir, "a.tum", "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n"), &t);
  EXPECT_NE(s.message().find("a.tum:2: timestamp"), std::string::npos) << s.message();
  s = ReadTumTrajectory(WriteFile(dir, "b.tum", "1 0 0 0 0 0 0 0\n"), &t);
  EXPECT_NE(s.message().find("unit quaternion"), std::string::npos) << s.message();
  s = ReadTumTrajectory(WriteFile(dir, "c.tum", "# only a header\n"), &t);
  EXPECT_NE(s.message().find("no poses"), std::string::npos) << s.message();
  s = ReadEurocGroundTruth(WriteFile(dir, "d.csv", "#h\n1403715273262142976,1,2\n"), &t);
  EXPECT_NE(s.message().find("d.csv:2: expected 8 or more numbers, got 3"), std::string::npos)
      << s.message();
}

TEST(TrajectoryIo, ReadsRealGroundTruthBothLayouts) {
  LINELOC_REQUIRE_DATA();
  Trajectory gt;
  ASSERT_TRUE(ReadTrajectory(DataDir() / "euroc/V1_01_easy/groundtruth_vicon2gt.csv", &gt).ok());
  EXPECT_EQ(gt.size(), 2895u);
  EXPECT_NEAR(gt.poses[0].time_s, 1403715273.262143, 1e-5);
  EXPECT_NEAR(gt.poses[0].pose.translation.x(), 0.878895, 1e-9);
  EXPECT_NEAR(gt.poses[0].pose.rotation.w(), 0.069433, 1e-6);
  Trajectory tum;
  ASSERT_TRUE(ReadTrajectory(DataDir() / "euroc/V1_01_easy/groundtruth_original.tum", &tum).ok());
  EXPECT_GT(tum.size(), 1000u);
  Trajectory v102;
  ASSERT_TRUE(ReadTrajectory(DataDir() / "euroc/V1_02_medium/groundtruth.csv", &v102).ok());
  EXPECT_GT(v102.PathLength(), 10.0);
}

TEST(SensorYaml, ReadsKalibrAndPaperFiles) {
  LINELOC_REQUIRE_DATA();
  CameraCalibration kalibr;
  ASSERT_TRUE(ReadKalibrCamera(DataDir() / "euroc/cam0_sensor.yaml", &kalibr).ok());
  EXPECT_EQ(kalibr.camera.width, 752);
  EXPECT_NEAR(kalibr.camera.fx, 458.654, 1e-9);
  EXPECT_EQ(kalibr.camera.distortion, DistortionModel::kRadTan);
  EXPECT_NEAR(kalibr.body_from_cam.translation.y(), -0.064676986768, 1e-12);

  CameraCalibration paper;
  PaperSettings settings;
  ASSERT_TRUE(
      ReadPaperSensorYaml(DataDir() / "euroc/V1_01_easy/sensor_original.yaml", &paper, &settings)
          .ok());
  EXPECT_NEAR(paper.camera.fx, 461.6, 1e-9);
  EXPECT_NEAR(settings.threshold_px, 35.0, 1e-12);
  EXPECT_NEAR(settings.lamda_rad, 0.1745, 1e-12);
  EXPECT_EQ(settings.iterations, 1);
  EXPECT_NEAR(settings.map_from_gt_world.translation.x(), 0.2072, 1e-12);
  EXPECT_LT(RotationDistanceDeg(paper.body_from_cam, kalibr.body_from_cam), 1e-6);

  CameraCalibration corridors;
  ASSERT_TRUE(ReadCameraCalibration(DataDir() / "corridors/realsense.yaml", &corridors).ok());
  EXPECT_EQ(corridors.camera.width, 640);
}

TEST(SensorYaml, UnknownKeysAndBadValuesAreReported) {
  const auto dir = TempDir("yaml_bad");
  const std::string good =
      "resolution: [752, 480]\nintrinsics: [458, 457, 367, 248]\n"
      "distortion_model: radial-tangential\ndistortion_coefficients: [-0.28, 0.07, 0.0, 0.0]\n"
      "T_BS: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n";
  CameraCalibration c;
  ASSERT_TRUE(ReadKalibrCamera(WriteFile(dir, "ok.yaml", good), &c).ok());
  Status s = ReadKalibrCamera(WriteFile(dir, "unk.yaml", good + "intrinsic: [1, 2]\n"), &c);
  EXPECT_NE(s.message().find("unk.yaml:6: unknown key 'intrinsic'"), std::string::npos)
      << s.message();
  s = ReadKalibrCamera(
      WriteFile(dir, "short.yaml", "resolution: [752, 480]\nintrinsics: [1, 2, 3]\n"), &c);
  EXPECT_NE(s.message().find("'intrinsics' must be a list of 4 numbers"), std::string::npos)
      << s.message();
  s = ReadKalibrCamera(
      WriteFile(dir, "neg.yaml",
                "resolution: [752, 480]\nintrinsics: [-1, 2, 3, 4]\nT_BS: [1, 0, 0, 0, 0, 1, 0, "
                "0, 0, 0, 1, 0, 0, 0, 0, 1]\n"),
      &c);
  EXPECT_NE(s.message().find("focal"), std::string::npos) << s.message();
  s = ReadKalibrCamera(WriteFile(dir, "syntax.yaml", "resolution: [752, 480\nintrinsics: 1\n"), &c);
  EXPECT_NE(s.message().find("invalid YAML"), std::string::npos) << s.message();
}

TEST(Dataset, ReadsTheMicroEuroc) {
  LINELOC_REQUIRE_DATA();
  Dataset d;
  const Status s = LoadDataset(DataDir() / "euroc_v101_micro", &d);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(d.frames.size(), 95u);
  EXPECT_EQ(d.camera().width, 752);
  EXPECT_EQ(d.camera().height, 480);
  ASSERT_TRUE(d.groundtruth.has_value());
  EXPECT_TRUE(d.groundtruth->AtOrBefore(d.frames[40].time_s).has_value());
}

TEST(Dataset, MissingImagesAndNonMonotonicStampsAreReported) {
  const auto dir = TempDir("dataset_bad");
  WriteFile(dir, "mav0/cam0/sensor.yaml",
            "resolution: [752, 480]\nintrinsics: [458, 457, 367, 248]\n"
            "T_BS: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n");
  WriteFile(dir, "mav0/cam0/data/100.png", "x");
  WriteFile(dir, "mav0/cam0/data.csv", "#timestamp [ns],filename\n100,100.png\n200,200.png\n");
  Dataset d;
  Status s = LoadDataset(dir, &d);
  EXPECT_NE(s.message().find("data.csv:3: names"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("does not exist"), std::string::npos) << s.message();
  WriteFile(dir, "mav0/cam0/data.csv", "#timestamp [ns],filename\n100,100.png\n50,100.png\n");
  s = LoadDataset(dir, &d);
  EXPECT_NE(s.message().find("data.csv:3: timestamp 50 is not after"), std::string::npos)
      << s.message();
  s = LoadDataset(dir / "nothing", &d);
  EXPECT_FALSE(s.ok());
  WriteFile(dir, "mav0/cam0/data.csv", "#timestamp [ns],filename\n");
  s = LoadDataset(dir, &d);
  EXPECT_NE(s.message().find("no frames"), std::string::npos) << s.message();
}

TEST(Config, DumpLoadsBackAndUnknownKeysFail) {
  const auto dir = TempDir("config");
  LinelocConfig config;
  const std::string dump = DumpSections(config.Sections());
  EXPECT_NE(dump.find("check_images_exist: true"), std::string::npos) << dump;
  LinelocConfig loaded;
  ASSERT_TRUE(loaded.Load(WriteFile(dir, "dump.yaml", dump)).ok());
  ASSERT_TRUE(
      loaded.Load(WriteFile(dir, "set.yaml", "dataset:\n  check_images_exist: false\n")).ok());
  EXPECT_FALSE(loaded.dataset.check_images_exist);
  Status s = loaded.Load(WriteFile(dir, "unk.yaml", "dataset:\n  check_image_exist: false\n"));
  EXPECT_NE(s.message().find("unk.yaml:2: unknown key 'check_image_exist'"), std::string::npos)
      << s.message();
  s = loaded.Load(WriteFile(dir, "sec.yaml", "datasets:\n  check_images_exist: false\n"));
  EXPECT_NE(s.message().find("sec.yaml:1: unknown key 'datasets'"), std::string::npos)
      << s.message();
  s = loaded.Load(WriteFile(dir, "type.yaml", "dataset:\n  check_images_exist: maybe\n"));
  EXPECT_NE(s.message().find("type.yaml:2: dataset.check_images_exist must be true or false"),
            std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace lineloc::core
