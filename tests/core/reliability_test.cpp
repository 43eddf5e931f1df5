// Issue 15: every reproducible crash, hang, memory bomb and silently accepted input of the
// reliability review is a test here whose input is the repro; each must end in a clear error
// (file, line, expectation) within bounded time and memory.
#include "lineloc/core/config.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/io.h"
#include "lineloc/core/limits.h"
#include "lineloc/core/output.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/sensor_yaml.h"

#include "euroc_camera.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace lineloc::core {
namespace {

namespace fs = std::filesystem;
using lineloc::testing::TempDir;
using lineloc::testing::WriteFile;

#define EXPECT_ERROR_WITH(status, text)                                    \
  do {                                                                     \
    const Status s_ = (status);                                            \
    EXPECT_FALSE(s_.ok());                                                 \
    EXPECT_NE(s_.message().find(text), std::string::npos) << s_.message(); \
  } while (false)

std::string PlyHeader(const std::string& count, const std::string& format = "ascii") {
  return "ply\nformat " + format + " 1.0\nelement vertex " + count +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

TEST(ReliabilityPly, HugeOrMalformedVertexCountsAreErrorsNotAllocations) {
  const fs::path dir = TempDir("rel_ply");
  PointCloud cloud;
  // Were SIGABRT (bad_alloc / length_error) in extract-lines.
  EXPECT_ERROR_WITH(
      ReadPointCloud(WriteFile(dir, "a.ply", PlyHeader("4000000000", "binary_little_endian")),
                     &cloud),
      "element count 4000000000 is over the limit");
  EXPECT_ERROR_WITH(
      ReadPointCloud(WriteFile(dir, "b.ply", PlyHeader("99999999999999999999999")), &cloud),
      "a whole number");
  // Was read as 3 vertices.
  EXPECT_ERROR_WITH(
      ReadPointCloud(WriteFile(dir, "c.ply", PlyHeader("3e4") + "0 0 0\n1 1 1\n2 2 2\n"), &cloud),
      "'3e4'");
  // A valid one still reads.
  ASSERT_TRUE(
      ReadPointCloud(WriteFile(dir, "ok.ply", PlyHeader("2") + "0 0 0\n1 2 3\n"), &cloud).ok());
  EXPECT_EQ(cloud.size(), 2u);
  EXPECT_ERROR_WITH(
      ReadPointCloud(WriteFile(dir, "row.ply", PlyHeader("2") + "0 0 0 7\n1 2 3\n"), &cloud),
      "expected 3 vertex values, got 4");
}

std::string Pcd(const std::string& size, const std::string& count, const std::string& data,
                int points = 2) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE " + size + "\nTYPE F F F\nCOUNT " + count +
         "\nWIDTH " + std::to_string(points) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(points) + "\nDATA " + data + "\n";
}

TEST(ReliabilityPcd, BadSizesCountsAndRowsAreErrors) {
  const fs::path dir = TempDir("rel_pcd");
  PointCloud cloud;
  // Were SIGSEGV inside PCL's PCDReader::readBody*.
  EXPECT_ERROR_WITH(
      ReadPointCloud(WriteFile(dir, "s.pcd", Pcd("-1 4 4", "1 1 1", "ascii") + "0 0 0\n1 1 1\n"),
                     &cloud),
      "s.pcd:4: SIZE of field 'x' is -1");  // the SIZE line, not the DATA line
  EXPECT_ERROR_WITH(
      ReadPointCloud(WriteFile(dir, "c.pcd", Pcd("4 4 4", "-1 1 1", "ascii") + "0 0 0\n1 1 1\n"),
                     &cloud),
      "c.pcd:6: COUNT of field 'x' is -1");
  std::string points = Pcd("4 4 4", "1 1 1", "ascii") + "0 0 0\n1 1 1\n";
  points.replace(points.find("POINTS 2"), 8, "POINTS 3");
  EXPECT_ERROR_WITH(ReadPointCloud(WriteFile(dir, "p.pcd", points), &cloud),
                    "p.pcd:10: POINTS != WIDTH * HEIGHT");
  // ascii rows with 2 or 5 values were accepted (columns shifted).
  EXPECT_ERROR_WITH(
      ReadPointCloud(WriteFile(dir, "r2.pcd", Pcd("4 4 4", "1 1 1", "ascii") + "0 0\n1 1 1\n"),
                     &cloud),
      "r2.pcd:12: expected 3 values");
  EXPECT_ERROR_WITH(
      ReadPointCloud(
          WriteFile(dir, "r5.pcd", Pcd("4 4 4", "1 1 1", "ascii") + "0 0 0\n1 1 1 1 1\n"), &cloud),
      "r5.pcd:13: expected 3 values");
  ASSERT_TRUE(
      ReadPointCloud(WriteFile(dir, "ok.pcd", Pcd("4 4 4", "1 1 1", "ascii") + "0 0 0\n1 1 1\n"),
                     &cloud)
          .ok());
  EXPECT_EQ(cloud.size(), 2u);
}

TEST(ReliabilityPcd, TinyCompressedFileCannotAskForGigabytes) {
  // 291 bytes that asked PCL for 8.5 GB: a header of 400 million points, 8 bytes of LZF sizes.
  const fs::path dir = TempDir("rel_pcd_lzf");
  std::string text = Pcd("4 4 4", "1 1 1", "binary_compressed", 400000000);
  const unsigned int compressed = 20, uncompressed = 0xffffffffu;
  for (unsigned int v : {compressed, uncompressed}) {
    for (int b = 0; b < 4; ++b) text += static_cast<char>((v >> (8 * b)) & 0xff);
  }
  text += std::string(20, '\x01');
  PointCloud cloud;
  EXPECT_ERROR_WITH(ReadPointCloud(WriteFile(dir, "bomb.pcd", text), &cloud), "binary_compressed");
}

TEST(ReliabilityCamera, HugeResolutionAndBadExtrinsicsAreErrors) {
  const fs::path dir = TempDir("rel_camera");
  const std::string intrinsics =
      "intrinsics: [458, 457, 367, 248]\ndistortion_model: radial-tangential\n"
      "distortion_coefficients: [-0.28, 0.07, 0.0, 0.0]\n";
  const std::string identity = "T_BS: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n";
  CameraCalibration c;
  // Was SIGABRT (cv::Exception) in detect --undistortion image.
  EXPECT_ERROR_WITH(
      ReadKalibrCamera(
          WriteFile(dir, "big.yaml", "resolution: [100000, 100000]\n" + intrinsics + identity), &c),
      "big.yaml:1: resolution must be two whole numbers in 1..16384");
  // T_BS missing was the identity; zero, scaled and mirrored rotations were "orthonormalised".
  EXPECT_ERROR_WITH(
      ReadKalibrCamera(WriteFile(dir, "none.yaml", "resolution: [752, 480]\n" + intrinsics), &c),
      "missing key 'T_BS'");
  for (const char* bad : {"T_BS: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1]\n",
                          "T_BS: [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1]\n",
                          "T_BS: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1]\n"}) {
    EXPECT_ERROR_WITH(
        ReadKalibrCamera(WriteFile(dir, "rot.yaml", "resolution: [752, 480]\n" + intrinsics + bad),
                         &c),
        "rot.yaml:5: 'T_BS' is not a rotation");
  }
  ASSERT_TRUE(ReadKalibrCamera(
                  WriteFile(dir, "ok.yaml", "resolution: [752, 480]\n" + intrinsics + identity), &c)
                  .ok());
}

TEST(ReliabilityCamera, PaperYamlWithKeysMissingIsAnError) {
  const fs::path dir = TempDir("rel_paper");
  const std::string head =
      "width: 752\nheight: 480\nprojection_parameters:\n  fx: 460\n  fy: 460\n  cx: 363\n  cy: "
      "248\n";
  const std::string dist = "distortion_parameters:\n  k1: 0\n  k2: 0\n  p1: 0\n  p2: 0\n";
  const std::string ext =
      "extrinsicRotation: [1, 0, 0, 0, 1, 0, 0, 0, 1]\nextrinsicTranslation: [0, 0, 0]\n";
  CameraCalibration c;
  PaperSettings settings;
  EXPECT_ERROR_WITH(ReadPaperSensorYaml(WriteFile(dir, "a.yaml", head + ext), &c, nullptr),
                    "missing key 'distortion_parameters'");
  EXPECT_ERROR_WITH(ReadPaperSensorYaml(WriteFile(dir, "b.yaml", head + dist), &c, nullptr),
                    "missing key 'extrinsicRotation'");
  EXPECT_ERROR_WITH(ReadPaperSensorYaml(WriteFile(dir, "c.yaml", head + dist + ext), &c, &settings),
                    "missing key 'initialRotation'");
  ASSERT_TRUE(ReadPaperSensorYaml(WriteFile(dir, "d.yaml", head + dist + ext), &c, nullptr).ok());
  // A rotation with det -1 was turned into a 90 degree rotation.
  EXPECT_ERROR_WITH(
      ReadPaperSensorYaml(WriteFile(dir, "e.yaml",
                                    head + dist +
                                        "extrinsicRotation: [0, 1, 0, 1, 0, 0, 0, 0, 1]\n"
                                        "extrinsicTranslation: [0, 0, 0]\n"),
                          &c, nullptr),
      "'extrinsicRotation' is not a rotation");
}

TEST(ReliabilityText, EmptyCsvFieldsZeroSegmentsAndDevicesAreErrors) {
  const fs::path dir = TempDir("rel_text");
  Trajectory t;
  // An empty field shifted the columns (path 4.49 -> 8.44 m, exit 0).
  EXPECT_ERROR_WITH(ReadTrajectory(WriteFile(dir, "gt.csv",
                                             "#t,px,py,pz,qw,qx,qy,qz\n"
                                             "1403715273262142976,1,2,3,1,0,0,0\n"
                                             "1403715273272142976,1,,3,1,0,0,0,0\n"),
                                   &t),
                    "gt.csv:3: field 3 is empty");
  LineMap map;
  EXPECT_ERROR_WITH(ReadLineMap(WriteFile(dir, "map.txt", "0 0 0 1 0 0\n2 2 2 2 2 2\n"), &map),
                    "map.txt:2: the segment has zero length");
  // /dev/zero grew without end.
  EXPECT_ERROR_WITH(ReadLineMap("/dev/zero", &map), "not a regular file");
  EXPECT_ERROR_WITH(ReadTrajectory("/dev/zero", &t), "not a regular file");
  std::string text;
  EXPECT_ERROR_WITH(ReadFileToString("/dev/zero", &text), "not a regular file");
  // A file without newlines is read a bounded line at a time.
  std::ofstream(dir / "long.txt") << std::string(limits::kMaxLineBytes + 10, '1');
  EXPECT_ERROR_WITH(ReadLineMap(dir / "long.txt", &map), "long.txt:1: line longer than");
}

TEST(ReliabilityPairs, BadLineIdsAreErrors) {
  const fs::path dir = TempDir("rel_pairs");
  auto pairs = [](const std::string& id) {
    std::string text = "{\"format\": \"lineloc-pairs-1\", \"pairs\": [";
    for (int i = 0; i < 4; ++i) {
      text += std::string(i ? ", " : "") + "{\"map_point\": [" + std::to_string(i) +
              ", 0, 1], \"pixel\": [" + std::to_string(10 * i) + ", 5], \"map_line_id\": " + id +
              "}";
    }
    return text + "]}";
  };
  PointPairSet set;
  EXPECT_ERROR_WITH(ReadPointPairs(WriteFile(dir, "f.json", pairs("1.5")), &set), "map_line_id");
  EXPECT_ERROR_WITH(ReadPointPairs(WriteFile(dir, "n.json", pairs("-2")), &set), "map_line_id");
  ASSERT_TRUE(ReadPointPairs(WriteFile(dir, "u.json", pairs("-1")), &set).ok());  // unknown
  ASSERT_TRUE(ReadPointPairs(WriteFile(dir, "big.json", pairs("7")), &set).ok());
  LineMap map;
  map.segments.emplace_back(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(4, 0, 1));
  EXPECT_ERROR_WITH(CheckPairsAgainstMap(set, map, "big.json", PnpOptions()),
                    "names map line 7 but the map has 1 lines");
}

TEST(ReliabilityDataset, ImagePathsStayInsideTheDatasetUnlessAsked) {
  const fs::path dir = TempDir("rel_dataset");
  CameraCalibration calibration;
  calibration.camera.width = 752;
  calibration.camera.height = 480;
  calibration.camera.fx = calibration.camera.fy = 450;
  calibration.camera.cx = 376;
  calibration.camera.cy = 240;
  fs::create_directories(dir / "mav0/cam0/data");
  ASSERT_TRUE(WriteKalibrCamera(dir / "mav0/cam0/sensor.yaml", calibration).ok());
  DatasetLoadOptions options;
  options.check_images_exist = false;
  Dataset d;
  for (const char* name : {"/etc/passwd", "../../secret.png", "a/../../b.png"}) {
    WriteFile(dir, "mav0/cam0/data.csv", std::string("#t,f\n100,") + name + "\n");
    EXPECT_ERROR_WITH(LoadDataset(dir, &d, options), "data.csv:2: names");
    EXPECT_ERROR_WITH(LoadDataset(dir, &d, options), "outside");
  }
  WriteFile(dir, "mav0/cam0/data.csv", "#t,f\n100,/etc/passwd\n200,sub/../200.png\n");
  options.allow_paths_outside = true;
  ASSERT_TRUE(LoadDataset(dir, &d, options).ok());
  EXPECT_EQ(fs::path(d.frames[0].image_path), fs::path("/etc/passwd"));
  WriteFile(dir, "mav0/cam0/data.csv", "#t,f\n100,,\n");
  EXPECT_ERROR_WITH(LoadDataset(dir, &d, options), "data.csv:2: field 2 is empty");
}

TEST(ReliabilityConfig, OutOfRangeValuesNameFileAndLine) {
  const fs::path dir = TempDir("rel_config");
  LinelocConfig config;
  // fixed_step 1e-9 made 5 frames take 125 s; window 1e9 and threads 10000 were accepted.
  EXPECT_ERROR_WITH(config.Load(WriteFile(
                        dir, "a.yaml", "visibility:\n  near_plane_m: 0.2\n  fixed_step: 1e-9\n")),
                    "a.yaml:3: visibility: fixed_step must be in [0.001, 1]");
  EXPECT_ERROR_WITH(config.Load(WriteFile(dir, "b.yaml", "tracker:\n  window_size: 1000000000\n")),
                    "b.yaml:2: tracker: window_size must be in [0, 1000]");
  EXPECT_ERROR_WITH(
      config.Load(WriteFile(dir, "c.yaml",
                            "matcher:\n  max_pairs: 10\noptimizer:\n  num_threads: 10000\n")),
      "c.yaml:4: optimizer: num_threads must be in [1, 256]");
  EXPECT_ERROR_WITH(config.Load(WriteFile(dir, "d.yaml", "extraction:\n  num_threads: 10000\n")),
                    "d.yaml:2:");
}

TEST(ReliabilityWriter, FailedWriteKeepsTheOldFileAndLeavesNoTemp) {
  const fs::path dir = TempDir("rel_writer");
  const fs::path path = dir / "out.txt";
  ASSERT_TRUE(WriteFileAtomic(path, "old\n").ok());
  ASSERT_TRUE(WriteFileAtomic(path, "new\n").ok());
  std::string text;
  ASSERT_TRUE(ReadFileToString(path, &text).ok());
  EXPECT_EQ(text, "new\n");
  // The temp file is written in full, then the rename fails (the target is a folder that is not
  // empty): an I/O error, the target untouched and the temp file removed.
  fs::create_directories(dir / "busy" / "inside");
  const Status failed = WriteFileAtomic(dir / "busy", "data");
  EXPECT_EQ(failed.code(), Status::Code::kIoError) << failed.message();
  EXPECT_TRUE(fs::is_directory(dir / "busy" / "inside"));
  // The temp file cannot even be created (a file where its folder should be).
  const Status no_folder = WriteFileAtomic(path / "x.txt", "data");
  EXPECT_EQ(no_folder.code(), Status::Code::kIoError) << no_folder.message();
  ASSERT_TRUE(ReadFileToString(path, &text).ok());
  EXPECT_EQ(text, "new\n");
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "out.txt" || name == "busy") << "left behind: " << entry.path();
  }
}

