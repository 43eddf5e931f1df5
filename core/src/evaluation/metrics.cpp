// ATE / RPE with evo's definitions (see evaluation.h).
#include "lineloc/core/evaluation/evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace lineloc::core {
namespace {

std::string Format(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c, d);
  return buffer;
}

double Rmse(const std::vector<double>& errors) {
  double sum = 0;
  for (double e : errors) sum += e * e;
  return errors.empty() ? 0.0 : std::sqrt(sum / errors.size());
}

// Relative error E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) of one pair.
Rigid3d RelativePoseError(const std::vector<Rigid3d>& reference,
                          const std::vector<Rigid3d>& estimate, int i, int j) {
  const Rigid3d reference_delta = reference[i].Inverse() * reference[j];
  const Rigid3d estimate_delta = estimate[i].Inverse() * estimate[j];
  return reference_delta.Inverse() * estimate_delta;
}

// Pairs (i, j) by travelled reference path, as evo's filter_pairs_by_path.
std::vector<std::pair<int, int>> PairsByPath(const std::vector<Rigid3d>& reference, double length,
                                             double tolerance, bool all_pairs) {
  std::vector<double> path(reference.size(), 0.0);
  for (size_t k = 1; k < reference.size(); ++k) {
    path[k] = path[k - 1] + (reference[k].translation - reference[k - 1].translation).norm();
  }
  std::vector<std::pair<int, int>> pairs;
  const int n = static_cast<int>(reference.size());
  if (all_pairs) {
    for (int i = 0; i < n; ++i) {
      const auto first = path.begin() + i + 1;
      const int upper =
          static_cast<int>(std::lower_bound(first, path.end(), path[i] + length) - path.begin());
      int best = -1;
      double best_residual = tolerance;
      for (int j : {upper - 1, upper}) {
        if (j <= i || j >= n) continue;
        const double residual = std::abs(path[j] - path[i] - length);
        if (residual <= best_residual) best_residual = residual, best = j;
      }
      if (best >= 0) pairs.emplace_back(i, best);
    }
    return pairs;
  }
  std::vector<int> ids;
  double current = 0.0;
  for (int k = 0; k < n; ++k) {
    if (k > 0) current += path[k] - path[k - 1];
    if (current >= length) {
      ids.push_back(k);
      current = 0.0;
    }
  }
  for (size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
  return pairs;
}

// Unaligned vs SE3-aligned error: a huge gap means the ground truth is in another frame.
FrameCheck CheckFrames(const AssociatedPoses& poses, const std::vector<Eigen::Vector3d>& est,
                       const std::vector<Eigen::Vector3d>& ref, const EvaluationOptions& options) {
  FrameCheck check;
  std::vector<double> unaligned, unaligned_rot, aligned;
  for (size_t i = 0; i < est.size(); ++i) {
    unaligned.push_back((est[i] - ref[i]).norm());
    unaligned_rot.push_back(
        RotationDistanceDeg(poses.reference[i].rotation, poses.estimate[i].rotation));
  }
  check.unaligned_rmse_m = Rmse(unaligned);
  check.unaligned_rotation_rmse_deg = Rmse(unaligned_rot);
  const StatusOr<Sim3d> se3 = UmeyamaAlignment(est, ref, false);
  if (!se3.ok()) return check;  // degenerate geometry: nothing to compare against
  for (size_t i = 0; i < est.size(); ++i) aligned.push_back((*se3 * est[i] - ref[i]).norm());
  check.se3_rmse_m = Rmse(aligned);
  check.se3_rotation_deg = RotationDistanceDeg(se3->rigid.rotation, Eigen::Quaterniond::Identity());
  check.se3_translation_m = se3->rigid.translation.norm();
  const double u = check.unaligned_rmse_m, a = check.se3_rmse_m;
  if (u > options.frame_mismatch_absolute_m ||
      (u > options.frame_mismatch_min_m && u > options.frame_mismatch_ratio * a)) {
    check.mismatch = true;
    check.message = Format(
        "the ground truth looks like it is in another frame: unaligned ATE %.3f m vs %.3f m after "
        "the best rigid alignment (which rotates by %.2f deg and moves by %.3f m); check --bias "
        "and the ground-truth file, or align explicitly",
        u, a, check.se3_rotation_deg, check.se3_translation_m);
  } else if (check.unaligned_rotation_rmse_deg > options.frame_mismatch_rotation_deg) {
    check.mismatch = true;
    check.message = Format(
        "orientations differ by %.1f deg RMS while positions agree to %.3f m: the estimate may be "
        "a camera pose and the ground truth a body pose (see --est-frame)",
        check.unaligned_rotation_rmse_deg, u);
  }
  return check;
}

}  // namespace

ErrorStatistics ComputeErrorStatistics(const std::vector<double>& errors) {
  ErrorStatistics s;
  s.count = static_cast<int>(errors.size());
  if (errors.empty()) return s;
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  s.min = sorted.front();
  s.max = sorted.back();
  s.median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  s.mean = std::accumulate(sorted.begin(), sorted.end(), 0.0) / n;
  s.rmse = Rmse(sorted);
  double var = 0;
  for (double e : sorted) var += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(var / n);
  return s;
}

