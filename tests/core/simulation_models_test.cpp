// lineloc simulate: determinism, noise statistics, the prior, the written layout, real data.
#include "lineloc/core/dataset.h"
#include "lineloc/core/io.h"
#include "lineloc/core/simulation/simulation.h"

#include "test_support.h"
#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace lineloc::core {
namespace {

// A static camera looking down +z at a grid of lines 4 m away (none clipped by the border).
struct StaticScene {
  LineMap map;
  CameraCalibration calibration;
  Trajectory groundtruth;  // body in world

  explicit StaticScene(int frames, double speed_m_s = 0.0) {
    calibration.camera.width = 752, calibration.camera.height = 480;
    calibration.camera.fx = calibration.camera.fy = 460, calibration.camera.cx = 376,
    calibration.camera.cy = 240;
    for (int i = 0; i < 6; ++i) {
      const double y = -0.9 + 0.36 * i;
      map.segments.emplace_back(Eigen::Vector3d(-2.2, y, 4), Eigen::Vector3d(2.2, y + 0.2, 4));
      map.segments.emplace_back(Eigen::Vector3d(-2.5 + 0.9 * i, -1.1, 4),
                                Eigen::Vector3d(-2.4 + 0.9 * i, 1.1, 4));
    }
    for (int k = 0; k < frames; ++k) {
      groundtruth.poses.push_back(
          {100.0 + 0.05 * k,
           Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(speed_m_s * 0.05 * k, 0, 0))});
    }
  }
};

TEST(SimulationObservations, SameSeedSameSequenceOtherSeedOther) {
  const StaticScene scene(20, 0.5);
  SimulationOptions options;
  Simulation a, b, c;
  ASSERT_TRUE(
      Simulate(scene.map, scene.calibration, scene.groundtruth, Rigid3d(), options, &a).ok());
  ASSERT_TRUE(
      Simulate(scene.map, scene.calibration, scene.groundtruth, Rigid3d(), options, &b).ok());
  options.seed = 2;
  ASSERT_TRUE(
      Simulate(scene.map, scene.calibration, scene.groundtruth, Rigid3d(), options, &c).ok());
  ASSERT_EQ(a.frames.size(), 20u);
  bool differs = false;
  for (size_t f = 0; f < a.frames.size(); ++f) {
    ASSERT_EQ(a.frames[f].observations.size(), b.frames[f].observations.size());
    for (size_t i = 0; i < a.frames[f].observations.size(); ++i) {
      EXPECT_EQ(a.frames[f].observations[i].segment.p1, b.frames[f].observations[i].segment.p1);
      EXPECT_EQ(a.frames[f].observations[i].map_id, b.frames[f].observations[i].map_id);
    }
    differs |= c.frames[f].observations.size() != a.frames[f].observations.size() ||
               c.frames[f].observations[0].segment.p1 != a.frames[f].observations[0].segment.p1;
  }
  EXPECT_TRUE(differs);
  for (size_t k = 0; k < a.prior.size(); ++k) {
    EXPECT_EQ(a.prior.poses[k].pose.translation, b.prior.poses[k].pose.translation);
  }
  EXPECT_NE(a.prior.poses.back().pose.translation, c.prior.poses.back().pose.translation);
}

TEST(SimulationObservations, NoiseStatisticsMatchTheParameters) {
  const StaticScene scene(600);
  const SimulationOptions options;
  Simulation sim;
  ASSERT_TRUE(
      Simulate(scene.map, scene.calibration, scene.groundtruth, Rigid3d(), options, &sim).ok());
  std::vector<VisibleLine> exact;  // the tracker's exact clipping, as the simulator uses it
  ComputeVisibleLines(scene.map, scene.calibration.camera,
                      scene.calibration.body_from_cam.Inverse(), SimulationVisibility(options),
                      &exact);
  double observed = 0, visible = 0, fragmented = 0, lines = 0, clutter = 0, truth = 0;
  double across2 = 0, along2 = 0;
  int endpoints = 0;
  for (const SimulatedFrame& f : sim.frames) {
    visible += f.visible_lines;
    observed += f.observed_lines;
    std::set<int> fragmented_ids;
    for (const SimulatedObservation& o : f.observations) {
      if (o.kind == ObservationKind::kFragment) fragmented_ids.insert(o.map_id);
      if (o.kind == ObservationKind::kLine) ++lines;
      const bool is_clutter =
          o.kind == ObservationKind::kParallelClutter || o.kind == ObservationKind::kRandomClutter;
      (is_clutter ? clutter : truth) += 1;
      if (o.kind == ObservationKind::kParallelClutter) {
        const Segment2d& parent = exact[o.map_id].projected;
        const double offset = std::abs(parent.SignedDistanceToLine(o.segment.Midpoint()));
        EXPECT_GT(offset, 5.0 - 4.0);  // 5..15 px, plus endpoint noise
        EXPECT_LT(offset, 15.0 + 4.0);
      }
      if (o.kind != ObservationKind::kLine) continue;
      const Segment2d& truth_px = exact[o.map_id].projected;
      const Eigen::Vector2d d = truth_px.Direction(), n(-d.y(), d.x());
      for (const auto& [p, q] :
           {std::pair{o.segment.p1, truth_px.p1}, std::pair{o.segment.p2, truth_px.p2}}) {
        across2 += std::pow((p - q).dot(n), 2);
        along2 += std::pow((p - q).dot(d), 2);
        ++endpoints;
      }
    }
    fragmented += fragmented_ids.size();
  }
  EXPECT_EQ(visible, 600 * 12.0) << "every line of the grid is in view";
  EXPECT_NEAR(observed / visible, 0.7, 0.02);
  EXPECT_NEAR(fragmented / observed, 0.3, 0.02);
  EXPECT_NEAR(std::sqrt(across2 / endpoints), 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(along2 / endpoints), 3.0, 0.15);
  EXPECT_NEAR(clutter / truth, 0.3, 0.02);
  EXPECT_NEAR(sim.statistics.clutter_fraction, clutter / truth, 1e-12);
}

