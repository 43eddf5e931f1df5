// Inputs the fuzz harnesses (tests/fuzz, scripts/fuzz.sh) found that crashed a reader, each cut
// down to what triggers it: the reader must now return an error naming the file and the line.
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/options.h"
#include "lineloc/core/sensor_yaml.h"

#include "test_support.h"
#include <gtest/gtest.h>

#include <string>

namespace lineloc::core {
namespace {

using lineloc::testing::TempDir;
using lineloc::testing::WriteFile;

// Reads `content` as the paper's sensor yaml; the status of the read.
Status ReadPaperText(const std::string& name, const std::string& content) {
  const auto path = WriteFile(TempDir("fuzz_found"), name, content);
  CameraCalibration calibration;
  PaperSettings settings;
  return ReadPaperSensorYaml(path, &calibration, &settings);
}

// fuzz_paper_yaml: a scalar where a mapping of numbers belongs made yaml-cpp's operator[] throw
// YAML::BadSubscript out of the reader (std::terminate).
TEST(FuzzFound, PaperYamlScalarWhereAMappingBelongs) {
  const Status status = ReadPaperText("scalar.yaml", "%YAML:1.0\nprojection_parameters: 3\n");
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("scalar.yaml:2:"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("expected a mapping holding 'fx'"), std::string::npos)
      << status.message();
  const Status dist = ReadPaperText("dist.yaml",
                                    "projection_parameters: {fx: 1, fy: 1, cx: 0, cy: 0}\n"
                                    "distortion_parameters: [1, 2]\n");
  EXPECT_NE(dist.message().find("expected a mapping holding 'k1'"), std::string::npos)
      << dist.message();
}

// fuzz_paper_yaml: a missing key under a mapping (a zombie node) must not be assigned to another
// node (yaml-cpp's operator= throws YAML::InvalidNode on it).
TEST(FuzzFound, PaperYamlMissingKeyInAMapping) {
  const Status status =
      ReadPaperText("missing.yaml", "projection_parameters:\n   \xf6x: 4.6e+02\n");
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("missing.yaml:2: missing key 'fx'"), std::string::npos)
      << status.message();
}

// A YAML key that is itself a list or mapping (`[a, b]: 1`) made CheckKnownKeys' as<string>()
// throw.
TEST(FuzzFound, PaperYamlNonScalarKey) {
  const Status status = ReadPaperText("key.yaml", "[fx, fy]: 1\nprojection_parameters: {}\n");
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("key.yaml:1: a key in the paper's sensor.yaml must be a plain"),
            std::string::npos)
      << status.message();
}

// fuzz_config: a section name or option key that is a mapping (`? undistortion: end`, YAML's
// complex key) made ConfigFile::Load's as<std::string>() throw YAML::TypedBadConversion.
TEST(FuzzFound, ConfigKeysThatAreNotNames) {
  const auto dir = TempDir("fuzz_found_config");
  const std::pair<const char*, const char*> cases[] = {
      {"#l\x8e\n? undistortion: end ", "section.yaml:2: a section name must be a plain name"},
      {"detector:\n  [a, b]: 1\n", "key.yaml:2: a key in section 'detector' must be a plain name"},
  };
  const char* names[] = {"section.yaml", "key.yaml"};
  for (int i = 0; i < 2; ++i) {
    ConfigFile file;
    const Status status = file.Load(WriteFile(dir, names[i], cases[i].first));
    ASSERT_FALSE(status.ok()) << names[i];
    EXPECT_NE(status.message().find(cases[i].second), std::string::npos) << status.message();
    EXPECT_FALSE(file.loaded());
  }
}

// fuzz_pcd: a binary PCD with HEIGHT 0 (PCL reads it as an empty cloud) made
// pcl::fromPCLPointCloud2 bind a reference to points[0] of an empty vector (UBSan).
TEST(FuzzFound, PcdWithHeightZero) {
  const std::string pcd =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 0\n"
      "POINTS 0\nDATA binary\n";
  const auto path = WriteFile(TempDir("fuzz_found_pcd"), "height0.pcd", pcd);
  PointCloud cloud;
  const Status status = ReadPointCloud(path, &cloud);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("height0.pcd"), std::string::npos) << status.message();
  // Said before PCL converts anything (the conversion is where the UB was; under
  // scripts/test.sh --sanitize UBSan stops there).
  EXPECT_NE(status.message().find("no points (WIDTH x HEIGHT is 0)"), std::string::npos)
      << status.message();
  EXPECT_TRUE(cloud.empty());
}

// fuzz_pcd (session 4 long run): a COUNT past the range of long long stopped the header's word
// reader, which left COUNT empty (= 1 per field) and passed; PCL then read the word itself as a
// huge count: `lineloc info` took 16.8 GB and 197 s before bad_alloc. Now a header error at once.
TEST(FuzzFound, PcdCountPastTheRangeOfANumber) {
  const std::string header_start = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  const std::string rest = "WIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA ascii\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const auto dir = TempDir("fuzz_found_pcd_count");
  for (const std::string& count :
       {"COUNT 18888888888888888888888888 1 1", "COUNT 1 1 x", "COUNT 1 1 1.5"}) {
    const auto path = WriteFile(dir, "count.pcd", header_start + count + "\n" + rest);
    PointCloud cloud;
    const Status status = ReadPointCloud(path, &cloud);
    ASSERT_FALSE(status.ok()) << count;
    EXPECT_NE(status.message().find("count.pcd:5"), std::string::npos) << status.message();
    EXPECT_NE(status.message().find("COUNT"), std::string::npos) << status.message();
  }
  const auto path = WriteFile(dir, "size.pcd",
                              "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 99999999999999999999999\n"
                              "TYPE F F F\nCOUNT 1 1 1\n" +
                                  rest);
  PointCloud cloud;
  const Status status = ReadPointCloud(path, &cloud);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("size.pcd:3"), std::string::npos) << status.message();
  // The valid file with COUNT 1 1 1 still reads.
  const auto good = WriteFile(dir, "good.pcd", header_start + "COUNT 1 1 1\n" + rest);
  ASSERT_TRUE(ReadPointCloud(good, &cloud).ok());
  EXPECT_EQ(cloud.size(), 4u);
}

// fuzz_pcd (session 4): blank lines before the header made PCL's PCDReader::read SEGV on a
// binary file (exit 139 from `lineloc info`); a repeated keyword is taken by PCL as its last.
TEST(FuzzFound, PcdBlankHeaderLinesAndRepeatedKeywords) {
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
      "POINTS 1\nDATA binary\n";
  const std::string body(12, '\0');
  const auto dir = TempDir("fuzz_found_pcd_blank");
  PointCloud cloud;
  auto path = WriteFile(dir, "blank.pcd", "\n\r\n" + header + body);
  Status status = ReadPointCloud(path, &cloud);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("blank.pcd:1: blank line"), std::string::npos)
      << status.message();
  path = WriteFile(dir, "twice.pcd", "POINTS 0\n" + header + body);
  status = ReadPointCloud(path, &cloud);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("POINTS given twice"), std::string::npos) << status.message();
  path = WriteFile(dir, "good.pcd", "# .PCD v0.7\n" + header + body);
  ASSERT_TRUE(ReadPointCloud(path, &cloud).ok());
  EXPECT_EQ(cloud.size(), 1u);
}

}  // namespace
}  // namespace lineloc::core
