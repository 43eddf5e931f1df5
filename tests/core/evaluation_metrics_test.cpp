// ATE / RPE / alignment / association against hand-computed answers (evo's definitions).
#include "lineloc/core/evaluation/evaluation.h"

#include "test_support.h"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>

namespace lineloc::core {
namespace {

Eigen::Quaterniond Yaw(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDegToRad, Eigen::Vector3d::UnitZ()));
}

// A non-planar loop: 100 poses over 10 s.
Trajectory Loop(int n = 100) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double a = 0.0628 * i;
    t.poses.push_back(
        {0.1 * i, Rigid3d(Yaw(a * kRadToDeg), Eigen::Vector3d(2 * std::cos(a), 2 * std::sin(a),
                                                              0.5 * std::sin(2 * a)))});
  }
  return t;
}

// Every pose mapped by a_from_b (a rigid or similarity change of the world frame).
Trajectory Mapped(const Trajectory& t, const Sim3d& a_from_b) {
  Trajectory out = t;
  for (StampedPose& p : out.poses) p.pose = a_from_b.Apply(p.pose);
  return out;
}

bool HasWarning(const EvaluationResult& r, const std::string& text) {
  for (const std::string& w : r.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

// Straight line along x, 1 m per pose, 11 poses.
Trajectory Line(double step_m, double yaw_step_deg) {
  Trajectory t;
  for (int i = 0; i <= 10; ++i) {
    t.poses.push_back({1.0 * i, Rigid3d(Yaw(yaw_step_deg * i), Eigen::Vector3d(step_m * i, 0, 0))});
  }
  return t;
}

TEST(EvaluationAte, PureOffsetIsItsLengthUnalignedAndZeroAligned) {
  const Trajectory gt = Loop();
  Sim3d offset;
  offset.rigid.translation = Eigen::Vector3d(0.3, -0.4, 0.0);  // 0.5 m
  const Trajectory est = Mapped(gt, offset);
  EvaluationOptions options;
  options.rpe_lengths_m = {2.0};
  auto r = EvaluateTrajectory(est, gt, options);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->matched_poses, 100);
  EXPECT_NEAR(r->ate_translation_m.rmse, 0.5, 1e-9);
  EXPECT_NEAR(r->ate_translation_m.max, 0.5, 1e-9);
  EXPECT_NEAR(r->ate_translation_m.median, 0.5, 1e-9);
  EXPECT_NEAR(r->ate_rotation_deg.rmse, 0.0, 1e-6);
  EXPECT_NEAR(r->rpe[0].translation_m.rmse, 0.0, 1e-9) << "an offset cancels in relative motion";
  EXPECT_GT(r->rpe[0].translation_m.count, 50);
  EXPECT_TRUE(r->frame_check.mismatch) << "a constant offset is what a missing --bias looks like";
  options.alignment = AlignmentMode::kSe3;
  r = EvaluateTrajectory(est, gt, options);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->ate_translation_m.rmse, 0.0, 1e-9);
  EXPECT_NEAR(r->reference_from_estimate.rigid.translation.x(), -0.3, 1e-9);
}

TEST(EvaluationAte, WorldRotationGivesHandComputedErrors) {
  // Four poses on a unit square at z = 0, estimate world rotated 90 degrees about z:
  // |Rz(90) p - p| = sqrt(2) |p| = sqrt(2) for unit-length p, and 0 at the origin.
  Trajectory gt;
  const Eigen::Vector3d ps[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 4; ++i) gt.poses.push_back({1.0 * i, Rigid3d(Yaw(0), ps[i])});
  Sim3d rotation;
  rotation.rigid.rotation = Yaw(90);
  const Trajectory est = Mapped(gt, rotation);
  EvaluationOptions options;
  options.rpe_lengths_m = {};
  auto r = EvaluateTrajectory(est, gt, options);
  ASSERT_TRUE(r.ok()) << r.status().message();
  // errors: 0, sqrt2, sqrt2, 0 (the z axis is fixed by a rotation about z)
  EXPECT_NEAR(r->translation_errors_m[1], std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(r->translation_errors_m[3], 0.0, 1e-9);
  EXPECT_NEAR(r->ate_translation_m.rmse, 1.0, 1e-9);  // sqrt((0+2+2+0)/4)
  EXPECT_NEAR(r->ate_translation_m.mean, std::sqrt(2.0) / 2, 1e-9);
  EXPECT_NEAR(r->ate_rotation_deg.rmse, 90.0, 1e-6);
  options.alignment = AlignmentMode::kSe3;
  r = EvaluateTrajectory(est, gt, options);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->ate_translation_m.rmse, 0.0, 1e-9);
  EXPECT_NEAR(r->ate_rotation_deg.rmse, 0.0, 1e-6);
}

