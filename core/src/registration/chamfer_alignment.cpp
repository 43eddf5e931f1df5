// Directional chamfer alignment of a camera pose to the detected lines' distance field.
#include "lineloc/core/options.h"
#include "lineloc/core/registration/registration.h"

#include "chamfer_system.h"
#include "map_samples.h"
#include "rotation_search.h"
#include "translation_hypotheses.h"
#include <Eigen/Dense>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace lineloc::core {
namespace internal {

ChamferSystem Evaluate(const std::vector<MapSample>& samples, const Camera& camera,
                       const LineDistanceField& field, const Rigid3d& cam_from_map, double tau,
                       double near, bool with_system) {
  ChamferSystem sys;
  const Eigen::Matrix3d r = cam_from_map.RotationMatrix();
  for (const MapSample& s : samples) {
    const Eigen::Vector3d p = r * s.p_in_map + cam_from_map.translation;
    Eigen::Vector2d u;
    double direction_deg = 0.0;
    double d = 0.0;
    Eigen::Vector2d grad;
    if (!ProjectSample(camera, p, r * s.direction_in_map, near, &u, &direction_deg) ||
        !field.InFootprint(u) || !field.Distance(u, direction_deg, &d, &grad)) {
      sys.cost += tau * tau;
      continue;
    }
    ++sys.in_view;
    sys.cost += std::min(d, tau) * std::min(d, tau);
    if (d >= tau) continue;
    ++sys.inliers;
    sys.inlier_sq += d * d;
    if (!with_system) continue;
    Eigen::Matrix<double, 2, 3> j_proj;
    j_proj << camera.fx / p.z(), 0, -camera.fx * p.x() / (p.z() * p.z()), 0, camera.fy / p.z(),
        -camera.fy * p.y() / (p.z() * p.z());
    Eigen::Matrix<double, 3, 6> j_point;
    j_point << 0, p.z(), -p.y(), 1, 0, 0, -p.z(), 0, p.x(), 0, 1, 0, p.y(), -p.x(), 0, 0, 0, 1;
    const Eigen::Matrix<double, 1, 6> j = grad.transpose() * j_proj * j_point;
    sys.h += j.transpose() * j;
    sys.g += j.transpose() * d;
  }
  return sys;
}

Rigid3d ApplyStep(const Eigen::Matrix<double, 6, 1>& step, const Rigid3d& cam_from_map) {
  const Rigid3d delta(QuaternionFromAxisAngle(step.head<3>()), step.tail<3>());
  return delta * cam_from_map;
}

// Levenberg-Marquardt on the truncated cost at one truncation; returns the iterations used.
int AlignStage(const std::vector<MapSample>& samples, const Camera& camera,
               const LineDistanceField& field, double tau, const ChamferAlignmentOptions& options,
               Rigid3d* cam_from_map) {
  double lambda = 1e-3;
  ChamferSystem sys =
      Evaluate(samples, camera, field, *cam_from_map, tau, options.near_plane_m, true);
  int iterations = 0;
  for (; iterations < options.iterations_per_stage; ++iterations) {
    if (sys.inliers < 12) break;
    bool improved = false;
    for (int attempt = 0; attempt < 6 && !improved; ++attempt) {
      Eigen::Matrix<double, 6, 6> damped = sys.h;
      damped.diagonal() += lambda * sys.h.diagonal() + Eigen::Matrix<double, 6, 1>::Constant(1e-9);
      const Eigen::Matrix<double, 6, 1> step = -damped.ldlt().solve(sys.g);
      if (!step.allFinite()) return iterations;
      const Rigid3d candidate = ApplyStep(step, *cam_from_map);
      const ChamferSystem next =
          Evaluate(samples, camera, field, candidate, tau, options.near_plane_m, true);
      if (next.cost < sys.cost) {
        *cam_from_map = candidate;
        sys = next;
        lambda = std::max(1e-6, lambda / 3.0);
        improved = true;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break;
  }
  return iterations;
}

}  // namespace internal
namespace {

using internal::ChamferSystem;
using internal::Evaluate;
using internal::MapSample;
using internal::SampleMapLines;

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

ChamferAlignmentSummary AlignToLineField(const LineMap& map, const Camera& camera,
                                         const LineDistanceField& field,
                                         const ChamferAlignmentOptions& options,
                                         Rigid3d* cam_from_map) {
  ChamferAlignmentSummary summary;
  const auto start = std::chrono::steady_clock::now();
  {
    const std::vector<MapSample> samples =
        SampleMapLines(map, camera, *cam_from_map, options.sample_spacing_px, options);
    const double tau = options.end_truncation_px;
    const ChamferSystem sys =
        Evaluate(samples, camera, field, *cam_from_map, tau, options.near_plane_m, false);
    summary.start = {tau, sys.in_view, sys.inliers,
                     sys.inliers ? std::sqrt(sys.inlier_sq / sys.inliers) : 0.0};
  }
  if (options.rotation_search) {
    internal::SearchRotation(map, camera, field, options, cam_from_map, &summary);
  }
  if (options.rotation_search && options.hypothesis_shift_m > 0.0) {
    internal::SelectTranslationHypothesis(map, camera, field, options, cam_from_map, &summary);
  }
  for (double tau = options.start_truncation_px;
       options.local_alignment && tau >= options.end_truncation_px - 1e-9;
       tau *= options.truncation_shrink) {
    const std::vector<MapSample> samples =
        SampleMapLines(map, camera, *cam_from_map, options.sample_spacing_px, options);
    summary.iterations += AlignStage(samples, camera, field, tau, options, cam_from_map);
    const ChamferSystem sys =
        Evaluate(samples, camera, field, *cam_from_map, tau, options.near_plane_m, false);
    summary.stages.push_back({tau, sys.in_view, sys.inliers,
                              sys.inliers ? std::sqrt(sys.inlier_sq / sys.inliers) : 0.0});
    if (options.truncation_shrink >= 1.0) break;
  }
  summary.align_ms = MsSince(start);
  return summary;
}

std::string ChamferAlignmentSummary::BriefReport() const {
  char head[96];
  std::snprintf(head, sizeof(head),
                "chamfer: start %d/%d in, rms %.1f px; search %.0f -> %.0f (%.1f deg, %.0f ms);",
                start.inliers, start.samples, start.rms_px, search_start_score, search_best_score,
                search_rotation_deg, search_ms);
  std::string text = head;
  if (hypotheses > 0) {
    char hyp[96];
    std::snprintf(hyp, sizeof(hyp), " hypotheses: %d of %d, shift %.2f m (%.0f ms);",
                  hypothesis_chosen, hypotheses, hypothesis_shift_m, hypothesis_ms);
    text += hyp;
  }
  for (const ChamferStageReport& s : stages) {
    char stage[96];
    std::snprintf(stage, sizeof(stage), " [tau %.0f px: %d/%d in, rms %.1f px]", s.truncation_px,
                  s.inliers, s.samples, s.rms_px);
    text += stage;
  }
  char tail[96];
  std::snprintf(tail, sizeof(tail), " %d iterations, field %.1f ms, align %.1f ms", iterations,
                field_ms, align_ms);
  return text + tail;
}

void ChamferAlignmentOptions::VisitFields(FieldVisitor* v) {
  v->Field("coarse", &enabled, "coarse directional chamfer alignment before the refinement");
  v->Field("rotation_search", &rotation_search, "grid search over rotations first");
  v->Field("search_range_deg", &search_range_deg, "rotation search range, +- degrees");
  v->Field("search_step_deg", &search_step_deg, "rotation search grid step, degrees");
  v->Field("search_refine_levels", &search_refine_levels, "finer grids around the best");
  v->Field("search_truncation_px", &search_truncation_px, "rotation search score truncation, px");
  v->Field("search_sample_spacing_px", &search_sample_spacing_px,
           "rotation search map sample spacing, px");
  v->Field("hypothesis_shift_m", &hypothesis_shift_m,
           "translation hypotheses after the search: grid step, m (0: none)");
  v->Field("hypothesis_steps", &hypothesis_steps, "translation hypotheses: grid steps each side");
  v->Field("hypothesis_depth", &hypothesis_depth,
           "translation hypotheses also along the optical axis");
  v->Field("hypothesis_levels", &hypothesis_levels,
           "translation hypotheses: coarse-to-fine grids, the step halved each");
  v->Field("hypothesis_selection", &hypothesis_selection, kHypothesisSelectionNames,
           "translation hypotheses: the winner by line support or by chamfer cost");
  v->Field("support_distance_px", &support_distance_px,
           "hypothesis selection: line support endpoint tolerance, px");
  v->Field("support_angle_deg", &support_angle_deg,
           "hypothesis selection: line support angle gate, deg");
  v->Field("local_alignment", &local_alignment, "chamfer Levenberg-Marquardt after the search");
  v->Field("orientation_bins", &orientation_bins, "direction bins of 180/bins degrees");
  v->Field("field_scale", &field_scale, "distance field resolution, field px per image px");
  v->Field("field_margin_px", &field_margin_px, "field margin beyond the image, px");
  v->Field("sample_spacing_px", &sample_spacing_px, "map line sample spacing, px");
  v->Field("start_truncation_px", &start_truncation_px, "first stage outlier distance, px");
  v->Field("end_truncation_px", &end_truncation_px, "last stage outlier distance, px");
  v->Field("truncation_shrink", &truncation_shrink, "truncation factor between stages");
  v->Field("iterations_per_stage", &iterations_per_stage, "Levenberg-Marquardt iterations");
  v->Field("near_plane_m", &near_plane_m, "samples closer than this are skipped, m");
}

bool ChamferAlignmentOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (orientation_bins < 1 || orientation_bins > 36) return fail("chamfer.orientation_bins: 1..36");
  if (!(field_scale > 0.05 && field_scale <= 2.0)) return fail("chamfer.field_scale: (0.05, 2]");
  if (!(field_margin_px >= 0)) return fail("chamfer.field_margin_px must be >= 0");
  if (!(sample_spacing_px >= 1)) return fail("chamfer.sample_spacing_px must be >= 1");
  if (!(end_truncation_px > 0 && start_truncation_px >= end_truncation_px)) {
    return fail("chamfer: need start_truncation_px >= end_truncation_px > 0");
  }
  if (!(truncation_shrink > 0.1 && truncation_shrink <= 1.0)) {
    return fail("chamfer.truncation_shrink must lie in (0.1, 1]");
  }
  if (!(search_range_deg >= 0 && search_step_deg > 0 && search_range_deg <= 30)) {
    return fail("chamfer: search_range_deg in [0, 30], search_step_deg > 0");
  }
  if (search_range_deg / search_step_deg > 20) return fail("chamfer: search grid too fine");
  if (search_refine_levels < 0 || search_refine_levels > 4) {
    return fail("chamfer.search_refine_levels: 0..4");
  }
  if (!(search_truncation_px > 0) || !(search_sample_spacing_px >= 1)) {
    return fail("chamfer: search_truncation_px > 0, search_sample_spacing_px >= 1");
  }
  if (!(hypothesis_shift_m >= 0 && hypothesis_shift_m <= 2) || hypothesis_steps < 1 ||
      hypothesis_steps > 3) {
    return fail("chamfer: hypothesis_shift_m in [0, 2], hypothesis_steps in [1, 3]");
  }
  if (hypothesis_levels < 1 || hypothesis_levels > 4) {
    return fail("chamfer.hypothesis_levels: 1..4");
  }
  if (!(support_distance_px > 0 && support_distance_px <= 50) ||
      !(support_angle_deg > 0 && support_angle_deg <= 45)) {
    return fail("chamfer: support_distance_px in (0, 50], support_angle_deg in (0, 45]");
  }
  if (iterations_per_stage < 1 || iterations_per_stage > 1000) {
    return fail("chamfer.iterations_per_stage must be in [1, 1000]");
  }
  if (!(near_plane_m > 0)) return fail("chamfer.near_plane_m must be > 0");
  return true;
}

}  // namespace lineloc::core
