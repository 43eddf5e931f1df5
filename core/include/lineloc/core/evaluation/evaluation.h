#pragma once

#include "lineloc/core/rigid3.h"
#include "lineloc/core/status.h"
#include "lineloc/core/trajectory.h"

#include <filesystem>
#include <string>
#include <vector>

namespace lineloc::core {

// Trajectory evaluation with evo's definitions (github.com/MichaelGrupp/evo):
//  - association: each estimate pose is paired with the reference pose nearest in time, within a
//    tolerance, each reference pose used at most once (evo `associate_trajectories`, max_diff);
//  - alignment: Umeyama on the positions of the first N associated poses, applied to the estimate
//    (est' = s R est + t for positions, R R_est for orientations);
//  - ATE (evo APE): E_i = Q_i^-1 P'_i with Q the reference and P' the aligned estimate;
//    translation error |t(E_i)| = |t_Q - t_P'| in metres, rotation error angle(R(E_i)) in degrees;
//  - RPE (evo RPE, delta in metres of path travelled along the reference):
//    E_ij = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j), pairs (i, j) whose reference path length is the segment
//    length within a relative tolerance (evo `--all_pairs`, `rel_delta_tol` 0.1), or consecutive
//    pairs (evo's default) when all_pairs is off.

enum class AlignmentMode { kNone, kSe3, kSim3 };
const char* AlignmentModeName(AlignmentMode mode);
// "none", "se3", "sim3"; false for anything else.
bool ParseAlignmentMode(const std::string& text, AlignmentMode* mode);

// A similarity transform target_from_source: p_in_target = scale * (rotation * p_in_source) + t.
struct Sim3d {
  double scale = 1.0;
  Rigid3d rigid;

  Eigen::Vector3d operator*(const Eigen::Vector3d& p_in_source) const {
    return scale * (rigid.rotation * p_in_source) + rigid.translation;
  }
  // A pose source_from_body mapped to target_from_body (its position scaled, rotated, moved).
  Rigid3d Apply(const Rigid3d& source_from_body) const {
    return Rigid3d(rigid.rotation * source_from_body.rotation,
                   *this * source_from_body.translation);
  }
};

// Least-squares similarity (Umeyama 1991) with target_i ~ s R source_i + t; scale fixed to 1
// without with_scale. Needs >= 3 positions that are not collinear.
StatusOr<Sim3d> UmeyamaAlignment(const std::vector<Eigen::Vector3d>& source,
                                 const std::vector<Eigen::Vector3d>& target, bool with_scale);

// Poses of the two trajectories paired by timestamp.
struct AssociatedPoses {
  std::vector<double> times_s;    // the estimate's stamps
  std::vector<Rigid3d> estimate;  // as read: target_from_source of the estimate
  std::vector<Rigid3d> reference;
  int estimate_total = 0;  // poses in the estimate
  int reference_total = 0;
  int estimate_in_overlap = 0;   // estimate poses inside the reference's time span
  int reference_in_overlap = 0;  // reference poses inside the estimate's time span
};
// Errors when the time spans do not overlap or fewer than 3 poses pair up.
Status AssociateByTimestamp(const Trajectory& estimate, const Trajectory& reference,
                            double max_time_diff_s, AssociatedPoses* associated);

struct ErrorStatistics {
  int count = 0;
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
};
ErrorStatistics ComputeErrorStatistics(const std::vector<double>& errors);

struct RelativeError {
  double segment_length_m = 0;
  ErrorStatistics translation_m;
  ErrorStatistics rotation_deg;
};

// Relative errors of aligned estimate poses against reference poses (same length, same order).
RelativeError ComputeRelativeError(const std::vector<Rigid3d>& reference,
                                   const std::vector<Rigid3d>& estimate, double segment_length_m,
                                   double relative_tolerance, bool all_pairs);

struct EvaluationOptions {
  double max_time_diff_s = 0.01;  // association tolerance, seconds (evo's default)
  AlignmentMode alignment = AlignmentMode::kNone;
  int align_first = 0;  // align on the first N associated poses; 0 = all
  std::vector<double> rpe_lengths_m = {7, 15, 22, 30, 37};
  double rpe_relative_tolerance = 0.1;  // accepted |path - length| / length
  bool rpe_all_pairs = true;            // every start pose (evo --all_pairs); else consecutive
  // Ground truth in another frame: flagged when the unaligned ATE exceeds ratio x the SE3-aligned
  // ATE and min_m, or exceeds absolute_m, or the unaligned rotation RMSE exceeds rotation_deg.
  double frame_mismatch_ratio = 10.0;
  double frame_mismatch_min_m = 0.05;
  double frame_mismatch_absolute_m = 5.0;
  double frame_mismatch_rotation_deg = 30.0;
  double min_coverage = 0.9;  // warn when fewer estimate poses than this fraction match

  bool IsValid(std::string* error) const;
};

// Whether the two trajectories look like they are expressed in different frames.
struct FrameCheck {
  bool mismatch = false;
  double unaligned_rmse_m = 0;
  double unaligned_rotation_rmse_deg = 0;
  double se3_rmse_m = 0;        // after SE3 alignment on all associated poses
  double se3_rotation_deg = 0;  // size of that best rigid transform
  double se3_translation_m = 0;
  std::string message;  // why, when mismatch
};

struct EvaluationResult {
  AlignmentMode alignment = AlignmentMode::kNone;
  int aligned_on = 0;             // poses used for the alignment
  Sim3d reference_from_estimate;  // the alignment applied to the estimate
  int matched_poses = 0;
  int estimate_poses = 0;
  int reference_poses = 0;
  double reference_path_length_m = 0;  // along the associated reference poses
  std::vector<double> times_s;
  std::vector<Eigen::Vector3d> estimate_positions;  // aligned
  std::vector<Eigen::Vector3d> reference_positions;
  std::vector<double> translation_errors_m;
  std::vector<double> rotation_errors_deg;
  ErrorStatistics ate_translation_m;
  ErrorStatistics ate_rotation_deg;
  std::vector<RelativeError> rpe;
  FrameCheck frame_check;
  std::vector<std::string> warnings;  // coverage, frames, RPE lengths without pairs
};

StatusOr<EvaluationResult> EvaluateTrajectory(const Trajectory& estimate,
                                              const Trajectory& reference,
                                              const EvaluationOptions& options);

// A readable table of the result (ATE, RPE, alignment, warnings).
std::string FormatEvaluationTable(const EvaluationResult& result);
// The result's named fields as JSON text: ate_rmse_m, ate_mean_m, ate_median_m, ate_max_m,
// ate_rot_rmse_deg, ..., rpe [{segment_length_m, pairs, trans_rmse_m, ...}], matched_poses,
// alignment, frame_mismatch, warnings.
std::string EvaluationJson(const EvaluationResult& result);

// A PNG: top-down trajectory (reference grey, estimate coloured by translation error, colour bar)
// and translation / rotation error over time, with axes, ticks and labels.
Status WriteEvaluationPlot(const std::filesystem::path& png_path, const EvaluationResult& result,
                           const std::string& title);

}  // namespace lineloc::core