TEST(EvaluationAte, ScaleIsRemovedOnlyBySim3) {
  const Trajectory gt = Loop();
  Sim3d scale;
  scale.scale = 2.0;
  const Trajectory est = Mapped(gt, scale);
  EvaluationOptions options;
  options.rpe_lengths_m = {};
  options.alignment = AlignmentMode::kSe3;
  auto r = EvaluateTrajectory(est, gt, options);
  ASSERT_TRUE(r.ok());
  EXPECT_GT(r->ate_translation_m.rmse, 0.5);
  options.alignment = AlignmentMode::kSim3;
  r = EvaluateTrajectory(est, gt, options);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->ate_translation_m.rmse, 0.0, 1e-9);
  EXPECT_NEAR(r->reference_from_estimate.scale, 0.5, 1e-12);
}

TEST(EvaluationAlignment, UmeyamaRecoversAKnownSim3) {
  std::vector<Eigen::Vector3d> source, target;
  Sim3d truth;
  truth.scale = 1.7;
  truth.rigid = Rigid3d(QuaternionFromAxisAngle(Eigen::Vector3d(0.3, -1.1, 0.7)),
                        Eigen::Vector3d(4.0, -2.0, 0.5));
  for (int i = 0; i < 20; ++i) {
    source.emplace_back(std::sin(1.3 * i), std::cos(0.7 * i), 0.1 * i);
    target.push_back(truth * source.back());
  }
  const StatusOr<Sim3d> sim3 = UmeyamaAlignment(source, target, true);
  ASSERT_TRUE(sim3.ok()) << sim3.status().message();
  EXPECT_NEAR(sim3->scale, 1.7, 1e-12);
  EXPECT_LT(RotationDistanceDeg(sim3->rigid.rotation, truth.rigid.rotation), 1e-8);
  EXPECT_LT((sim3->rigid.translation - truth.rigid.translation).norm(), 1e-10);
  const StatusOr<Sim3d> se3 = UmeyamaAlignment(source, target, false);
  ASSERT_TRUE(se3.ok());
  EXPECT_EQ(se3->scale, 1.0);
  EXPECT_LT(RotationDistanceDeg(se3->rigid.rotation, truth.rigid.rotation), 1e-8)
      << "the rotation does not depend on the scale";
}

TEST(EvaluationAlignment, CollinearPositionsAreRejected) {
  std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  const StatusOr<Sim3d> r = UmeyamaAlignment(line, line, false);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("collinear"), std::string::npos);
}

TEST(EvaluationAlignment, AlignFirstUsesOnlyTheFirstPoses) {
  Trajectory gt = Loop();
  Trajectory est = gt;
  for (size_t i = 50; i < est.size(); ++i) est.poses[i].pose.translation.z() += 0.2;
  EvaluationOptions options;
  options.rpe_lengths_m = {};
  options.alignment = AlignmentMode::kSe3;
  options.align_first = 50;
  auto r = EvaluateTrajectory(est, gt, options);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->aligned_on, 50);
  EXPECT_NEAR(r->translation_errors_m[10], 0.0, 1e-9);
  EXPECT_NEAR(r->translation_errors_m[80], 0.2, 1e-9);
}

TEST(EvaluationRpe, ScaleErrorOnAStraightLine) {
  // Estimate travels 1.1 m per reference metre: over 5 m the relative error is 0.5 m.
  const Trajectory gt = Line(1.0, 0.0), est = Line(1.1, 0.0);
  const RelativeError all = ComputeRelativeError(
      [&] {
        std::vector<Rigid3d> v;
        for (auto& p : gt.poses) v.push_back(p.pose);
        return v;
      }(),
      [&] {
        std::vector<Rigid3d> v;
        for (auto& p : est.poses) v.push_back(p.pose);
        return v;
      }(),
      5.0, 0.1, true);
  EXPECT_EQ(all.translation_m.count, 6);  // starts 0..5
  EXPECT_NEAR(all.translation_m.rmse, 0.5, 1e-9);
  EXPECT_NEAR(all.translation_m.max, 0.5, 1e-9);
  EXPECT_NEAR(all.rotation_deg.rmse, 0.0, 1e-9);
}

