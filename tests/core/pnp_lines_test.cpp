// Line pairs, the multi-start solver, degeneracy warnings and verification against detected lines.
#include "lineloc/core/pnp/pnp.h"

#include "euroc_camera.h"
#include <gtest/gtest.h>

#include <random>

namespace lineloc::core {
namespace {

// A seeded scene of map segments 3-7 m in front of the camera at cam_from_map, each of whose
// ends projects into the image with a margin.
struct LineScene {
  Camera camera = lineloc::testing::EurocCam0();
  Rigid3d cam_from_map{QuaternionFromAxisAngle({0.4, -1.1, 0.3}), Eigen::Vector3d(0.5, -0.3, 2.0)};
  LineMap map;

  explicit LineScene(int count, int seed = 3) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Rigid3d map_from_cam = cam_from_map.Inverse();
    while (static_cast<int>(map.size()) < count) {
      const Eigen::Vector3d c(2.0 * u(rng), 1.2 * u(rng), 5.0 + 2.0 * u(rng));
      const Eigen::Vector3d d = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      const Eigen::Vector3d a = c - 0.8 * d, b = c + 0.8 * d;
      if (!camera.InImage(camera.PixelFromCam(a), -20) ||
          !camera.InImage(camera.PixelFromCam(b), -20)) {
        continue;
      }
      map.segments.push_back({map_from_cam * a, map_from_cam * b});
    }
  }
  Eigen::Vector2d Pixel(const Eigen::Vector3d& p_in_map) const {
    return camera.PixelFromCam(cam_from_map * p_in_map);
  }
  // A drawn segment covering [t1, t2] of map line i (not its ends), raw pixels.
  LinePair Line(int i, double t1 = 0.15, double t2 = 0.7) const {
    const Segment3d& s = map.segments[i];
    return {s, {Pixel(s.p1 + t1 * (s.p2 - s.p1)), Pixel(s.p1 + t2 * (s.p2 - s.p1))}, i};
  }
  PointPair Point(int i) const { return {map.segments[i].p1, Pixel(map.segments[i].p1), i}; }
};

TEST(PnpLines, ThreeLinePairsGiveThePoseFromNoStartAtAll) {
  const LineScene scene(4);
  PointPairSet set;
  for (int i = 0; i < 3; ++i) set.line_pairs.push_back(scene.Line(i));
  Rigid3d estimate;
  PnpSummary summary;
  ASSERT_TRUE(SolvePnp(set, scene.camera, PnpOptions(), &estimate, &summary).ok())
      << summary.BriefReport();
  EXPECT_STREQ(PnpStartName(summary.start), PnpStartName(PnpStart::kMultiStart));
  // P3L has several exact solutions in general: the true one is the best or among the
  // alternatives, and the summary says so.
  bool found = TranslationDistance(estimate.Inverse(), scene.cam_from_map.Inverse()) < 1e-4;
  for (const Rigid3d& alternative : summary.alternatives) {
    found |= TranslationDistance(alternative.Inverse(), scene.cam_from_map.Inverse()) < 1e-4;
  }
  EXPECT_TRUE(found) << summary.BriefReport();
  if (!summary.alternatives.empty()) {
    EXPECT_STREQ(PnpDegeneracyName(summary.degeneracy),
                 PnpDegeneracyName(PnpDegeneracy::kAmbiguous));
  }
  // A fourth line pair makes it unique.
  set.line_pairs.push_back(scene.Line(3, 0.3, 0.9));
  ASSERT_TRUE(SolvePnp(set, scene.camera, PnpOptions(), &estimate, &summary).ok())
      << summary.BriefReport();
  EXPECT_LT(TranslationDistance(estimate.Inverse(), scene.cam_from_map.Inverse()), 1e-5);
  EXPECT_LT(RotationDistanceDeg(estimate, scene.cam_from_map), 1e-4);
  EXPECT_TRUE(summary.alternatives.empty()) << summary.BriefReport();
  EXPECT_STREQ(PnpDegeneracyName(summary.degeneracy), PnpDegeneracyName(PnpDegeneracy::kNone))
      << summary.degeneracy_detail;
  EXPECT_LT(summary.rms_px_refined, 1e-4);
}

TEST(PnpLines, PointsAndLinesSolveJointlyAndRansacFlagsABadLine) {
  const LineScene scene(8, 5);
  PointPairSet set;
  set.pairs = {scene.Point(0), scene.Point(1)};
  for (int i = 2; i < 5; ++i) set.line_pairs.push_back(scene.Line(i));
  Rigid3d estimate;
  PnpSummary summary;
  ASSERT_TRUE(SolvePnp(set, scene.camera, PnpOptions(), &estimate, &summary).ok())
      << summary.BriefReport();
  EXPECT_LT(TranslationDistance(estimate.Inverse(), scene.cam_from_map.Inverse()), 1e-5);
  // Seven pairs, one line drawn on the wrong image line: flagged, the pose unchanged.
  set.line_pairs.push_back(scene.Line(5));
  LinePair wrong = scene.Line(6);
  wrong.segment = scene.Line(7).segment;
  set.line_pairs.push_back(wrong);
  ASSERT_TRUE(SolvePnp(set, scene.camera, PnpOptions(), &estimate, &summary).ok())
      << summary.BriefReport();
  ASSERT_EQ(summary.inliers.size(), 7u);
  EXPECT_FALSE(summary.inliers[6]) << summary.BriefReport();
  EXPECT_EQ(summary.num_inliers, 6);
  EXPECT_LT(TranslationDistance(estimate.Inverse(), scene.cam_from_map.Inverse()), 1e-5);
}

TEST(PnpLines, WarnsAboutCollinearAndPlanarFrontalPoints) {
  const Camera camera = lineloc::testing::EurocCam0();
  const Rigid3d cam_from_map(QuaternionFromAxisAngle({0.0, 0.0, 0.1}), Eigen::Vector3d(0, 0, 5));
  auto pairs_of = [&](const std::vector<Eigen::Vector3d>& points) {
    PointPairSet set;
    for (const Eigen::Vector3d& p : points) {
      set.pairs.push_back({p, camera.PixelFromCam(cam_from_map * p), -1});
    }
    return set;
  };
  Rigid3d estimate;
  PnpSummary summary;
  // A plane facing the camera (z = 0 in the map, the camera looks along the map's z).
  const PointPairSet planar =
      pairs_of({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {0.3, 0.2, 0}});
  ASSERT_TRUE(SolvePnp(planar, camera, PnpOptions(), &estimate, &summary).ok())
      << summary.BriefReport();
  EXPECT_STREQ(PnpDegeneracyName(summary.degeneracy),
               PnpDegeneracyName(PnpDegeneracy::kPlanarFrontal))
      << summary.degeneracy_detail;
  // Off the plane: no warning.
  const PointPairSet spread =
      pairs_of({{-1, -1, 0}, {1, -1, 0.8}, {1, 1, 0}, {-1, 1, -0.7}, {0.3, 0.2, 0.5}});
  ASSERT_TRUE(SolvePnp(spread, camera, PnpOptions(), &estimate, &summary).ok());
  EXPECT_STREQ(PnpDegeneracyName(summary.degeneracy), PnpDegeneracyName(PnpDegeneracy::kNone))
      << summary.degeneracy_detail;
  // Nearly on one line: a warning, or no solution at all, never a silent pose.
  const PointPairSet collinear =
      pairs_of({{-1, -1, 0}, {-0.5, -0.5, 0.001}, {0, 0, 0}, {0.5, 0.5, -0.001}, {1, 1, 0}});
  const Status s = SolvePnp(collinear, camera, PnpOptions(), &estimate, &summary);
  if (s.ok()) {
    EXPECT_STREQ(PnpDegeneracyName(summary.degeneracy),
                 PnpDegeneracyName(PnpDegeneracy::kCollinear))
        << summary.BriefReport();
  }
}

TEST(PnpLines, VerificationAgainstDetectedLinesTellsARightPoseFromAWrongOne) {
  const LineScene scene(40, 11);
  // "Detected" lines: the visible map lines' images, 80% of them, in undistorted pixels.
  std::vector<Segment2d> detected;
  for (size_t i = 0; i < scene.map.size(); ++i) {
    if (i % 5 == 4) continue;
    const Segment3d& s = scene.map.segments[i];
    detected.push_back({scene.camera.UndistortedPixelFromCam(scene.cam_from_map * s.p1),
                        scene.camera.UndistortedPixelFromCam(scene.cam_from_map * s.p2)});
  }
  PnpOptions options;
  const PoseVerification right =
      VerifyPoseWithLines(scene.map, scene.camera, detected, scene.cam_from_map, options);
  EXPECT_TRUE(right.verified) << right.BriefReport();
  EXPECT_GT(right.supported_ratio, 0.75) << right.BriefReport();
  const Rigid3d off = Rigid3d(QuaternionFromAxisAngle({0.0, 0.05, 0.0}), Eigen::Vector3d::Zero()) *
                      scene.cam_from_map;
  const PoseVerification wrong =
      VerifyPoseWithLines(scene.map, scene.camera, detected, off, options);
  EXPECT_FALSE(wrong.verified) << wrong.BriefReport();
  EXPECT_LT(wrong.supported_ratio, 0.2) << wrong.BriefReport();
}

}  // namespace
}  // namespace lineloc::core