RelativeError ComputeRelativeError(const std::vector<Rigid3d>& reference,
                                   const std::vector<Rigid3d>& estimate, double segment_length_m,
                                   double relative_tolerance, bool all_pairs) {
  LINELOC_CHECK(reference.size() == estimate.size());
  RelativeError result;
  result.segment_length_m = segment_length_m;
  std::vector<double> translation, rotation;
  for (const auto& [i, j] :
       PairsByPath(reference, segment_length_m, relative_tolerance * segment_length_m, all_pairs)) {
    const Rigid3d error = RelativePoseError(reference, estimate, i, j);
    translation.push_back(error.translation.norm());
    rotation.push_back(RotationDistanceDeg(error.rotation, Eigen::Quaterniond::Identity()));
  }
  result.translation_m = ComputeErrorStatistics(translation);
  result.rotation_deg = ComputeErrorStatistics(rotation);
  return result;
}

bool EvaluationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(max_time_diff_s > 0)) return fail("max_time_diff_s must be > 0 seconds");
  if (align_first < 0) return fail("align_first must be >= 0 (0 = all poses)");
  if (align_first > 0 && align_first < 3) return fail("align_first must be >= 3 poses");
  for (double length : rpe_lengths_m) {
    if (!(length > 0) || !std::isfinite(length)) return fail("RPE segment lengths must be > 0 m");
  }
  if (!(rpe_relative_tolerance > 0 && rpe_relative_tolerance < 1)) {
    return fail("rpe_relative_tolerance must be in (0, 1)");
  }
  if (!(frame_mismatch_ratio > 1)) return fail("frame_mismatch_ratio must be > 1");
  if (!(min_coverage >= 0 && min_coverage <= 1)) return fail("min_coverage must be in [0, 1]");
  return true;
}

StatusOr<EvaluationResult> EvaluateTrajectory(const Trajectory& estimate,
                                              const Trajectory& reference,
                                              const EvaluationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("evaluation options: " + error);
  AssociatedPoses poses;
  LINELOC_RETURN_IF_ERROR(
      AssociateByTimestamp(estimate, reference, options.max_time_diff_s, &poses));
  EvaluationResult result;
  result.alignment = options.alignment;
  result.matched_poses = static_cast<int>(poses.times_s.size());
  result.estimate_poses = poses.estimate_total;
  result.reference_poses = poses.reference_total;
  result.times_s = poses.times_s;
  std::vector<Eigen::Vector3d> est, ref;
  for (int i = 0; i < result.matched_poses; ++i) {
    est.push_back(poses.estimate[i].translation);
    ref.push_back(poses.reference[i].translation);
  }
  result.frame_check = CheckFrames(poses, est, ref, options);
  if (options.alignment != AlignmentMode::kNone) {
    const int n = options.align_first > 0 ? std::min(options.align_first, result.matched_poses)
                                          : result.matched_poses;
    const StatusOr<Sim3d> alignment =
        UmeyamaAlignment({est.begin(), est.begin() + n}, {ref.begin(), ref.begin() + n},
                         options.alignment == AlignmentMode::kSim3);
    if (!alignment.ok()) return alignment.status();
    result.reference_from_estimate = *alignment;
    result.aligned_on = n;
  }
  std::vector<Rigid3d> aligned;
  for (int i = 0; i < result.matched_poses; ++i) {
    aligned.push_back(result.reference_from_estimate.Apply(poses.estimate[i]));
    result.estimate_positions.push_back(aligned.back().translation);
    result.reference_positions.push_back(ref[i]);
    result.translation_errors_m.push_back((aligned.back().translation - ref[i]).norm());
    result.rotation_errors_deg.push_back(
        RotationDistanceDeg(poses.reference[i].rotation, aligned.back().rotation));
    if (i > 0) result.reference_path_length_m += (ref[i] - ref[i - 1]).norm();
  }
  result.ate_translation_m = ComputeErrorStatistics(result.translation_errors_m);
  result.ate_rotation_deg = ComputeErrorStatistics(result.rotation_errors_deg);
  for (double length : options.rpe_lengths_m) {
    result.rpe.push_back(ComputeRelativeError(
        poses.reference, aligned, length, options.rpe_relative_tolerance, options.rpe_all_pairs));
    if (result.rpe.back().translation_m.count == 0) {
      result.warnings.push_back(
          Format("RPE %.1f m: no pose pair travels that far (the reference "
                 "path is %.1f m)",
                 length, result.reference_path_length_m));
    }
  }
  const int outside = poses.estimate_total - poses.estimate_in_overlap;
  if (outside > (1.0 - options.min_coverage) * poses.estimate_total) {
    result.warnings.push_back(Format(
        "%.0f of %.0f estimate poses lie outside the reference's time span: the trajectories do "
        "not cover each other",
        outside, poses.estimate_total));
  }
  const int pairable = std::min(poses.estimate_in_overlap, poses.reference_in_overlap);
  if (result.matched_poses < options.min_coverage * pairable) {
    result.warnings.push_back(
        Format("only %.0f poses pair within %.3f s although %.0f could: the stamps do not line up "
               "(different clocks or rates?)",
               result.matched_poses, options.max_time_diff_s, pairable));
  }
  const double span = reference.Duration();
  const double covered = result.times_s.back() - result.times_s.front();
  if (span > 0 && covered < options.min_coverage * span) {
    result.warnings.push_back(
        Format("the estimate covers %.1f s of the reference's %.1f s: the "
               "trajectories do not cover each other",
               covered, span));
  }
  if (result.frame_check.mismatch && options.alignment == AlignmentMode::kNone) {
    result.warnings.push_back(result.frame_check.message);
  }
  return result;
}

}  // namespace lineloc::core
