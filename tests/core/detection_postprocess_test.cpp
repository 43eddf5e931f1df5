// Post-processing of detected segments on synthetic segments with known answers.
#include "lineloc/core/config.h"
#include "lineloc/core/detection/line_detector.h"

#include <gtest/gtest.h>

namespace lineloc::core {
namespace {

Segment2d Seg(double x1, double y1, double x2, double y2) {
  return Segment2d(Eigen::Vector2d(x1, y1), Eigen::Vector2d(x2, y2));
}

// The merged segment of a, b runs from min to max x along y ~ const.
TEST(DetectionPostprocess, MergesCollinearFragmentsAcrossSmallGap) {
  LinePostprocessOptions options;
  const std::vector<Segment2d> merged =
      MergeCollinearSegments({Seg(0, 10, 40, 10.5), Seg(48, 10.6, 100, 11.2)}, options);
  ASSERT_EQ(merged.size(), 1u);
  const double x_min = std::min(merged[0].p1.x(), merged[0].p2.x());
  const double x_max = std::max(merged[0].p1.x(), merged[0].p2.x());
  EXPECT_NEAR(x_min, 0.0, 0.1);
  EXPECT_NEAR(x_max, 100.0, 0.1);
  EXPECT_NEAR(merged[0].SignedDistanceToLine(Eigen::Vector2d(50, 10.6)), 0.0, 0.3);
}

TEST(DetectionPostprocess, MergesChainsOfFragmentsInAnyOrder) {
  LinePostprocessOptions options;
  // Five pieces of y = 0.1 x + 5, given shortest first and reversed directions mixed in.
  std::vector<Segment2d> pieces;
  for (int k = 4; k >= 0; --k) {
    const double a = 50.0 * k, b = 50.0 * k + 45.0 - k;
    pieces.push_back(k % 2 ? Seg(b, 0.1 * b + 5, a, 0.1 * a + 5)
                           : Seg(a, 0.1 * a + 5, b, 0.1 * b + 5));
  }
  const std::vector<Segment2d> merged = MergeCollinearSegments(pieces, options);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_NEAR(merged[0].Length(), std::hypot(245.0 - 4.0, 0.1 * (245.0 - 4.0)), 0.5);
}

TEST(DetectionPostprocess, KeepsFragmentsApartBeyondAnyThreshold) {
  LinePostprocessOptions options;  // gap 12 px, offset 2 px, angle 3 deg
  EXPECT_EQ(MergeCollinearSegments({Seg(0, 0, 40, 0), Seg(60, 0, 100, 0)}, options).size(), 2u);
  EXPECT_EQ(MergeCollinearSegments({Seg(0, 0, 40, 0), Seg(45, 4, 100, 4)}, options).size(), 2u);
  // 10 degrees apart, touching.
  EXPECT_EQ(MergeCollinearSegments(
                {Seg(0, 0, 40, 0), Seg(40, 0, 40 + 50 * std::cos(0.1745), 50 * std::sin(0.1745))},
                options)
                .size(),
            2u);
}

TEST(DetectionPostprocess, DropsShortSegments) {
  const std::vector<Segment2d> kept =
      DropShortSegments({Seg(0, 0, 10, 0), Seg(0, 0, 30, 0), Seg(0, 0, 24.9, 0)}, 25.0);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_DOUBLE_EQ(kept[0].Length(), 30.0);
}

TEST(DetectionPostprocess, SuppressesNearDuplicateParallelsOnly) {
  LinePostprocessOptions options;  // 4 px, 3 deg, overlap 0.5
  // A double edge 2 px apart: the shorter one goes.
  std::vector<Segment2d> kept =
      SuppressParallelDuplicates({Seg(0, 2, 80, 2), Seg(0, 0, 100, 0)}, options);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_DOUBLE_EQ(kept[0].Length(), 100.0);
  // 10 px apart (tape edges): both stay; same line but no overlap: both stay.
  EXPECT_EQ(SuppressParallelDuplicates({Seg(0, 10, 80, 10), Seg(0, 0, 100, 0)}, options).size(),
            2u);
  EXPECT_EQ(SuppressParallelDuplicates({Seg(120, 1, 200, 1), Seg(0, 0, 100, 0)}, options).size(),
            2u);
}

TEST(DetectionOptions, RejectsBadValuesAndNamesThem) {
  LineDetectorOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.postprocess.merge_max_angle_deg = -1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("merge_max_angle_deg"), std::string::npos);
  options = LineDetectorOptions();
  options.postprocess.nms_min_overlap = 1.5;
  EXPECT_FALSE(options.IsValid(&error));
}

TEST(DetectionOptions, ParsesEveryDetectorName) {
  for (DetectorKind kind : AllDetectorKinds()) {
    DetectorKind parsed = DetectorKind::kLsd;
    ASSERT_TRUE(ParseDetectorKind(DetectorName(kind), &parsed).ok());
    EXPECT_EQ(parsed, kind);
  }
  DetectorKind parsed;
  EXPECT_FALSE(ParseDetectorKind("EDLines ", &parsed).ok());
}

TEST(DetectionOptions, ConfigDumpHasTheDetectorSection) {
  LinelocConfig config;
  const std::string dump = DumpSections(config.Sections());
  EXPECT_NE(dump.find("detector:"), std::string::npos);
  EXPECT_NE(dump.find("merge_max_gap_px"), std::string::npos);
}

}  // namespace
}  // namespace lineloc::core

namespace lineloc::core {
namespace {

TEST(DetectionPostprocess, ClipsSegmentsToTheImageBox) {
  const std::vector<Segment2d> clipped =
      ClipSegmentsToBox({Segment2d({-50, 10}, {50, 10}), Segment2d({-10, -10}, {-5, -1}),
                         Segment2d({5, 5}, {20, 30})},
                        0, 0, 100, 100);
  ASSERT_EQ(clipped.size(), 2u);
  EXPECT_NEAR(clipped[0].p1.x(), 0.0, 1e-12);
  EXPECT_NEAR(clipped[0].p2.x(), 50.0, 1e-12);
  EXPECT_NEAR(clipped[1].Length(), std::hypot(15.0, 25.0), 1e-12);
}

}  // namespace
}  // namespace lineloc::core
