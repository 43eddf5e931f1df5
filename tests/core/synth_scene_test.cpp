// Procedural scenes, flights and the LiDAR scan of `lineloc synth` (core/src/synth).
#include "lineloc/core/synth/synth_scene.h"

#include "lineloc/core/synth/synth_sequence.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lineloc::core {
namespace {

// Distance from p to the rectangle q.
double DistanceToQuad(const SynthQuad& q, const Eigen::Vector3d& p) {
  const Eigen::Vector3d rel = p - q.origin;
  const double s = std::clamp(rel.dot(q.u) / q.u.squaredNorm(), 0.0, 1.0);
  const double t = std::clamp(rel.dot(q.v) / q.v.squaredNorm(), 0.0, 1.0);
  return (q.origin + s * q.u + t * q.v - p).norm();
}

double DistanceToScene(const SynthScene& scene, const Eigen::Vector3d& p, bool scanned_only) {
  double best = 1e9;
  for (const SynthQuad& q : scene.quads) {
    if (q.in_scan || !scanned_only) best = std::min(best, DistanceToQuad(q, p));
  }
  return best;
}

TEST(SynthScene, EveryTrueEdgeLiesOnTheScannedGeometry) {
  for (SynthSceneKind kind : AllSynthScenes()) {
    const SynthScene scene = MakeSynthScene(kind, 1);
    EXPECT_GT(scene.true_edges.size(), 40u) << SynthSceneName(kind);
    for (const Segment3d& edge : scene.true_edges.segments) {
      for (double f : {0.0, 0.5, 1.0}) {
        const Eigen::Vector3d p = edge.p1 + f * (edge.p2 - edge.p1);
        ASSERT_LT(DistanceToScene(scene, p, true), 1e-6) << SynthSceneName(kind);
      }
    }
  }
}

TEST(SynthScene, DeterministicPerSeedAndDifferentAcrossSeeds) {
  const SynthScene a = MakeSynthScene(SynthSceneKind::kOffice, 4);
  const SynthScene b = MakeSynthScene(SynthSceneKind::kOffice, 4);
  const SynthScene c = MakeSynthScene(SynthSceneKind::kOffice, 5);
  ASSERT_EQ(a.quads.size(), b.quads.size());
  for (size_t i = 0; i < a.quads.size(); ++i) EXPECT_EQ(a.quads[i].origin, b.quads[i].origin);
  EXPECT_EQ(MakeMaterialTexture(a.materials[1], 32), MakeMaterialTexture(b.materials[1], 32));
  bool differs = false;
  for (size_t i = 0; i < std::min(a.quads.size(), c.quads.size()); ++i) {
    differs |= a.quads[i].origin != c.quads[i].origin;
  }
  EXPECT_TRUE(differs);
}

TEST(SynthScene, UnknownSceneNameIsAnError) {
  SynthSceneKind kind;
  const Status status = ParseSynthScene("garage", &kind);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("office, room, corridor"), std::string::npos);
}

TEST(SynthScene, PlainWallsAreNearlyTexturelessAndPostersAreNot) {
  SynthMaterial plain{SynthPattern::kPlain, 0.8, 0.015, 1.0, 3};
  SynthMaterial poster{SynthPattern::kPoster, 0.5, 0.6, 1.0, 3};
  auto spread = [](const std::vector<std::uint8_t>& t) {
    const auto [lo, hi] = std::minmax_element(t.begin(), t.end());
    return *hi - *lo;
  };
  EXPECT_LT(spread(MakeMaterialTexture(plain, 64)), 8);
  EXPECT_GT(spread(MakeMaterialTexture(poster, 64)), 80);
}

TEST(SynthFlight, SmoothAndClearOfTheGeometry) {
  for (SynthSceneKind kind : AllSynthScenes()) {
    const SynthScene scene = MakeSynthScene(kind, 2);
    const SynthFlight flight(scene.flight, 2);
    const double dt = 0.05;
    for (int k = 0; k < 600; ++k) {
      const Rigid3d a = flight.MapFromCam(k * dt), b = flight.MapFromCam((k + 1) * dt);
      EXPECT_LT(TranslationDistance(a, b) / dt, 1.6) << SynthSceneName(kind) << " frame " << k;
      EXPECT_LT(RotationDistanceDeg(a, b) / dt, 90.0) << SynthSceneName(kind) << " frame " << k;
      ASSERT_GT(DistanceToScene(scene, a.translation, false), 0.3)
          << SynthSceneName(kind) << " frame " << k << " at " << a.translation.transpose();
    }
  }
}

TEST(SynthScan, RayHitsTheNearestQuad) {
  SynthScene scene;
  scene.quads.push_back({{5, -1, 0}, {0, 2, 0}, {0, 0, 2}, 0});
  scene.quads.push_back({{3, -1, 0}, {0, 2, 0}, {0, 0, 2}, 0, false});  // camera only
  const SynthRayCaster caster(scene);
  const auto t = caster.Cast({0, 0, 1}, Eigen::Vector3d(1, 0, 0), 100.0);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 5.0, 1e-9);
  EXPECT_FALSE(caster.Cast({0, 0, 1}, Eigen::Vector3d(-1, 0, 0), 100.0).has_value());
  EXPECT_FALSE(caster.Cast({0, 0, 1}, Eigen::Vector3d(1, 0, 0), 4.0).has_value());
}

// A wall 5 m away behind a 1 x 1 m panel at 2 m: the panel's shadow on the wall is empty, the
// rest of the wall has points, and the nearer panel is denser than the far wall.
TEST(SynthScan, ShadowsBehindObjectsAndDensityFallsWithRange) {
  SynthScene scene;
  scene.quads.push_back({{5, -3, -1}, {0, 6, 0}, {0, 0, 4}, 0});
  scene.quads.push_back({{2, -0.5, 0.5}, {0, 1, 0}, {0, 0, 1}, 0});
  scene.scanner_stations = {{0, 0, 1}};
  SynthScanOptions options;
  options.step_deg = 0.5;
  options.range_sigma_m = 0.0;
  options.range_sigma_per_m = 0.0;
  const PointCloud cloud = ScanSynthScene(scene, options);
  int in_shadow = 0, on_wall = 0, on_panel = 0;
  for (const Eigen::Vector3f& p : cloud.points) {
    if (std::abs(p.x() - 5) < 1e-4) {
      ++on_wall;
      in_shadow += std::abs(p.y()) < 1.2 && std::abs(p.z() - 1) < 1.2;
    } else if (std::abs(p.x() - 2) < 1e-4) {
      ++on_panel;
    }
  }
  EXPECT_EQ(in_shadow, 0);
  EXPECT_GT(on_wall, 1000);
  // Points per square metre: the panel (1 m^2 at 2 m) against the wall (24 m^2 - shadow at 5 m).
  EXPECT_GT(on_panel / 1.0, 3.0 * on_wall / 18.0);
}

}  // namespace
}  // namespace lineloc::core
