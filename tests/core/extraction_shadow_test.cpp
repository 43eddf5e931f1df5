// Occlusion shadows in a terrestrial scan: the shadow's edge is no edge of the scene, and with the
// scanner's viewpoints extraction drops it (core/src/extraction/occlusion_boundaries.cpp).
#include "lineloc/core/extraction/line_extraction.h"
#include "lineloc/core/synth/synth_sequence.h"

#include <gtest/gtest.h>

namespace lineloc::core {
namespace {

// A 4 m x 4 m floor with one box (0.6 x 0.6 x 1.0 m) and one scanner station: the box hides a
// wedge of the floor behind it, the tripod a disc under the station. True edges: the box's 12
// edges and the floor's border.
SynthScene BoxOnFloor() {
  SynthScene scene;
  scene.materials.emplace_back();
  auto quad = [&](Eigen::Vector3d origin, Eigen::Vector3d u, Eigen::Vector3d v) {
    SynthQuad q;
    q.origin = origin;
    q.u = u;
    q.v = v;
    scene.quads.push_back(q);
  };
  quad({0, 0, 0}, {4, 0, 0}, {0, 4, 0});
  const Eigen::Vector3d lo(1.8, 1.8, 0.0), size(0.6, 0.6, 1.0);
  const Eigen::Vector3d x(size.x(), 0, 0), y(0, size.y(), 0), z(0, 0, size.z());
  quad(lo, x, z);
  quad(lo + y, x, z);
  quad(lo, y, z);
  quad(lo + x, y, z);
  quad(lo + z, x, y);
  auto edge = [&](Eigen::Vector3d a, Eigen::Vector3d b) {
    scene.true_edges.segments.emplace_back(a, b);
  };
  for (const Eigen::Vector3d& corner :
       {lo, Eigen::Vector3d(lo + x), Eigen::Vector3d(lo + y), Eigen::Vector3d(lo + x + y)}) {
    edge(corner, corner + z);
  }
  for (const double h : {0.0, size.z()}) {
    const Eigen::Vector3d up(0, 0, h);
    edge(lo + up, lo + x + up);
    edge(lo + y + up, lo + x + y + up);
    edge(lo + up, lo + y + up);
    edge(lo + x + up, lo + x + y + up);
  }
  edge({0, 0, 0}, {4, 0, 0});
  edge({4, 0, 0}, {4, 4, 0});
  edge({4, 4, 0}, {0, 4, 0});
  edge({0, 4, 0}, {0, 0, 0});
  scene.scanner_stations = {{0.8, 1.0, 1.4}};
  return scene;
}

PointCloud Scan(const SynthScene& scene) {
  SynthScanOptions options;
  options.step_deg = 0.2;
  return ScanSynthScene(scene, options);
}

TEST(ExtractionShadow, TheScanCarriesItsViewpoints) {
  const SynthScene scene = BoxOnFloor();
  const PointCloud cloud = Scan(scene);
  ASSERT_EQ(cloud.viewpoints.size(), 1u);
  EXPECT_EQ(cloud.viewpoints[0], scene.scanner_stations[0]);
}

TEST(ExtractionShadow, ScannedEdgesAreTheVisiblePartsOfTheTrueEdges) {
  const SynthScene scene = BoxOnFloor();
  const LineMap scanned = ScannedEdges(scene, SynthScanOptions());
  // The vertical edge nearest the station is seen whole; the one diagonally behind the box not
  // at all; the floor's border is seen except where the box's shadow falls on it.
  auto seen_length = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Segment3d edge(a, b);
    double length = 0;
    for (const Segment3d& s : scanned.segments) {
      if (edge.DistanceToSegment(s.p1) < 1e-6 && edge.DistanceToSegment(s.p2) < 1e-6) {
        length += s.Length();
      }
    }
    return length;
  };
  EXPECT_NEAR(seen_length({1.8, 1.8, 0.0}, {1.8, 1.8, 1.0}), 1.0, 0.03);
  EXPECT_EQ(seen_length({2.4, 2.4, 0.0}, {2.4, 2.4, 1.0}), 0.0);
  EXPECT_NEAR(seen_length({0, 0, 0}, {4, 0, 0}), 4.0, 0.03);
  const double far_side = seen_length({4, 4, 0}, {0, 4, 0}) + seen_length({4, 0, 0}, {4, 4, 0});
  EXPECT_GT(far_side, 4.0);
  EXPECT_LT(far_side, 7.9);  // the shadow reaches the far border
}

TEST(ExtractionShadow, ViewpointsDropTheShadowEdgesAndKeepTheRealOnes) {
  const SynthScene scene = BoxOnFloor();
  PointCloud cloud = Scan(scene);
  const LineMap scanned = ScannedEdges(scene, SynthScanOptions());
  LineExtractionOptions options;
  options.num_threads = 1;
  LineMap with, without;
  LineExtractionSummary with_summary, without_summary;
  ASSERT_TRUE(ExtractLines(cloud, options, &with, &with_summary).ok());
  cloud.viewpoints.clear();
  ASSERT_TRUE(ExtractLines(cloud, options, &without, &without_summary).ok());
  const LineMapAccuracy a = EvaluateLineMap(with, scene.true_edges, 0.05, 2.0);
  const LineMapAccuracy b = EvaluateLineMap(without, scene.true_edges, 0.05, 2.0);
  SCOPED_TRACE("with viewpoints: " + with_summary.BriefReport() +
               "without: " + without_summary.BriefReport());
  // The setup has shadow edges to drop: without viewpoints they are extracted as lines.
  EXPECT_GE(b.extracted - b.correct, 2);
  EXPECT_EQ(without_summary.shadow_segments, 0);
  EXPECT_GE(with_summary.shadow_segments, 2);
  EXPECT_EQ(a.extracted, a.correct);
  // Nothing real is lost: the recall of what the scanner saw stays.
  const double recall_with = EvaluateLineMap(with, scanned, 0.05, 2.0).recall;
  const double recall_without = EvaluateLineMap(without, scanned, 0.05, 2.0).recall;
  EXPECT_GE(recall_with, recall_without - 0.02);
  EXPECT_GE(recall_with, 0.85);
}

TEST(ExtractionShadow, TheOptionTurnsItOff) {
  const SynthScene scene = BoxOnFloor();
  const PointCloud cloud = Scan(scene);
  LineExtractionOptions options;
  options.num_threads = 1;
  options.reject_shadow_edges = false;
  LineMap lines;
  LineExtractionSummary summary;
  ASSERT_TRUE(ExtractLines(cloud, options, &lines, &summary).ok());
  EXPECT_EQ(summary.shadow_segments, 0);
}

}  // namespace
}  // namespace lineloc::core
