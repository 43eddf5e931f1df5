// Single-frame registration (coarse chamfer alignment + point-to-line refinement) on synthetic
// scenes with known answers, and on a real EuRoC frame.
#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/io.h"
#include "lineloc/core/registration/registration.h"
#include "lineloc/core/tracking/synthetic_scene.h"

#include "test_support.h"
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace lineloc::core {
namespace {

TEST(LineDistanceField, DistancesRespectDirectionBins) {
  const Camera camera = MakeSyntheticCamera();
  ChamferAlignmentOptions options;
  options.field_scale = 1.0;
  const LineDistanceField field(
      camera, {Segment2d({100, 200}, {400, 200}), Segment2d({600, 50}, {600, 400})}, options);
  double d = 0.0;
  Eigen::Vector2d grad;
  ASSERT_TRUE(field.Distance({250, 210}, 0.0, &d, &grad));
  EXPECT_NEAR(d, 10.0, 0.6);
  EXPECT_NEAR(grad.y(), 1.0, 0.1);  // moving down goes away from the horizontal line
  ASSERT_TRUE(field.Distance({250, 210}, 180.0, &d));  // undirected: 180 is 0
  EXPECT_NEAR(d, 10.0, 0.6);
  // Looking for a vertical line from the same point finds the one at x = 600.
  ASSERT_TRUE(field.Distance({250, 210}, 90.0, &d));
  EXPECT_NEAR(d, 350.0, 1.0);
  EXPECT_FALSE(field.Distance({-1000, 0}, 0.0, &d));
  EXPECT_TRUE(field.InFootprint({10, 10}));
  EXPECT_FALSE(field.InFootprint({-20, 10}));
}

struct Scene {
  LineMap map;
  Camera camera;
  Rigid3d cam_from_map;
  std::vector<Segment2d> lines;
};

// The synthetic room seen from the first trajectory pose, with clutter: a near-parallel copy
// 6-12 px away of every third line, and random segments.
Scene MakeScene() {
  Scene s;
  s.map = MakeSyntheticRoomMap(3);
  s.camera = MakeSyntheticCamera();
  const Trajectory trajectory = MakeSyntheticTrajectory(1, Eigen::Vector3d(0, 0, 1.4), 0.8);
  s.cam_from_map = (trajectory.poses[0].pose * MakeSyntheticBodyFromCam()).Inverse();
  s.lines = ObserveMapLines(s.map, s.camera, s.cam_from_map, 25.0, 0.5, 7);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> offset(6.0, 12.0), x(0, 752), y(0, 480);
  const size_t observed = s.lines.size();
  for (size_t i = 0; i < observed; i += 3) {
    const Segment2d& l = s.lines[i];
    const Eigen::Vector2d normal(-l.Direction().y(), l.Direction().x());
    s.lines.emplace_back(l.p1 + offset(rng) * normal, l.p2 + offset(rng) * normal);
  }
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector2d a(x(rng), y(rng));
    s.lines.emplace_back(a, a + Eigen::Vector2d(x(rng) - 376, y(rng) - 240) * 0.3);
  }
  return s;
}

Rigid3d Perturb(const Rigid3d& cam_from_map, double rot_deg, double trans_m, std::mt19937* rng) {
  std::normal_distribution<double> n;
  const Eigen::Vector3d axis = Eigen::Vector3d(n(*rng), n(*rng), n(*rng)).normalized();
  const Eigen::Vector3d shift = Eigen::Vector3d(n(*rng), n(*rng), n(*rng)).normalized() * trans_m;
  const Rigid3d map_from_cam = cam_from_map.Inverse();
  return Rigid3d(QuaternionFromAxisAngle(axis * rot_deg * kDegToRad) * map_from_cam.rotation,
                 map_from_cam.translation + shift)
      .Inverse();
}

// From 3 deg / 10 cm every start reaches the pose registered from the truth (the optimum, which
// the noise and the near-parallel clutter move a little away from the truth).
TEST(Registration, ConvergesFromThreeDegreesAndTenCentimetres) {
  const Scene scene = MakeScene();
  ASSERT_GT(scene.lines.size(), 30u);
  Rigid3d optimum = scene.cam_from_map;
  ASSERT_TRUE(
      RegisterFrame(scene.map, scene.camera, scene.lines, RegistrationOptions(), &optimum).ok());
  EXPECT_LT(TranslationDistance(optimum.Inverse(), scene.cam_from_map.Inverse()), 0.01);
  EXPECT_LT(RotationDistanceDeg(optimum.Inverse(), scene.cam_from_map.Inverse()), 0.3);
  std::mt19937 rng(2);
  for (int trial = 0; trial < 4; ++trial) {
    Rigid3d cam_from_map = Perturb(scene.cam_from_map, 3.0, 0.10, &rng);
    RegistrationSummary summary;
    ASSERT_TRUE(RegisterFrame(scene.map, scene.camera, scene.lines, RegistrationOptions(),
                              &cam_from_map, &summary)
                    .ok());
    const Rigid3d result = cam_from_map.Inverse(), target = optimum.Inverse();
    EXPECT_LT(TranslationDistance(result, target), 0.001) << summary.BriefReport();
    EXPECT_LT(RotationDistanceDeg(result, target), 0.01) << summary.BriefReport();
    EXPECT_GE(summary.final_pairs, 8);
    EXPECT_FALSE(summary.chamfer.stages.empty());
  }
}

// One field built for the frame and shared by several starts (the tracker's recovery) registers
// each start exactly as RegisterFrame building its own field does; the shared overload reports no
// field time of its own, the other does.
TEST(Registration, ASharedFieldRegistersEveryStartAsItsOwnFieldDoes) {
  const Scene scene = MakeScene();
  const RegistrationOptions options;
  const LineDistanceField field(scene.camera, scene.lines, options.chamfer);
  ASSERT_EQ(field.lines().size(), scene.lines.size());
  std::mt19937 rng(7);
  for (int trial = 0; trial < 3; ++trial) {
    const Rigid3d start = Perturb(scene.cam_from_map, 4.0, 0.15, &rng);
    Rigid3d own = start, shared = start;
    RegistrationSummary own_summary, shared_summary;
    ASSERT_TRUE(
        RegisterFrame(scene.map, scene.camera, scene.lines, options, &own, &own_summary).ok());
    ASSERT_TRUE(
        RegisterFrame(scene.map, scene.camera, field, options, &shared, &shared_summary).ok());
    EXPECT_EQ(TranslationDistance(own, shared), 0.0) << trial;
    EXPECT_EQ(RotationDistanceDeg(own, shared), 0.0) << trial;
    EXPECT_EQ(own_summary.final_pairs, shared_summary.final_pairs);
    EXPECT_EQ(own_summary.chamfer.iterations, shared_summary.chamfer.iterations);
    EXPECT_GT(TranslationDistance(own, start), 0.01);  // it did register
    EXPECT_GT(own_summary.chamfer.field_ms, 0.0);
    EXPECT_EQ(shared_summary.chamfer.field_ms, 0.0);
  }
  RegistrationOptions bad;
  bad.refinement.rounds = 0;
  Rigid3d pose = scene.cam_from_map;
  EXPECT_FALSE(RegisterFrame(scene.map, scene.camera, field, bad, &pose).ok());
}

// The line support at the true pose explains the observed lines (the clutter copies and random
// segments are the rest of the detected length) and falls off at a few centimetres or degrees:
// the score that chooses between translation hypotheses.
TEST(LineSupport, PeaksAtTheTruePose) {
  const Scene scene = MakeScene();
  const LineSupport truth =
      ScoreLineSupport(scene.map, scene.camera, scene.lines, scene.cam_from_map, 3.0, 3.0);
  EXPECT_GT(truth.Fraction(), 0.35);  // 0.43
  EXPECT_LE(truth.Fraction(), 1.0);
  EXPECT_GT(truth.supported_lines, 20);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 3; ++trial) {
    const Rigid3d off = Perturb(scene.cam_from_map, 1.0, 0.05, &rng);
    const double fraction =
        ScoreLineSupport(scene.map, scene.camera, scene.lines, off, 3.0, 3.0).Fraction();
    EXPECT_LT(fraction, 0.5 * truth.Fraction()) << trial;
  }
  const Rigid3d turned(QuaternionFromAxisAngle({0, 70 * kDegToRad, 0}), Eigen::Vector3d::Zero());
  EXPECT_LT(
      ScoreLineSupport(scene.map, scene.camera, scene.lines, turned * scene.cam_from_map, 3.0, 3.0)
          .Fraction(),
      0.1 * truth.Fraction());
  EXPECT_EQ(ScoreLineSupport(scene.map, scene.camera, {}, scene.cam_from_map, 3.0, 3.0).Fraction(),
            0.0);
}