TEST(ReliabilityWriter, FolderIsReplacedWholeOrNotAtAll) {
  const fs::path dir = TempDir("rel_folder") / "sim";
  ASSERT_TRUE(ReplaceFolder(dir, "a.txt", [](const fs::path& tmp) {
                return WriteFileAtomic(tmp / "a.txt", "seed 1\n");
              }).ok());
  // A run that fails half way leaves the previous folder as it was, and no partial folder.
  const Status failed = ReplaceFolder(dir, "a.txt", [](const fs::path& tmp) {
    Status s = WriteFileAtomic(tmp / "a.txt", "seed 2\n");
    return s.ok() ? Status::IoError("disk full") : s;
  });
  EXPECT_FALSE(failed.ok());
  std::string text;
  ASSERT_TRUE(ReadFileToString(dir / "a.txt", &text).ok());
  EXPECT_EQ(text, "seed 1\n");
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(dir.parent_path())) ++entries, (void)entry;
  EXPECT_EQ(entries, 1);
  ASSERT_TRUE(ReplaceFolder(dir, "a.txt", [](const fs::path& tmp) {
                return WriteFileAtomic(tmp / "a.txt", "seed 3\n");
              }).ok());
  ASSERT_TRUE(ReadFileToString(dir / "a.txt", &text).ok());
  EXPECT_EQ(text, "seed 3\n");
}

