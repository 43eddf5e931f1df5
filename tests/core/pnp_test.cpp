#include "lineloc/core/pnp/pnp.h"

#include "lineloc/core/io.h"
#include "lineloc/core/sensor_yaml.h"

#include "euroc_camera.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace lineloc::core {
namespace {

using lineloc::testing::DataDir;

TEST(Pnp, RecoversASyntheticPose) {
  const Camera camera = lineloc::testing::EurocCam0();
  const Rigid3d cam_from_map(QuaternionFromAxisAngle({0.2, -0.3, 0.1}),
                             Eigen::Vector3d(0.3, -0.2, 4.0));
  PointPairSet set;
  const double pts[8][3] = {{-1, -1, 0}, {1, -1, 0.5},    {1, 1, -0.3},   {-1, 1, 0.2},
                            {0.5, 0, 1}, {-0.5, 0.3, -1}, {0, -0.7, 0.4}, {0.2, 0.8, 0.9}};
  for (const auto& p : pts) {
    PointPair pair;
    pair.point_in_map = {p[0], p[1], p[2]};
    pair.pixel = camera.PixelFromCam(cam_from_map * pair.point_in_map);
    set.pairs.push_back(pair);
  }
  Rigid3d estimate;
  PnpSummary summary;
  ASSERT_TRUE(SolvePnp(set, camera, PnpOptions(), &estimate, &summary).ok()) << summary.message;
  EXPECT_LT(TranslationDistance(estimate, cam_from_map), 1e-6);
  EXPECT_LT(RotationDistanceDeg(estimate, cam_from_map), 1e-5);
  EXPECT_LT(summary.rms_px_refined, 1e-4);
  // Too few pairs, and one badly mislabelled pair.
  PointPairSet few = set;
  few.pairs.resize(3);
  EXPECT_FALSE(SolvePnp(few, camera, PnpOptions(), &estimate, &summary).ok());
  // One badly mislabelled pair of 8: RANSAC flags it and the pose stays exact.
  PointPairSet bad = set;
  bad.pairs[2].pixel += Eigen::Vector2d(80, -60);
  ASSERT_TRUE(SolvePnp(bad, camera, PnpOptions(), &estimate, &summary).ok()) << summary.message;
  EXPECT_STREQ(PnpStartName(summary.start), PnpStartName(PnpStart::kRansac));
  EXPECT_EQ(summary.num_inliers, 7);
  EXPECT_FALSE(summary.inliers[2]);
  EXPECT_GT(summary.errors_px[2], 50.0);
  EXPECT_LT(TranslationDistance(estimate, cam_from_map), 1e-6);
  // Below ransac_min_pairs there are no flags: the bad pair spoils the fit and is named.
  bad.pairs.resize(5);
  const Status s = SolvePnp(bad, camera, PnpOptions(), &estimate, &summary);
  EXPECT_FALSE(s.ok());
  EXPECT_STREQ(PnpTerminationName(summary.termination),
               PnpTerminationName(PnpTermination::kTooLargeError));
  EXPECT_NE(s.message().find("worst is pair"), std::string::npos) << s.message();
}

// With pixel noise EPnP is not the least-squares pose: the joint refinement must lower the
// reprojection RMS and bring the pose closer (deleting the refinement passed every noise-free
// test). 12 pairs, 1 px Gaussian noise, fixed seed.
TEST(Pnp, RefinementBeatsTheStartUnderPixelNoise) {
  const Camera camera = lineloc::testing::EurocCam0();
  const Rigid3d cam_from_map(QuaternionFromAxisAngle({0.1, 0.25, -0.05}),
                             Eigen::Vector3d(-0.2, 0.1, 5.0));
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> spread(-1.5, 1.5);
  PointPairSet set;
  for (int i = 0; i < 12; ++i) {
    PointPair pair;
    pair.point_in_map = {spread(rng), spread(rng), spread(rng)};
    pair.pixel = camera.PixelFromCam(cam_from_map * pair.point_in_map) +
                 Eigen::Vector2d(noise(rng), noise(rng));
    set.pairs.push_back(pair);
  }
  PnpOptions plain;
  plain.refine = false;
  Rigid3d start, refined;
  PnpSummary start_summary, summary;
  ASSERT_TRUE(SolvePnp(set, camera, plain, &start, &start_summary).ok()) << start_summary.message;
  ASSERT_TRUE(SolvePnp(set, camera, PnpOptions(), &refined, &summary).ok()) << summary.message;
  // The refined RMS is the least-squares one: below the start's and near the noise (a 2D error
  // of 1 px per axis, less the 6 fitted degrees of freedom: ~sqrt(2 x 18/24) = 1.22 px).
  EXPECT_LT(summary.rms_px_refined, 0.97 * start_summary.rms_px_refined)
      << summary.rms_px_refined << " vs " << start_summary.rms_px_refined;
  EXPECT_LT(summary.rms_px_refined, 1.6);
  EXPECT_LT(TranslationDistance(refined, cam_from_map), TranslationDistance(start, cam_from_map));
  EXPECT_LT(TranslationDistance(refined, cam_from_map), 0.05);
}

TEST(Pnp, PairsRoundTripThroughJsonAndCheckTheMap) {
  const auto dir = lineloc::testing::TempDir("pnp_pairs");
  LineMap map;
  map.segments.push_back({{0, 0, 0}, {1, 0, 0}});
  map.segments.push_back({{0, 0, 0}, {0, 1, 0}});
  PointPairSet set;
  set.map_name = "toy";
  set.map_fingerprint = MapFingerprint(map);
  set.pairs.push_back({{0.5, 0, 0}, {100, 200}, 0});
  set.pairs.push_back({{0, 0.25, 0}, {110, 190}, 1});
  set.line_pairs.push_back({{{0, 0, 0}, {1, 0, 0}}, {{10, 20}, {300.5, 40}}, 0});
  ASSERT_TRUE(WritePointPairs(dir / "pairs.json", set).ok());
  PointPairSet back;
  ASSERT_TRUE(ReadPointPairs(dir / "pairs.json", &back).ok());
  ASSERT_EQ(back.pairs.size(), 2u);
  EXPECT_EQ(back.pairs[1].map_line_id, 1);
  ASSERT_EQ(back.line_pairs.size(), 1u);
  EXPECT_EQ(back.line_pairs[0].segment.p2, Eigen::Vector2d(300.5, 40));
  EXPECT_EQ(back.line_pairs[0].line_in_map.p2, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(back.map_fingerprint, set.map_fingerprint);
  EXPECT_TRUE(CheckPairsAgainstMap(back, map, dir / "pairs.json", PnpOptions()).ok());
  LineMap other = map;
  other.segments[0].p2.x() = 2.0;
  Status s = CheckPairsAgainstMap(back, other, dir / "pairs.json", PnpOptions());
  EXPECT_NE(s.message().find("not on this map"), std::string::npos) << s.message();
  back.map_fingerprint.clear();
  back.pairs[0].point_in_map = {5, 5, 5};
  s = CheckPairsAgainstMap(back, map, dir / "pairs.json", PnpOptions());
  EXPECT_NE(s.message().find("pair 1's 3D point"), std::string::npos) << s.message();
  s = ReadPointPairs(lineloc::testing::WriteFile(dir, "bad.txt", "1 2 3 4\n"), &back);
  EXPECT_NE(s.message().find("bad.txt:1: expected 5 numbers, got 4"), std::string::npos);
  s = ReadPointPairs(lineloc::testing::WriteFile(dir, "bad.json", "{\"format\": 1}"), &back);
  EXPECT_NE(s.message().find("format"), std::string::npos);
  s = ReadPointPairs(lineloc::testing::WriteFile(
                         dir, "bad_line.json",
                         "{\"format\": \"lineloc-pairs-1\", \"pairs\": [], \"line_pairs\": "
                         "[{\"map_line\": [[0, 0, 0]], \"segment\": [[1, 2], [3, 4]]}]}"),
                     &back);
  EXPECT_NE(s.message().find("bad_line.json: line pair 1: expected"), std::string::npos)
      << s.message();
}

// Issue 13: a cloud point (on no map line) rides in the pairs file as "source": "cloud"; the map
// check accepts it inside the map's box, refuses it outside or not finite, and still refuses
// another map's pairs by their content hash. Files without "source" are map-line points.
TEST(Pnp, CloudPointPairsRoundTripAndAreCheckedAgainstTheMapsBox) {
  const auto dir = lineloc::testing::TempDir("pnp_cloud_pairs");
  LineMap map;
  map.segments.push_back({{0, 0, 0}, {4, 0, 0}});
  map.segments.push_back({{0, 0, 0}, {0, 3, 2}});
  PointPairSet set;
  set.map_fingerprint = MapFingerprint(map);
  set.pairs.push_back({{2, 0, 0}, {100, 200}, 0});
  // 1.8 m from the nearer line, inside the box [0, 4] x [0, 3] x [0, 2].
  set.pairs.push_back({{2, 1.5, 1.0}, {300.25, 150.5}, -1, PairSource::kCloud});
  ASSERT_TRUE(WritePointPairs(dir / "pairs.json", set).ok());
  std::string text;
  ASSERT_TRUE(ReadFileToString(dir / "pairs.json", &text).ok());
  EXPECT_NE(text.find("\"source\": \"cloud\""), std::string::npos) << text;
  PointPairSet back;
  ASSERT_TRUE(ReadPointPairs(dir / "pairs.json", &back).ok());
  ASSERT_EQ(back.pairs.size(), 2u);
  EXPECT_EQ(back.pairs[0].source, PairSource::kMapLine);
  EXPECT_EQ(back.pairs[1].source, PairSource::kCloud);
  EXPECT_EQ(back.pairs[1].map_line_id, -1);
  EXPECT_EQ(back.pairs[1].point_in_map, Eigen::Vector3d(2, 1.5, 1.0));
  EXPECT_EQ(back.pairs[1].pixel, Eigen::Vector2d(300.25, 150.5));
  const std::filesystem::path path = dir / "pairs.json";
  Status s = CheckPairsAgainstMap(back, map, path, PnpOptions());
  EXPECT_TRUE(s.ok()) << s.message();
  // The same point labelled as on a map line is refused (1.8 m from the nearer line).
  PointPairSet as_line = back;
  as_line.pairs[1].source = PairSource::kMapLine;
  s = CheckPairsAgainstMap(as_line, map, path, PnpOptions());
  EXPECT_NE(s.message().find("pair 2's 3D point is 1.80 m"), std::string::npos) << s.message();
  // 1.2 m above the box: outside the 1 m margin.
  PointPairSet outside = back;
  outside.pairs[1].point_in_map = {2, 1.5, 3.2};
  s = CheckPairsAgainstMap(outside, map, path, PnpOptions());
  EXPECT_NE(s.message().find("pair 2's cloud point (2.00, 1.50, 3.20) lies 1.20 m outside"),
            std::string::npos)
      << s.message();
  outside.pairs[1].point_in_map.z() = std::numeric_limits<double>::quiet_NaN();
  s = CheckPairsAgainstMap(outside, map, path, PnpOptions());
  EXPECT_NE(s.message().find("pair 2's cloud point is not finite"), std::string::npos);
  LineMap other = map;
  other.segments[0].p2.x() = 4.5;
  s = CheckPairsAgainstMap(back, other, path, PnpOptions());
  EXPECT_NE(s.message().find("not on this map"), std::string::npos) << s.message();
  // A file written before cloud points (no "source"), and a bad source.
  const std::string old_file =
      "{\"format\": \"lineloc-pairs-1\", \"pairs\": [{\"map_point\": [2, 0, 0], \"pixel\": "
      "[1, 2], \"map_line_id\": 0}]}";
  ASSERT_TRUE(ReadPointPairs(lineloc::testing::WriteFile(dir, "old.json", old_file), &back).ok());
  EXPECT_EQ(back.pairs[0].source, PairSource::kMapLine);
  std::string bad = old_file;
  bad.insert(bad.find("\"map_line_id\""), "\"source\": \"lidar\", ");
  s = ReadPointPairs(lineloc::testing::WriteFile(dir, "bad_source.json", bad), &back);
  EXPECT_NE(s.message().find("pair 1: \"source\" must be one of map_line, cloud"),
            std::string::npos)
      << s.message();
}

// protocol C (bench/README.md): the authors' six hand-labelled corridor pairs.
TEST(Pnp, ReproducesTheAuthorsCorridorPose) {
  LINELOC_REQUIRE_DATA();
  CameraCalibration calibration;
  ASSERT_TRUE(ReadCameraCalibration(DataDir() / "corridors/realsense.yaml", &calibration).ok());
  PointPairSet set;
  ASSERT_TRUE(ReadPointPairs(DataDir() / "corridors/init_pnp_correspondences.txt", &set).ok());
  ASSERT_EQ(set.pairs.size(), 6u);
  LineMap map;
  ASSERT_TRUE(ReadLineMap(DataDir() / "corridors/line_3d.txt", &map).ok());
  PnpOptions options;
  options.max_map_distance_m = 0.5;
  const Status on_map = CheckPairsAgainstMap(set, map, "corridors pairs", options);
  EXPECT_TRUE(on_map.ok()) << on_map.message();
  Rigid3d cam_from_map;
  PnpSummary summary;
  ASSERT_TRUE(SolvePnp(set, calibration.camera, options, &cam_from_map, &summary).ok())
      << summary.message;
  EXPECT_LE(summary.rms_px_refined, 3.0) << summary.BriefReport();
  EXPECT_LT((summary.camera_center_in_map - Eigen::Vector3d(-2.29, 1.55, 249.65)).norm(), 0.05)
      << summary.BriefReport();
  EXPECT_EQ(summary.num_inliers, 6);
  for (double e : summary.errors_px) EXPECT_LT(e, 3.5);
}

}  // namespace
}  // namespace lineloc::core