// A start 0.6 m off with the rotation 1 degree off, far outside the registration's basin: the
// position search about it (the full grid, and coarse to fine) puts a position within a grid
// step or so of the truth first, and the registration from there reaches the optimum (recovery
// after a long lost stretch, RecoveryOptions::position_search_radius_m).
TEST(PositionSearch, FindsTheCameraSixtyCentimetresOff) {
  const Scene scene = MakeScene();
  Rigid3d optimum = scene.cam_from_map;
  ASSERT_TRUE(
      RegisterFrame(scene.map, scene.camera, scene.lines, RegistrationOptions(), &optimum).ok());
  const RegistrationOptions registration;
  const LineDistanceField field(scene.camera, scene.lines, registration.chamfer);
  PositionSearchOptions search;  // 1 m radius, 0.1 m steps
  search.min_separation_m = 0.3;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 6; ++trial) {
    search.coarse = trial >= 3;  // the last three coarse to fine
    const Rigid3d start = Perturb(scene.cam_from_map, 1.0, 0.6, &rng);
    const std::vector<PositionCandidate> candidates =
        SearchPositions(scene.map, scene.camera, field, registration.chamfer, search, start);
    ASSERT_EQ(candidates.size(), 3u);
    for (size_t i = 1; i < candidates.size(); ++i) {  // best first, apart
      EXPECT_LE(candidates[i].score, candidates[i - 1].score);
      EXPECT_GE(TranslationDistance(candidates[i].cam_from_map.Inverse(),
                                    candidates[0].cam_from_map.Inverse()),
                0.3 - 1e-9);
      EXPECT_LT(RotationDistanceDeg(candidates[i].cam_from_map, start), 1e-9);  // rotation kept
    }
    // The best lies near the truth; registered from it, the optimum.
    const Rigid3d best = candidates[0].cam_from_map;
    EXPECT_LT(TranslationDistance(best.Inverse(), scene.cam_from_map.Inverse()), 0.15) << trial;
    Rigid3d registered = best;
    ASSERT_TRUE(
        RegisterFrame(scene.map, scene.camera, scene.lines, registration, &registered).ok());
    EXPECT_LT(TranslationDistance(registered.Inverse(), optimum.Inverse()), 0.001) << trial;
  }
  // Nothing to search with: no candidates.
  search.keep = 0;
  EXPECT_TRUE(SearchPositions(scene.map, scene.camera, field, registration.chamfer, search,
                              scene.cam_from_map)
                  .empty());
}