TEST(EvaluationRpe, YawDriftGivesHandComputedRelativeErrors) {
  // Same positions, estimate yaw drifts 1 degree per metre. evo's consecutive pairs for 5 m:
  // ids where the path reaches 5 m: 5 and 10 -> one pair (5, 10). E = Q_rel^-1 P_rel:
  // rotation 5 deg; translation |Rz(-5 deg)(5, 0, 0) - (5, 0, 0)| = 10 sin(2.5 deg).
  const Trajectory gt = Line(1.0, 0.0), est = Line(1.0, 1.0);
  std::vector<Rigid3d> q, p;
  for (auto& s : gt.poses) q.push_back(s.pose);
  for (auto& s : est.poses) p.push_back(s.pose);
  const RelativeError consecutive = ComputeRelativeError(q, p, 5.0, 0.1, false);
  ASSERT_EQ(consecutive.translation_m.count, 1);
  EXPECT_NEAR(consecutive.rotation_deg.rmse, 5.0, 1e-9);
  EXPECT_NEAR(consecutive.translation_m.rmse, 10 * std::sin(2.5 * kDegToRad), 1e-9);
  const RelativeError all = ComputeRelativeError(q, p, 5.0, 0.1, true);
  EXPECT_EQ(all.translation_m.count, 6);
  EXPECT_NEAR(all.rotation_deg.max, 5.0, 1e-9);
  // pair (i, i+5): translation error 10 sin(i / 2 deg), the largest at i = 5.
  EXPECT_NEAR(all.translation_m.max, 10 * std::sin(2.5 * kDegToRad), 1e-9);
  EXPECT_NEAR(all.translation_m.min, 0.0, 1e-9);
}

TEST(EvaluationAssociation, ToleranceDecidesWhichStampsPair) {
  const Trajectory gt = Loop();
  Trajectory est = gt;
  for (StampedPose& p : est.poses) p.time_s += 0.004;
  AssociatedPoses pairs;
  ASSERT_TRUE(AssociateByTimestamp(est, gt, 0.005, &pairs).ok());
  EXPECT_EQ(pairs.times_s.size(), 100u);
  const Status tight = AssociateByTimestamp(est, gt, 0.003, &pairs);
  EXPECT_FALSE(tight.ok());
  EXPECT_NE(tight.message().find("pair up"), std::string::npos) << tight.message();
}

TEST(EvaluationAssociation, DisjointTimeSpansAreAnError) {
  const Trajectory gt = Loop();
  Trajectory est = gt;
  for (StampedPose& p : est.poses) p.time_s += 100.0;
  const StatusOr<EvaluationResult> r = EvaluateTrajectory(est, gt, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("do not overlap in time"), std::string::npos);
}

TEST(EvaluationAssociation, PartialCoverageIsReported) {
  const Trajectory gt = Loop(100);
  Trajectory est = Loop(200);  // 20 s, the reference only 10 s
  const StatusOr<EvaluationResult> r = EvaluateTrajectory(est, gt, {});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->matched_poses, 100);
  EXPECT_TRUE(HasWarning(*r, "do not cover each other"));
}

TEST(EvaluationFrames, GroundTruthInAnotherFrameIsFlagged) {
  const Trajectory gt = Loop();
  Sim3d other;
  other.rigid = Rigid3d(Yaw(30), Eigen::Vector3d(2.0, 1.0, 0.0));
  Trajectory est = Mapped(gt, other);
  EvaluationOptions options;
  auto r = EvaluateTrajectory(est, gt, options);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->frame_check.mismatch);
  EXPECT_NEAR(r->frame_check.se3_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(r->frame_check.se3_rotation_deg, 30.0, 1e-6);
  EXPECT_TRUE(HasWarning(*r, "another frame"));
  const nlohmann::json json = nlohmann::json::parse(EvaluationJson(*r));
  EXPECT_TRUE(json["frame_mismatch"].get<bool>());
  // A tracked estimate with a few centimetres of noise is not flagged.
  est = gt;
  for (size_t i = 0; i < est.size(); ++i)
    est.poses[i].pose.translation.x() += 0.03 * std::sin(1.7 * i);
  r = EvaluateTrajectory(est, gt, options);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->frame_check.mismatch) << r->frame_check.message;
}

TEST(EvaluationReport, JsonTableAndPlotCarryTheNamedFields) {
  const Trajectory gt = Loop();
  Trajectory est = gt;
  for (size_t i = 0; i < est.size(); ++i) est.poses[i].pose.translation.y() += 0.01 * i;
  EvaluationOptions options;
  options.rpe_lengths_m = {2.0, 4.0};
  auto r = EvaluateTrajectory(est, gt, options);
  ASSERT_TRUE(r.ok());
  const nlohmann::json json = nlohmann::json::parse(EvaluationJson(*r));
  for (const char* key : {"ate_rmse_m", "ate_rot_rmse_deg", "ate_max_m", "rpe", "matched_poses"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  EXPECT_NEAR(json["ate_max_m"].get<double>(), 0.99, 1e-9);
  EXPECT_EQ(json["rpe"].size(), 2u);
  EXPECT_EQ(json["rpe"][1]["segment_length_m"].get<double>(), 4.0);
  const std::string table = FormatEvaluationTable(*r);
  EXPECT_NE(table.find("translation (m)"), std::string::npos);
  const auto png = lineloc::testing::TempDir("evaluation_plot") / "plot.png";
  ASSERT_TRUE(WriteEvaluationPlot(png, *r, "test").ok());
  const cv::Mat image = cv::imread(png.string());
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1600);
  EXPECT_LT(cv::mean(image)[0], 254.0) << "something was drawn";
}

}  // namespace
}  // namespace lineloc::core
