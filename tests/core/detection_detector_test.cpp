// Line detectors on a synthetic image with known edges, and on a real EuRoC frame.
#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"

#include "test_support.h"
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <fstream>

namespace lineloc::core {
namespace {

using lineloc::testing::DataDir;
using lineloc::testing::TempDir;

// The corners of a dark quadrilateral (tilted: line_descriptor's EDLines finds nothing on
// perfectly axis-aligned synthetic edges).
const Eigen::Vector2d kCorners[4] = {{100, 90}, {290, 70}, {310, 220}, {110, 230}};

// The quadrilateral on a bright 400 x 300 background, slightly blurred.
GrayImage QuadImage() {
  cv::Mat image(300, 400, CV_8UC1, cv::Scalar(200));
  std::vector<cv::Point> polygon;
  for (const Eigen::Vector2d& c : kCorners) polygon.emplace_back(c.x(), c.y());
  cv::fillConvexPoly(image, polygon, cv::Scalar(50));
  cv::GaussianBlur(image, image, cv::Size(5, 5), 1.0);
  GrayImage grey;
  grey.width = image.cols;
  grey.height = image.rows;
  grey.pixels.assign(image.data, image.data + image.total());
  return grey;
}

// True when some line lies along `edge` (angle < 2 deg, endpoints within 1.5 px of its line)
// and covers at least 80 % of it.
bool Found(const std::vector<Segment2d>& lines, const Segment2d& edge) {
  for (const Segment2d& l : lines) {
    if (l.AngleToDeg(edge) > 2.0) continue;
    if (std::abs(edge.SignedDistanceToLine(l.p1)) > 1.5 ||
        std::abs(edge.SignedDistanceToLine(l.p2)) > 1.5) {
      continue;
    }
    if (l.Length() >= 0.8 * edge.Length()) return true;
  }
  return false;
}

class EveryDetector : public ::testing::TestWithParam<DetectorKind> {};

TEST_P(EveryDetector, FindsTheFourEdgesOfAQuadrilateral) {
  LineDetectorOptions options;
  options.detector = GetParam();
  options.undistortion = UndistortionMode::kNone;
  std::unique_ptr<LineDetector> detector;
  ASSERT_TRUE(LineDetector::Create(options, nullptr, &detector).ok());
  const GrayImage image = QuadImage();
  std::vector<Segment2d> lines;
  DetectionSummary summary;
  ASSERT_TRUE(detector->Detect(image.View(), &lines, &summary).ok());
  for (int k = 0; k < 4; ++k) {
    const Segment2d edge(kCorners[k], kCorners[(k + 1) % 4]);
    EXPECT_TRUE(Found(lines, edge)) << summary.BriefReport() << " edge at " << edge.p1.transpose();
  }
  EXPECT_LE(lines.size(), 8u) << summary.BriefReport();
  EXPECT_EQ(summary.final_segments, static_cast<int>(lines.size()));
}

INSTANTIATE_TEST_SUITE_P(Detection, EveryDetector, ::testing::ValuesIn(AllDetectorKinds()),
                         [](const auto& info) { return std::string(DetectorName(info.param)); });

TEST(Detection, NeedsACameraToUndistort) {
  std::unique_ptr<LineDetector> detector;
  const Status status = LineDetector::Create(LineDetectorOptions(), nullptr, &detector);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("camera"), std::string::npos);
}

TEST(Detection, RejectsEmptyAndMissizedImages) {
  Camera camera;
  camera.width = 752;
  camera.height = 480;
  camera.fx = camera.fy = 450;
  camera.cx = 376;
  camera.cy = 240;
  std::unique_ptr<LineDetector> detector;
  ASSERT_TRUE(LineDetector::Create(LineDetectorOptions(), &camera, &detector).ok());
  std::vector<Segment2d> lines;
  EXPECT_FALSE(detector->Detect(GrayImageView(), &lines).ok());
  const GrayImage image = QuadImage();
  const Status status = detector->Detect(image.View(), &lines);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("400x300"), std::string::npos) << status.message();
}

TEST(Detection, ReadGrayImageNamesBadFiles) {
  const auto dir = TempDir("detection_bad_images");
  GrayImage image;
  Status status = ReadGrayImage(dir / "missing.png", &image);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("missing.png"), std::string::npos);
  std::ofstream(dir / "empty.png").close();
  status = ReadGrayImage(dir / "empty.png", &image);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("empty"), std::string::npos);
  lineloc::testing::WriteFile(dir, "text.png", "not an image\n");
  status = ReadGrayImage(dir / "text.png", &image);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("decode"), std::string::npos);
}

// On a real frame, undistorting endpoints and undistorting the image first give the same long
// lines where both see them: the remapped image (same K) crops the periphery that endpoint
// undistortion keeps, so only lines inside the pinhole frame are compared.
TEST(DetectionReal, EndpointAndImageUndistortionAgree) {
  LINELOC_REQUIRE_DATA();
  Dataset dataset;
  ASSERT_TRUE(LoadDataset(DataDir() / "euroc_v101_micro", &dataset).ok());
  GrayImage image;
  ASSERT_TRUE(ReadGrayImage(dataset.frames[40].image_path, &image).ok());
  std::vector<Segment2d> by_mode[2];
  const UndistortionMode modes[] = {UndistortionMode::kEndpoints, UndistortionMode::kImage};
  for (int m = 0; m < 2; ++m) {
    LineDetectorOptions options;
    options.undistortion = modes[m];
    options.postprocess.min_length_px = 60.0;
    std::unique_ptr<LineDetector> detector;
    ASSERT_TRUE(LineDetector::Create(options, &dataset.camera(), &detector).ok());
    ASSERT_TRUE(detector->Detect(image.View(), &by_mode[m]).ok());
    ASSERT_GT(by_mode[m].size(), 20u) << UndistortionModeName(modes[m]);
  }
  int matched = 0, inside = 0;
  for (const Segment2d& a : by_mode[0]) {
    if (!dataset.camera().InImage(a.p1, -5.0) || !dataset.camera().InImage(a.p2, -5.0)) continue;
    ++inside;
    for (const Segment2d& b : by_mode[1]) {
      if (a.AngleToDeg(b) < 2.0 && b.DistanceToSegment(a.Midpoint()) < 1.5) {
        ++matched;
        break;
      }
    }
  }
  ASSERT_GT(inside, 15);
  EXPECT_GE(matched, static_cast<int>(0.8 * inside)) << matched << " of " << inside;
}

}  // namespace
}  // namespace lineloc::core