TEST(Registration, RejectsBadOptionsAndCameras) {
  const Scene scene = MakeScene();
  Rigid3d pose = scene.cam_from_map;
  RegistrationOptions options;
  options.chamfer.end_truncation_px = 50.0;  // above the start truncation
  EXPECT_FALSE(RegisterFrame(scene.map, scene.camera, scene.lines, options, &pose).ok());
  options = RegistrationOptions();
  options.refinement.rounds = 0;
  EXPECT_FALSE(RegisterFrame(scene.map, scene.camera, scene.lines, options, &pose).ok());
  Camera broken = scene.camera;
  broken.fx = 0;
  EXPECT_FALSE(RegisterFrame(scene.map, broken, scene.lines, RegistrationOptions(), &pose).ok());
}

TEST(Registration, LeavesThePoseWithoutLines) {
  const Scene scene = MakeScene();
  Rigid3d pose = scene.cam_from_map;
  RegistrationSummary summary;
  ASSERT_TRUE(
      RegisterFrame(scene.map, scene.camera, {}, RegistrationOptions(), &pose, &summary).ok());
  EXPECT_LT(TranslationDistance(pose, scene.cam_from_map), 1e-12);
  EXPECT_EQ(summary.final_pairs, 0);
}

}  // namespace
}  // namespace lineloc::core