TEST(ReliabilityWriter, AFolderThatIsNotAnEarlierOutputIsNeverReplaced) {
  // `simulate --out ~` must not delete a home folder: only empty folders or earlier outputs
  // (the marker file) are replaced.
  const fs::path dir = TempDir("rel_folder_foreign") / "mine";
  WriteFile(dir, "thesis.tex", "years of work\n");
  bool called = false;
  const Status refused = ReplaceFolder(dir, "simulation.yaml", [&](const fs::path&) {
    called = true;
    return Status::Ok();
  });
  EXPECT_ERROR_WITH(refused, "is not an earlier output of this command (no simulation.yaml");
  EXPECT_FALSE(called);
  EXPECT_TRUE(fs::exists(dir / "thesis.tex"));
  fs::remove(dir / "thesis.tex");
  EXPECT_TRUE(ReplaceFolder(dir, "simulation.yaml", [](const fs::path& tmp) {
                return WriteFileAtomic(tmp / "simulation.yaml", "seed: 1\n");
              }).ok());  // an empty folder is fine
}

TEST(ReliabilityWriter, StreamingFileKeepsItsRowsUntilFinishedAndThenRenames) {
  const fs::path dir = TempDir("rel_stream");
  const fs::path path = dir / "traj.tum";
  ASSERT_TRUE(WriteFileAtomic(path, "old\n").ok());
  {
    StreamingFile file;
    ASSERT_TRUE(file.Open(path).ok());
    ASSERT_TRUE(file.Append("row 1\n").ok());
    ASSERT_TRUE(file.Append("row 2\n").ok());
    // Readable before the run ends (a kill here keeps both rows), the old file untouched.
    std::string text;
    ASSERT_TRUE(ReadFileToString(dir / "traj.tum.partial", &text).ok());
    EXPECT_EQ(text, "row 1\nrow 2\n");
    ASSERT_TRUE(ReadFileToString(path, &text).ok());
    EXPECT_EQ(text, "old\n");
  }  // not finished: stays .partial
  EXPECT_TRUE(fs::exists(dir / "traj.tum.partial"));
  StreamingFile file;
  ASSERT_TRUE(file.Open(path).ok());
  ASSERT_TRUE(file.Append("done\n").ok());
  ASSERT_TRUE(file.Finish().ok());
  std::string text;
  ASSERT_TRUE(ReadFileToString(path, &text).ok());
  EXPECT_EQ(text, "done\n");
  EXPECT_FALSE(fs::exists(dir / "traj.tum.partial"));
  // Rows written one at a time are the bytes WriteTrajectory writes.
  Trajectory t;
  t.source_frame = "body";
  t.target_frame = "map";
  t.poses.push_back({1.5, Rigid3d(Eigen::Quaterniond(0.6, 0.8, 0, 0), Eigen::Vector3d(1, 2, 3))});
  t.poses.push_back({2.5, Rigid3d()});
  for (const TrajectoryFormat format :
       {TrajectoryFormat::kTum, TrajectoryFormat::kEuroc, TrajectoryFormat::kKitti}) {
    ASSERT_TRUE(WriteTrajectory(dir / "whole.txt", t, format).ok());
    std::string whole, rows = TrajectoryHeader(t, format);
    for (const StampedPose& p : t.poses) rows += TrajectoryRow(p, format);
    ASSERT_TRUE(ReadFileToString(dir / "whole.txt", &whole).ok());
    EXPECT_EQ(rows, whole) << TrajectoryFormatName(format);
  }
}

