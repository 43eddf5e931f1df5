// Point cloud reading (PCD, PLY), bad input, and ExtractLines input checks.
#include "lineloc/core/config.h"
#include "lineloc/core/extraction/line_extraction.h"
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/extraction/synthetic_cloud.h"

#include "test_support.h"
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace lineloc::core {
namespace {

using lineloc::testing::TempDir;
using lineloc::testing::WriteFile;

PointCloud ThreePoints() {
  PointCloud cloud;
  cloud.points = {{1.5f, -2.0f, 3.25f}, {0.0f, 0.5f, -1.0f}, {100.0f, 200.0f, 300.0f}};
  return cloud;
}

TEST(PointCloudIo, AsciiPcdWithNanAndExtraFields) {
  const auto dir = TempDir("pcd_ascii");
  const auto path = WriteFile(dir, "a.pcd",
                              "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\n"
                              "TYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\n"
                              "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
                              "1 2 3 7\nnan nan nan 0\n-4.5 5 6 1\n");
  PointCloud cloud;
  ASSERT_TRUE(ReadPointCloud(path, &cloud).ok());
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_FLOAT_EQ(cloud.points[2].x(), -4.5f);
  EXPECT_TRUE(std::isnan(cloud.points[1].y()));
}

TEST(PointCloudIo, BinaryPcdAndPlyRoundTrip) {
  const auto dir = TempDir("cloud_roundtrip");
  for (const char* name : {"c.pcd", "c.ply"}) {
    ASSERT_TRUE(WritePointCloud(dir / name, ThreePoints()).ok()) << name;
    PointCloud back;
    ASSERT_TRUE(ReadPointCloud(dir / name, &back).ok()) << name;
    ASSERT_EQ(back.size(), 3u) << name;
    EXPECT_TRUE(back.points[0].isApprox(ThreePoints().points[0])) << name;
    EXPECT_TRUE(back.points[2].isApprox(ThreePoints().points[2])) << name;
  }
}

TEST(PointCloudIo, AsciiPlyWithOtherPropertiesAndFaces) {
  const auto dir = TempDir("ply_ascii");
  const auto path = WriteFile(dir, "m.ply",
                              "ply\nformat ascii 1.0\ncomment x\nelement vertex 2\n"
                              "property uchar red\nproperty double z\nproperty float x\n"
                              "property float y\nelement face 1\n"
                              "property list uchar int vertex_indices\nend_header\n"
                              "255 3.5 1 2\n0 -1 4 5\n3 0 1 1\n");
  PointCloud cloud;
  ASSERT_TRUE(ReadPointCloud(path, &cloud).ok());
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_TRUE(cloud.points[0].isApprox(Eigen::Vector3f(1, 2, 3.5)));
  EXPECT_TRUE(cloud.points[1].isApprox(Eigen::Vector3f(4, 5, -1)));
}

TEST(PointCloudIo, BigEndianDoublePly) {
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty double x\n"
      "property double y\nproperty double z\nend_header\n";
  for (double v : {1.25, -2.5, 8.0}) {
    char raw[8];
    std::memcpy(raw, &v, 8);
    std::reverse(raw, raw + 8);  // this machine is little-endian
    bytes.append(raw, 8);
  }
  const auto path = WriteFile(TempDir("ply_be"), "b.ply", bytes);
  PointCloud cloud;
  ASSERT_TRUE(ReadPointCloud(path, &cloud).ok());
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_TRUE(cloud.points[0].isApprox(Eigen::Vector3f(1.25f, -2.5f, 8.0f)));
}

struct BadCloud {
  const char* name;
  const char* content;
  const char* expected;  // part of the message
};

TEST(PointCloudIo, BadFilesNameFileAndExpectation) {
  const auto dir = TempDir("cloud_bad");
  const BadCloud cases[] = {
      {"garbage.pcd", "hello world\n", "garbage.pcd:1: not a PCD header line"},
      {"noxyz.pcd",
       "VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
       "POINTS 1\nDATA ascii\n1 2 3\n",
       "no field 'x'"},
      {"empty.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
       "POINTS 0\nDATA ascii\n",
       "no points"},
      {"short.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100\nHEIGHT 1\n"
       "POINTS 100\nDATA binary\nabcdef",
       "binary data is truncated"},
      {"shortascii.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
       "POINTS 3\nDATA ascii\n1 2 3\n",
       "shortascii.pcd:10: the header declares 3 points but 1 rows follow"},
      {"noply.ply", "solid cube\n", "expected 'ply'"},
      {"noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "end_header"},
      {"noz.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "end_header\n1 2\n",
       "no x, y and z"},
      {"word.ply",
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n1 2 3\n1 abc 3\n",
       "word.ply:9: 'abc' is not a number"},
      {"truncated.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n1 2 3\n",
       "the header declares 3 vertices but the file holds 6 bytes after the header"},
      {"faces.ply",
       "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
       "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
       "vertex element must come first"},
      {"cloud.xyz", "1 2 3\n", "expected .pcd or .ply"},
  };
  for (const BadCloud& c : cases) {
    const auto path = WriteFile(dir, c.name, c.content);
    PointCloud cloud;
    const Status status = ReadPointCloud(path, &cloud);
    ASSERT_FALSE(status.ok()) << c.name;
    EXPECT_NE(status.message().find(c.expected), std::string::npos)
        << c.name << ": " << status.message();
    EXPECT_NE(status.message().find(c.name), std::string::npos) << status.message();
  }
  PointCloud cloud;
  const Status missing = ReadPointCloud(dir / "missing.pcd", &cloud);
  EXPECT_EQ(missing.code(), Status::Code::kNotFound);
}

TEST(ExtractionInput, EmptyAllNanAndInvalidOptionsAreErrors) {
  LineMap lines;
  LineExtractionSummary summary;
  EXPECT_FALSE(ExtractLines(PointCloud(), LineExtractionOptions(), &lines, &summary).ok());
  PointCloud nan_cloud;
  nan_cloud.points.assign(10, Eigen::Vector3f::Constant(std::nanf("")));
  const Status all_nan = ExtractLines(nan_cloud, LineExtractionOptions(), &lines, &summary);
  ASSERT_FALSE(all_nan.ok());
  EXPECT_NE(all_nan.message().find("NaN"), std::string::npos);
  LineExtractionOptions bad;
  bad.voxel_size_m = 0.0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_FALSE(ExtractLines(ThreePoints(), bad, &lines, &summary).ok());
}

TEST(ExtractionInput, NanPointsAreDroppedWithAWarning) {
  PointCloud cloud = SampleScene(MakeRoomScene(), 60000, {});
  for (size_t i = 0; i < cloud.size(); i += 100) cloud.points[i].y() = std::nanf("");
  LineMap lines;
  LineExtractionSummary summary;
  ASSERT_TRUE(ExtractLines(cloud, LineExtractionOptions(), &lines, &summary).ok());
  EXPECT_EQ(summary.points_dropped_nonfinite, 600u);
  ASSERT_FALSE(summary.warnings.empty());
  EXPECT_NE(summary.warnings[0].find("dropped 600 points"), std::string::npos);
  EXPECT_EQ(summary.points_in, 60000u);
  EXPECT_EQ(summary.stages.size(), 7u);
  EXPECT_NE(summary.BriefReport().find("normals"), std::string::npos);
}

TEST(ExtractionInput, MillimetreCloudIsFlagged) {
  PointCloud cloud = SampleScene(MakeRoomScene(), 20000, {});
  for (Eigen::Vector3f& p : cloud.points) p *= 1000.0f;
  LineMap lines;
  LineExtractionSummary summary;
  ASSERT_TRUE(ExtractLines(cloud, LineExtractionOptions(), &lines, &summary).ok());
  ASSERT_FALSE(summary.warnings.empty());
  EXPECT_NE(summary.warnings.front().find("millimetres"), std::string::npos);
  LineExtractionOptions tiny;
  tiny.voxel_size_m = 0.0001;  // 6.4 km / 0.1 mm: beyond the voxel key range
  EXPECT_FALSE(ExtractLines(cloud, tiny, &lines, &summary).ok());
}

TEST(ExtractionInput, SparseCloudSuggestsALargerVoxel) {
  // 100k points in the room: about 1100 points/m2, spacing 3-5 cm against 2 cm voxels.
  const PointCloud cloud = SampleScene(MakeRoomScene(), 100000, {});
  LineMap lines;
  LineExtractionSummary summary;
  ASSERT_TRUE(ExtractLines(cloud, LineExtractionOptions(), &lines, &summary).ok());
  ASSERT_FALSE(summary.warnings.empty());
  EXPECT_NE(summary.warnings.back().find("try a larger voxel_size_m"), std::string::npos);
  LineExtractionOptions coarse;
  coarse.voxel_size_m = 0.04;
  ASSERT_TRUE(ExtractLines(cloud, coarse, &lines, &summary).ok());
  EXPECT_TRUE(summary.warnings.empty()) << summary.warnings.front();
}

TEST(ExtractionConfig, SectionLoadsAndValidates) {
  const auto dir = TempDir("extraction_config");
  LinelocConfig config;
  ASSERT_TRUE(config.Load(WriteFile(dir, "ok.yaml", "extraction:\n  voxel_size_m: 0.03\n")).ok());
  EXPECT_DOUBLE_EQ(config.extraction.voxel_size_m, 0.03);
  LinelocConfig bad;
  const Status status =
      bad.Load(WriteFile(dir, "bad.yaml", "extraction:\n  min_segment_length_m: -1\n"));
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("min_segment_length_m"), std::string::npos);
}

}  // namespace
}  // namespace lineloc::core
