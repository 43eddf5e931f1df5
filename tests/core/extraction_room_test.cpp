// Line extraction on synthetic clouds with known edges (protocol P3 at test scale).
#include "lineloc/core/extraction/line_extraction.h"
#include "lineloc/core/extraction/synthetic_cloud.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace lineloc::core {
namespace {

// The room with its door and three boxes, 1 cm noise, density varying 1 : 0.35 across and
// between faces; three different samplings.
TEST(ExtractionRoom, RecallAndPrecisionWithNoiseAndUnevenDensity) {
  const SyntheticScene scene = MakeRoomScene();
  ASSERT_EQ(scene.true_edges.size(), 51u);
  for (const uint32_t seed : {1u, 2u, 3u}) {
    SyntheticSamplingOptions sampling;
    sampling.noise_sigma_m = 0.01;
    sampling.min_density_ratio = 0.35;
    sampling.seed = seed;
    const PointCloud cloud = SampleScene(scene, 400000, sampling);
    ASSERT_EQ(cloud.size(), 400000u);
    LineMap lines;
    LineExtractionSummary summary;
    ASSERT_TRUE(ExtractLines(cloud, LineExtractionOptions(), &lines, &summary).ok());
    const LineMapAccuracy accuracy = EvaluateLineMap(lines, scene.true_edges, 0.05, 2.0);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + summary.BriefReport());
    EXPECT_GE(accuracy.recall, 0.9);
    EXPECT_GE(accuracy.precision, 0.9);
    // 6 room planes, 5 faces per box; the floor is one plane with holes under the boxes.
    EXPECT_EQ(summary.planes, 6 + 3 * 5);
    EXPECT_EQ(summary.segments_out, static_cast<int>(lines.size()));
  }
}

TEST(ExtractionRoom, ContourLinesAloneFindTheDoor) {
  const SyntheticScene scene = MakeRoomScene();
  const PointCloud cloud = SampleScene(scene, 400000, {});
  LineExtractionOptions options;
  options.intersect_planes = false;
  LineMap lines;
  LineExtractionSummary summary;
  ASSERT_TRUE(ExtractLines(cloud, options, &lines, &summary).ok());
  EXPECT_EQ(summary.intersection_segments, 0);
  // The door's jambs and lintel (edges 12..14) come from the wall's hole contour only.
  LineMap door;
  door.segments.assign(scene.true_edges.segments.begin() + 12,
                       scene.true_edges.segments.begin() + 15);
  EXPECT_GE(EvaluateLineMap(lines, door, 0.05, 2.0).recall, 0.9);
  EXPECT_GE(EvaluateLineMap(lines, scene.true_edges, 0.05, 2.0).recall, 0.8);
}

TEST(ExtractionRoom, ProgressReportsEveryStageInOrder) {
  const PointCloud cloud = SampleScene(MakeRoomScene(), 50000, {});
  std::vector<std::string> events;
  LineMap lines;
  LineExtractionSummary summary;
  ASSERT_TRUE(ExtractLines(cloud, LineExtractionOptions(), &lines, &summary,
                           [&](std::string_view stage, double fraction) {
                             events.push_back(std::string(stage) + (fraction < 1 ? "<" : ">"));
                           })
                  .ok());
  const std::vector<std::string> expected = {
      "check<",         "check>",         "voxels<", "voxels>",   "normals<",
      "normals>",       "planes<",        "planes>", "contours<", "contours>",
      "intersections<", "intersections>", "merge<",  "merge>"};
  EXPECT_EQ(events, expected);
  ASSERT_EQ(summary.stages.size(), 7u);
  EXPECT_EQ(summary.stages[2].name, "normals");
}

TEST(ExtractionAccuracy, MeasureFollowsItsDefinition) {
  LineMap truth;
  truth.segments.push_back({{0, 0, 0}, {1, 0, 0}});
  LineMap extracted;
  extracted.segments.push_back({{0, 0.04, 0}, {0.5, 0.04, 0}});  // within 5 cm, parallel
  extracted.segments.push_back({{0.5, 0, 0}, {1, 0.03, 0}});     // 3.4 degrees off: wrong
  extracted.segments.push_back({{0, 1, 0}, {1, 1, 0}});          // far away: wrong
  const LineMapAccuracy a = EvaluateLineMap(extracted, truth, 0.05, 2.0);
  EXPECT_EQ(a.correct, 1);
  EXPECT_NEAR(a.precision, 1.0 / 3.0, 1e-9);
  // Covered: the first half, plus sqrt(0.05^2 - 0.04^2) = 3 cm beyond the first segment's end.
  EXPECT_NEAR(a.recall, 0.53, 0.011);
  EXPECT_NEAR(a.true_length_m, 1.0, 1e-9);
}

}  // namespace
}  // namespace lineloc::core