TEST(SimulationPrior, NoiselessPriorIsTheGroundTruthAndScaleErrorScalesTheMotion) {
  const StaticScene scene(101, 1.0);  // 5 m along x in 5 s
  SimulationOptions options;
  options.gyro_bias_initial_rad_s = options.gyro_bias_walk_rad_s_sqrt_s = 0;
  options.translation_walk_m_sqrt_s = 0;
  options.scale_error = 0;
  Trajectory gt;
  std::vector<std::int64_t> stamps;
  ASSERT_TRUE(SelectKeyframes(scene.groundtruth, Rigid3d(), options, &gt, &stamps).ok());
  ASSERT_EQ(gt.size(), 101u);
  Trajectory prior = SimulatePrior(gt, options);
  EXPECT_LT(TranslationDistance(prior.poses.back().pose, gt.poses.back().pose), 1e-12);
  options.scale_error = 0.02;
  prior = SimulatePrior(gt, options);
  EXPECT_NEAR(prior.poses.back().pose.translation.x(), 5.0 * 1.02, 1e-9);
  options.keyframe_every = 4;
  ASSERT_TRUE(SelectKeyframes(scene.groundtruth, Rigid3d(), options, &gt, &stamps).ok());
  EXPECT_EQ(gt.size(), 26u);
  EXPECT_EQ(stamps[1] - stamps[0], 200000000);
}

TEST(SimulationLayout, WrittenFolderLoadsAsADataset) {
  const StaticScene scene(30, 0.3);
  SimulationOptions options;
  Simulation sim;
  ASSERT_TRUE(
      Simulate(scene.map, scene.calibration, scene.groundtruth, Rigid3d(), options, &sim).ok());
  const auto dir = lineloc::testing::TempDir("simulation_layout");
  ASSERT_TRUE(
      WriteSimulation(dir, sim, options, {"gt.csv", "map.txt", "cam.yaml", ""}, Rigid3d()).ok());
  Dataset dataset;
  const Status status = LoadDataset(dir, &dataset);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(dataset.kind, Dataset::Kind::kSimulated);
  ASSERT_EQ(dataset.frames.size(), 30u);
  ASSERT_TRUE(dataset.groundtruth && dataset.prior);
  EXPECT_EQ(dataset.prior->size(), 30u);
  EXPECT_EQ(dataset.groundtruth->target_frame, "map");
  EXPECT_EQ(dataset.camera().width, 752);
  for (size_t i = 0; i < dataset.frames.size(); ++i) {
    EXPECT_EQ(dataset.frames[i].timestamp_ns, sim.frames[i].timestamp_ns);
    EXPECT_NEAR(dataset.groundtruth->poses[i].time_s, dataset.frames[i].time_s, 1e-6);
    std::vector<Segment2d> lines;
    ASSERT_TRUE(ReadLines2d(dataset.frames[i].lines_path, &lines).ok());
    EXPECT_EQ(lines.size(), sim.frames[i].observations.size());
  }
  std::string yaml;
  ASSERT_TRUE(ReadFileToString(dir / "simulation.yaml", &yaml).ok());
  for (const char* key : {"seed: 1", "observation_probability: 0.7", "noise_along_px: 3.0",
                          "Occlusion is NOT modelled", "prior_ate_rmse_m"}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key;
  }
  PointPairSet pairs;
  ASSERT_TRUE(ReadPointPairs(dir / "pnp_pairs.json", &pairs).ok());
  EXPECT_GE(pairs.pairs.size(), 6u);
}

TEST(SimulationRealData, V102PriorDriftsLikeVinsMonoAndLinesAreInView) {
  LINELOC_REQUIRE_DATA();
  const auto euroc = lineloc::testing::DataDir() / "euroc";
  LineMap map;
  CameraCalibration calibration, unused;
  PaperSettings settings;
  Trajectory gt;
  ASSERT_TRUE(ReadLineMap(euroc / "V1_room/line_3d.txt", &map).ok());
  ASSERT_TRUE(ReadCameraCalibration(euroc / "cam0_sensor.yaml", &calibration).ok());
  ASSERT_TRUE(
      ReadPaperSensorYaml(euroc / "V1_02_medium/sensor_original.yaml", &unused, &settings).ok());
  ASSERT_TRUE(ReadTrajectory(euroc / "V1_02_medium/groundtruth.csv", &gt).ok());
  EXPECT_NEAR(settings.map_from_gt_world.translation.x(), 0.1118, 1e-9);
  for (int seed = 1; seed <= 3; ++seed) {
    SimulationOptions options;
    options.seed = seed;
    Simulation sim;
    ASSERT_TRUE(Simulate(map, calibration, gt, settings.map_from_gt_world, options, &sim).ok());
    EXPECT_NEAR(sim.frames.size(), 1670, 5);
    EXPECT_GT(sim.statistics.prior_ate_rmse_m, 0.15) << "seed " << seed;
    EXPECT_LT(sim.statistics.prior_ate_rmse_m, 0.73) << "seed " << seed;
    EXPECT_GT(sim.statistics.mean_visible_lines, 40);
    EXPECT_EQ(sim.statistics.frames_below_8_segments, 0);
  }
}

}  // namespace
}  // namespace lineloc::core
