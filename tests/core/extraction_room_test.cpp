// Line extraction on synthetic clouds with known edges (protocol P3 at test scale).
#include <gtest/gtest.h>

#include "lineloc/core/line_extraction.h"
#include "lineloc/core/synthetic_cloud.h"

namespace lineloc::core {
namespace {

TEST(ExtractionRoom, RecallAndPrecisionWithNoiseAndUnevenDensity) {
  const SyntheticScene scene = MakeRoomScene();
  ASSERT_EQ(scene.true_edges.size(), 51u);
  SyntheticSamplingOptions sampling;
  sampling.noise_sigma_m = 0.01;
  sampling.min_density_ratio = 0.35;
  const PointCloud cloud = SampleScene(scene, 400000, sampling);
  LineMap lines;
  LineExtractionSummary summary;
  ASSERT_TRUE(ExtractLines(cloud, LineExtractionOptions(), &lines, &summary).ok());
  const LineMapAccuracy accuracy = EvaluateLineMap(lines, scene.true_edges, 0.05, 2.0);
  std::printf("%s", summary.BriefReport().c_str());
  std::printf("recall %.3f precision %.3f (by length %.3f), %d of %d correct\n", accuracy.recall,
              accuracy.precision, accuracy.precision_by_length, accuracy.correct,
              accuracy.extracted);
  EXPECT_GE(accuracy.recall, 0.9);
  EXPECT_GE(accuracy.precision, 0.9);
}

}  // namespace
}  // namespace lineloc::core