namespace lineloc::core {
namespace {

// A real frame of euroc_v101_micro: the map, its ground-truth pose and its detected lines
// (default detector).
struct RealFrame {
  Dataset dataset;
  LineMap map;
  Rigid3d map_from_cam_gt;
  std::vector<Segment2d> lines;
};

void LoadRealFrame(size_t index, RealFrame* f) {
  ASSERT_TRUE(LoadDataset(lineloc::testing::DataDir() / "euroc_v101_micro", &f->dataset).ok());
  ASSERT_TRUE(ReadLineMap(lineloc::testing::DataDir() / "euroc/V1_room/line_3d.txt", &f->map).ok());
  ASSERT_GT(f->dataset.frames.size(), index);
  const DatasetFrame& frame = f->dataset.frames[index];
  // data/README.md: V1_01 vicon2gt ground truth with the identity bias is body in map.
  const auto map_from_body = f->dataset.groundtruth->AtOrBefore(frame.time_s);
  ASSERT_TRUE(map_from_body.has_value());
  f->map_from_cam_gt = *map_from_body * f->dataset.body_from_cam();
  GrayImage image;
  ASSERT_TRUE(ReadGrayImage(frame.image_path, &image).ok());
  std::unique_ptr<LineDetector> detector;
  ASSERT_TRUE(LineDetector::Create(LineDetectorOptions(), &f->dataset.camera(), &detector).ok());
  ASSERT_TRUE(detector->Detect(image.View(), &f->lines).ok());
}

// A real EuRoC frame: detect with the default detector, register from ground truth moved by
// 3 deg / 10 cm; the result lies within protocol B's success bounds (5 cm, 1 deg).
TEST(RegistrationReal, RealFrameFromThreeDegreesAndTenCentimetres) {
  LINELOC_REQUIRE_DATA();
  RealFrame f;
  ASSERT_NO_FATAL_FAILURE(LoadRealFrame(40, &f));
  std::mt19937 rng(4);
  for (int trial = 0; trial < 2; ++trial) {
    Rigid3d cam_from_map = Perturb(f.map_from_cam_gt.Inverse(), 3.0, 0.10, &rng);
    RegistrationSummary summary;
    ASSERT_TRUE(RegisterFrame(f.map, f.dataset.camera(), f.lines, RegistrationOptions(),
                              &cam_from_map, &summary)
                    .ok());
    EXPECT_LT(TranslationDistance(cam_from_map.Inverse(), f.map_from_cam_gt), 0.05)
        << summary.BriefReport();
    EXPECT_LT(RotationDistanceDeg(cam_from_map.Inverse(), f.map_from_cam_gt), 1.0)
        << summary.BriefReport();
  }
}

// Protocol B's 5 deg / 20 cm case of one frame: the frame, its optimum (registered from ground
// truth with `options`) and the bench's seed-1 start for it (Perturb draws like lineloc-bench
// register's Perturbed).
struct BenchCase {
  RealFrame f;
  Rigid3d optimum, start;

