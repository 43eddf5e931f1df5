// Text table and JSON of an EvaluationResult.
#include "lineloc/core/evaluation/evaluation.h"

#include <nlohmann/json.hpp>

#include <cstdarg>
#include <cstdio>

namespace lineloc::core {
namespace {

void Append(std::string* out, const char* format, ...) __attribute__((format(printf, 2, 3)));
void Append(std::string* out, const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  *out += buffer;
}

nlohmann::json StatisticsJson(const ErrorStatistics& s) {
  return {{"count", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"std", s.std},     {"min", s.min},   {"max", s.max}};
}

}  // namespace

std::string FormatEvaluationTable(const EvaluationResult& r) {
  std::string out;
  Append(&out, "matched poses: %d of %d estimate / %d reference; reference path %.2f m\n",
         r.matched_poses, r.estimate_poses, r.reference_poses, r.reference_path_length_m);
  if (r.alignment == AlignmentMode::kNone) {
    Append(&out, "alignment: none\n");
  } else {
    Append(&out,
           "alignment: %s on the first %d poses (rotation %.3f deg, translation %.3f m, "
           "scale %.5f)\n",
           AlignmentModeName(r.alignment), r.aligned_on,
           RotationDistanceDeg(r.reference_from_estimate.rigid.rotation,
                               Eigen::Quaterniond::Identity()),
           r.reference_from_estimate.rigid.translation.norm(), r.reference_from_estimate.scale);
  }
  Append(&out, "\n%-16s %9s %9s %9s %9s %9s\n", "ATE", "rmse", "mean", "median", "std", "max");
  const ErrorStatistics& t = r.ate_translation_m;
  const ErrorStatistics& q = r.ate_rotation_deg;
  Append(&out, "%-16s %9.4f %9.4f %9.4f %9.4f %9.4f\n", "translation (m)", t.rmse, t.mean, t.median,
         t.std, t.max);
  Append(&out, "%-16s %9.4f %9.4f %9.4f %9.4f %9.4f\n", "rotation (deg)", q.rmse, q.mean, q.median,
         q.std, q.max);
  if (!r.rpe.empty()) {
    Append(&out, "\n%-10s %7s %12s %12s %12s %12s\n", "RPE seg m", "pairs", "trans rmse m",
           "trans mean m", "trans %", "rot rmse deg");
    for (const RelativeError& e : r.rpe) {
      Append(&out, "%-10.1f %7d %12.4f %12.4f %12.3f %12.4f\n", e.segment_length_m,
             e.translation_m.count, e.translation_m.rmse, e.translation_m.mean,
             100.0 * e.translation_m.mean / e.segment_length_m, e.rotation_deg.rmse);
    }
  }
  const FrameCheck& f = r.frame_check;
  Append(&out, "\nframe check: unaligned ATE %.4f m, after best SE3 %.4f m%s\n", f.unaligned_rmse_m,
         f.se3_rmse_m, f.mismatch ? "  ** FRAME MISMATCH **" : "");
  return out;
}

std::string EvaluationJson(const EvaluationResult& r) {
  nlohmann::json rpe = nlohmann::json::array();
  for (const RelativeError& e : r.rpe) {
    rpe.push_back({{"segment_length_m", e.segment_length_m},
                   {"pairs", e.translation_m.count},
                   {"trans_rmse_m", e.translation_m.rmse},
                   {"trans_mean_m", e.translation_m.mean},
                   {"trans_median_m", e.translation_m.median},
                   {"trans_max_m", e.translation_m.max},
                   {"trans_mean_percent", 100.0 * e.translation_m.mean / e.segment_length_m},
                   {"rot_rmse_deg", e.rotation_deg.rmse},
                   {"rot_mean_deg", e.rotation_deg.mean},
                   {"rot_max_deg", e.rotation_deg.max}});
  }
  const Sim3d& a = r.reference_from_estimate;
  const Eigen::Quaterniond& q = a.rigid.rotation;
  const nlohmann::json json = {
      {"matched_poses", r.matched_poses},
      {"estimate_poses", r.estimate_poses},
      {"reference_poses", r.reference_poses},
      {"reference_path_length_m", r.reference_path_length_m},
      {"alignment", AlignmentModeName(r.alignment)},
      {"aligned_on", r.aligned_on},
      {"alignment_transform",
       {{"scale", a.scale},
        {"t", {a.rigid.translation.x(), a.rigid.translation.y(), a.rigid.translation.z()}},
        {"q_xyzw", {q.x(), q.y(), q.z(), q.w()}}}},
      {"ate_rmse_m", r.ate_translation_m.rmse},
      {"ate_mean_m", r.ate_translation_m.mean},
      {"ate_median_m", r.ate_translation_m.median},
      {"ate_std_m", r.ate_translation_m.std},
      {"ate_max_m", r.ate_translation_m.max},
      {"ate_rot_rmse_deg", r.ate_rotation_deg.rmse},
      {"ate_rot_mean_deg", r.ate_rotation_deg.mean},
      {"ate_rot_median_deg", r.ate_rotation_deg.median},
      {"ate_rot_max_deg", r.ate_rotation_deg.max},
      {"ate_translation", StatisticsJson(r.ate_translation_m)},
      {"ate_rotation", StatisticsJson(r.ate_rotation_deg)},
      {"rpe", rpe},
      {"frame_mismatch", r.frame_check.mismatch},
      {"frame_check",
       {{"unaligned_rmse_m", r.frame_check.unaligned_rmse_m},
        {"unaligned_rot_rmse_deg", r.frame_check.unaligned_rotation_rmse_deg},
        {"se3_rmse_m", r.frame_check.se3_rmse_m},
        {"se3_rotation_deg", r.frame_check.se3_rotation_deg},
        {"se3_translation_m", r.frame_check.se3_translation_m},
        {"message", r.frame_check.message}}},
      {"warnings", r.warnings},
  };
  return json.dump(2) + "\n";
}

}  // namespace lineloc::core