TEST(ReliabilityPnp, PairsAllAtOnePixelAreDegenerateNotConverged) {
  // Every pair at one pixel "converged" with the camera 1e14 m away (exit 0).
  const Camera camera = lineloc::testing::EurocCam0();
  PointPairSet pairs;
  for (int i = 0; i < 8; ++i) {
    PointPair pair;
    pair.point_in_map = Eigen::Vector3d(i % 3, i / 3, 0.3 * i);
    pair.pixel = Eigen::Vector2d(100, 100);
    pairs.pairs.push_back(pair);
  }
  Rigid3d cam_from_map;
  PnpSummary summary;
  EXPECT_ERROR_WITH(SolvePnp(pairs, camera, PnpOptions(), &cam_from_map, &summary),
                    "degenerate pairs: their pixels all lie within");
  EXPECT_NE(summary.termination, PnpTermination::kConverged);
  // Nearly one pixel (within a pixel of it) is no better.
  for (size_t i = 0; i < pairs.pairs.size(); ++i) pairs.pairs[i].pixel.x() += 0.1 * i;
  EXPECT_ERROR_WITH(SolvePnp(pairs, camera, PnpOptions(), &cam_from_map, &summary),
                    "degenerate pairs");
}

}  // namespace
}  // namespace lineloc::core