  // The distance (m) from the optimum of the registration from the start with `o`.
  double DistanceM(const RegistrationOptions& o, RegistrationSummary* summary = nullptr) const {
    Rigid3d result = start;
    EXPECT_TRUE(RegisterFrame(f.map, f.dataset.camera(), f.lines, o, &result, summary).ok());
    return TranslationDistance(result.Inverse(), optimum.Inverse());
  }
};

void LoadBenchCase(size_t frame, const RegistrationOptions& options, BenchCase* c) {
  ASSERT_NO_FATAL_FAILURE(LoadRealFrame(frame, &c->f));
  const Rigid3d cam_from_map_gt = c->f.map_from_cam_gt.Inverse();
  c->optimum = cam_from_map_gt;
  ASSERT_TRUE(
      RegisterFrame(c->f.map, c->f.dataset.camera(), c->f.lines, options, &c->optimum).ok());
  std::mt19937 rng(1);
  for (size_t i = 0; i <= frame; ++i) c->start = Perturb(cam_from_map_gt, 5.0, 0.2, &rng);
}

// Frame 25 from protocol B's seed-1 start at 5 deg / 20 cm: without the translation hypotheses
// the result stays 8 cm / 1.3 deg from the optimum (the rotation search absorbs the translation
// error into a rotation); with one 3x3 grid of them it reaches the optimum (1 cm / 0.2 deg, the
// bench's "converged").
TEST(RegistrationReal, TranslationHypothesesLeaveTheRotationTranslationValley) {
  LINELOC_REQUIRE_DATA();
  RegistrationOptions options;
  options.refinement.rounds = 4;          // the bench's setting
  options.chamfer.hypothesis_levels = 1;  // one 3x3 grid
  BenchCase c;
  ASSERT_NO_FATAL_FAILURE(LoadBenchCase(25, options, &c));
  RegistrationSummary summary;
  EXPECT_LT(c.DistanceM(options, &summary), 0.01) << summary.BriefReport();
  EXPECT_EQ(summary.chamfer.hypotheses, 9);
  RegistrationOptions without = options;
  without.chamfer.hypothesis_shift_m = 0.0;
  EXPECT_GT(c.DistanceM(without), 0.05);
}

// Frame 28 from protocol B's seed-1 start at 5 deg / 20 cm, default options: chosen by chamfer
// cost, or from a single grid, every hypothesis ended 0.07-0.3 m from the optimum; the line
// support selection over the two grid levels reaches it.
TEST(RegistrationReal, LineSupportSelectionConvergesFromFiveDegreesAndTwentyCentimetres) {
  LINELOC_REQUIRE_DATA();
  RegistrationOptions options;
  options.refinement.rounds = 4;  // the bench's setting
  BenchCase c;
  ASSERT_NO_FATAL_FAILURE(LoadBenchCase(28, options, &c));
  RegistrationSummary summary;
  EXPECT_LT(c.DistanceM(options, &summary), 0.01) << summary.BriefReport();
  EXPECT_EQ(summary.chamfer.hypotheses, 17);
  RegistrationOptions by_cost = options;
  by_cost.chamfer.hypothesis_selection = HypothesisSelection::kChamferCost;
  EXPECT_GT(c.DistanceM(by_cost, &summary), 0.05) << summary.BriefReport();
  RegistrationOptions one_level = options;
  one_level.chamfer.hypothesis_levels = 1;
  EXPECT_GT(c.DistanceM(one_level, &summary), 0.05) << summary.BriefReport();
}

// Frame 26 from protocol B's seed-1 start at 5 deg / 20 cm: the shrinking rounds end one pair
// apart from the optimum's (22 against 21) and 2.3 cm / 0.44 deg from it; the settle rounds
// (re-match at the result with the last gates until the pairs repeat) reach the optimum.
TEST(RegistrationReal, SettleRoundsEndAtTheOptimumsFixedPoint) {
  LINELOC_REQUIRE_DATA();
  RegistrationOptions options;
  options.refinement.rounds = 4;  // the bench's setting
  ASSERT_EQ(options.refinement.settle_rounds, 3);
  BenchCase settled;
  ASSERT_NO_FATAL_FAILURE(LoadBenchCase(26, options, &settled));
  RegistrationSummary summary;
  EXPECT_LT(settled.DistanceM(options, &summary), 0.01) << summary.BriefReport();
  EXPECT_LE(summary.refinement.size(), 7u);
  // The result is a fixed point: matching there with the last gates gives the solved pairs.
  Rigid3d result = settled.start;
  ASSERT_TRUE(RegisterFrame(settled.f.map, settled.f.dataset.camera(), settled.f.lines, options,
                            &result, &summary)
                  .ok());
  std::vector<VisibleLine> visible;
  ComputeVisibleLines(settled.f.map, settled.f.dataset.camera(), result,
                      options.refinement.visibility, &visible);
  std::vector<LineMatch> matches;
  MatchLines(settled.f.lines, visible, settled.f.dataset.camera(), result,
             options.refinement.matcher.Shrunk(std::pow(options.refinement.gate_shrink, 3)),
             &matches);
  EXPECT_EQ(static_cast<int>(matches.size()), summary.final_pairs);
  RegistrationOptions paper = options;
  paper.refinement.settle_rounds = 0;
  BenchCase plain;
  ASSERT_NO_FATAL_FAILURE(LoadBenchCase(26, paper, &plain));
  EXPECT_GT(plain.DistanceM(paper, &summary), 0.015) << summary.BriefReport();
}

}  // namespace
}  // namespace lineloc::core