namespace lineloc::core {
namespace {

// "Detected" lines of a scene: the images of 80% of its map lines (undistorted px) at `pose`.
std::vector<Segment2d> DetectedAt(const LineScene& scene, const Rigid3d& pose) {
  std::vector<Segment2d> detected;
  for (size_t i = 0; i < scene.map.size(); ++i) {
    if (i % 5 == 4) continue;
    const Segment3d& s = scene.map.segments[i];
    detected.push_back({scene.camera.UndistortedPixelFromCam(pose * s.p1),
                        scene.camera.UndistortedPixelFromCam(pose * s.p2)});
  }
  return detected;
}

// Four line pairs drawn 1.5 px beside the images of their map lines: they fit a wrong pose
// (about 17 cm off at 5 m depth).
PointPairSet ShiftedLinePairs(const LineScene& scene) {
  PointPairSet set;
  for (int i : {0, 1, 2, 3}) {
    LinePair pair = scene.Line(i);
    const Eigen::Vector2d d = (pair.segment.p2 - pair.segment.p1).normalized();
    const Eigen::Vector2d normal(-d.y(), d.x());
    pair.segment = {pair.segment.p1 + 1.5 * normal, pair.segment.p2 + 1.5 * normal};
    set.line_pairs.push_back(pair);
  }
  return set;
}

TEST(PnpPolish, AllDetectedLinesCorrectALooseLabelledPoseAndTheResultIsVerified) {
  const LineScene scene(40, 11);
  const std::vector<Segment2d> detected = DetectedAt(scene, scene.cam_from_map);
  const PointPairSet set = ShiftedLinePairs(scene);
  PnpOptions options;
  Rigid3d pnp;
  PnpSummary summary;
  ASSERT_TRUE(SolvePnp(set, scene.camera, options, &pnp, &summary).ok()) << summary.BriefReport();
  const double pnp_deg = RotationDistanceDeg(pnp, scene.cam_from_map);
  const PnpPolish polish =
      PolishPoseWithLines(set, summary, scene.map, scene.camera, detected, pnp, options);
  ASSERT_TRUE(polish.attempted);
  EXPECT_TRUE(polish.accepted) << polish.BriefReport();
  EXPECT_TRUE(polish.after.verified) << polish.BriefReport();
  EXPECT_GE(polish.matches, 25) << polish.BriefReport();
  EXPECT_EQ(static_cast<int>(polish.lines.size()), polish.matches);
  EXPECT_EQ(static_cast<int>(polish.pair_errors_px.size()), set.size());
  EXPECT_LT(polish.lines_rms_px_after, polish.lines_rms_px_before) << polish.BriefReport();
  // The drawn pairs are 1.5 px off, so the pose they alone give is wrong; 32 exact detected lines
  // outweigh them (measured 0.20 -> 0.08 deg).
  const double polished_deg = RotationDistanceDeg(polish.cam_from_map, scene.cam_from_map);
  EXPECT_LT(polished_deg, 0.5 * pnp_deg) << "PnP " << pnp_deg << " deg, polished " << polished_deg;
  EXPECT_LT(TranslationDistance(polish.cam_from_map.Inverse(), scene.cam_from_map.Inverse()),
            0.5 * TranslationDistance(pnp.Inverse(), scene.cam_from_map.Inverse()) + 1e-3);
}

TEST(PnpPolish, IsRefusedWhenTheDetectedLinesPullTheLabelledPoseAway) {
  const LineScene scene(40, 11);
  const PointPairSet set = ShiftedLinePairs(scene);
  PnpOptions options;
  Rigid3d pnp;
  PnpSummary summary;
  ASSERT_TRUE(SolvePnp(set, scene.camera, options, &pnp, &summary).ok()) << summary.BriefReport();
  // The image's lines belong to a pose 4 degrees away: the labelled pairs disagree with it.
  const Rigid3d other =
      Rigid3d(QuaternionFromAxisAngle({0.0, 0.07, 0.0}), Eigen::Vector3d::Zero()) *
      scene.cam_from_map;
  options.polish_max_distance_px = 80.0;  // so that the far lines match at all
  const PnpPolish pulled = PolishPoseWithLines(set, summary, scene.map, scene.camera,
                                               DetectedAt(scene, other), pnp, options);
  ASSERT_TRUE(pulled.attempted);
  EXPECT_FALSE(pulled.accepted) << pulled.BriefReport();
  EXPECT_FALSE(pulled.message.empty());
  EXPECT_EQ(pulled.cam_from_map.translation, pnp.translation) << "a refused polish keeps the pose";
  // Too few detected lines: refused, named.
  std::vector<Segment2d> few = DetectedAt(scene, scene.cam_from_map);
  few.resize(5);
  options = PnpOptions();
  const PnpPolish sparse =
      PolishPoseWithLines(set, summary, scene.map, scene.camera, few, pnp, options);
  EXPECT_FALSE(sparse.accepted);
  EXPECT_NE(sparse.message.find("detected lines matched"), std::string::npos) << sparse.message;
  options.polish = false;
  EXPECT_FALSE(
      PolishPoseWithLines(set, summary, scene.map, scene.camera, few, pnp, options).attempted);
}

}  // namespace
}  // namespace lineloc::core
