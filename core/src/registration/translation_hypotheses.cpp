// Translation hypotheses with compensating rotations, aligned on sparse samples and scored.
#include "translation_hypotheses.h"

#include "chamfer_system.h"
#include "map_samples.h"
#include <Eigen/Dense>

#include <chrono>

namespace lineloc::core::internal {
namespace {

// The 3x3 matrix C with w = C v the rotation (left perturbation, camera frame) that best cancels
// the image motion of the translation v: with J = [J_w, J_v] the 2x6 Jacobian of a sample's
// pixel, w minimises sum |J_w w + J_v v|^2, so C = -(sum J_w^T J_w)^-1 (sum J_w^T J_v). Zero when
// too few samples are in front of the camera.
Eigen::Matrix3d CompensatingRotation(const std::vector<MapSample>& samples, const Camera& camera,
                                     const Rigid3d& cam_from_map, double near) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero(), b = Eigen::Matrix3d::Zero();
  int used = 0;
  for (const MapSample& s : samples) {
    const Eigen::Vector3d p = cam_from_map * s.p_in_map;
    if (p.z() < near) continue;
    Eigen::Matrix<double, 2, 3> j_proj;
    j_proj << camera.fx / p.z(), 0, -camera.fx * p.x() / (p.z() * p.z()), 0, camera.fy / p.z(),
        -camera.fy * p.y() / (p.z() * p.z());
    Eigen::Matrix3d skew;  // d(w x p)/dw = -[p]x
    skew << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;
    const Eigen::Matrix<double, 2, 3> j_w = j_proj * skew;
    a += j_w.transpose() * j_w;
    b += j_w.transpose() * j_proj;  // d p / d v = I
    ++used;
  }
  if (used < 12) return Eigen::Matrix3d::Zero();
  return -a.ldlt().solve(b);
}

// The camera-frame point shifts v of the grid: (2n+1)^2 lateral (x, y) offsets, times 2n+1
// along the optical axis when `depth` is set; the zero shift first.
std::vector<Eigen::Vector3d> ShiftGrid(double shift_m, int n, bool depth) {
  std::vector<Eigen::Vector3d> shifts = {Eigen::Vector3d::Zero()};
  const int nz = depth ? n : 0;
  for (int ix = -n; ix <= n; ++ix) {
    for (int iy = -n; iy <= n; ++iy) {
      for (int iz = -nz; iz <= nz; ++iz) {
        if (ix != 0 || iy != 0 || iz != 0) shifts.push_back(shift_m * Eigen::Vector3d(ix, iy, iz));
      }
    }
  }
  return shifts;
}

// The hypothesis `shift` about `centre`: shifted with its compensating rotation, aligned on the
// samples with the truncation schedule, scored.
HypothesisReport AlignHypothesis(const LineMap& map, const Camera& camera,
                                 const LineDistanceField& field,
                                 const ChamferAlignmentOptions& options,
                                 const std::vector<MapSample>& samples,
                                 const Eigen::Matrix3d& compensation, const Rigid3d& centre,
                                 const Eigen::Vector3d& shift) {
  Eigen::Matrix<double, 6, 1> step;
  step << compensation * shift, shift;
  Rigid3d pose = ApplyStep(step, centre);
  for (double tau = options.start_truncation_px; tau >= options.end_truncation_px - 1e-9;
       tau *= options.truncation_shrink) {
    AlignStage(samples, camera, field, tau, options, &pose);
    if (options.truncation_shrink >= 1.0) break;
  }
  HypothesisReport report;
  report.shift = shift;
  report.cam_from_map = pose;
  // The same samples for every hypothesis, so the costs compare (reported, not selected on).
  report.cost = Evaluate(samples, camera, field, pose, options.search_truncation_px,
                         options.near_plane_m, false)
                    .cost;
  report.support = ScoreLineSupport(map, camera, field.lines(), pose, options.support_distance_px,
                                    options.support_angle_deg)
                       .Fraction();
  return report;
}

}  // namespace

void SelectTranslationHypothesis(const LineMap& map, const Camera& camera,
                                 const LineDistanceField& field,
                                 const ChamferAlignmentOptions& options, Rigid3d* cam_from_map,
                                 ChamferAlignmentSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<MapSample> samples =
      SampleMapLines(map, camera, *cam_from_map, options.search_sample_spacing_px, options);
  const Rigid3d start_pose = *cam_from_map;
  Rigid3d best = start_pose;
  // Higher is better: the support fraction, or the negated cost.
  auto score = [&options](const HypothesisReport& r) {
    return options.hypothesis_selection == HypothesisSelection::kLineSupport ? r.support : -r.cost;
  };
  double best_score = 0.0;
  summary->hypothesis_reports.clear();
  // Coarse to fine: each level a grid about the best so far with half the previous step.
  for (int level = 0; level < options.hypothesis_levels; ++level) {
    const Rigid3d centre = best;
    const Eigen::Matrix3d compensation =
        CompensatingRotation(samples, camera, centre, options.near_plane_m);
    const std::vector<Eigen::Vector3d> shifts =
        ShiftGrid(options.hypothesis_shift_m / (1 << level), options.hypothesis_steps,
                  options.hypothesis_depth);
    for (size_t i = level == 0 ? 0 : 1; i < shifts.size(); ++i) {  // the centre is scored
      HypothesisReport report =
          AlignHypothesis(map, camera, field, options, samples, compensation, centre, shifts[i]);
      report.level = level;
      summary->hypothesis_reports.push_back(report);
      // Ties keep the earlier (the unshifted first).
      if (summary->hypothesis_reports.size() == 1 || score(report) > best_score) {
        best_score = score(report);
        best = report.cam_from_map;
        summary->hypothesis_chosen = static_cast<int>(summary->hypothesis_reports.size()) - 1;
      }
    }
  }
  *cam_from_map = best;
  summary->hypothesis_shift_m = TranslationDistance(best.Inverse(), start_pose.Inverse());
  summary->hypotheses = static_cast<int>(summary->hypothesis_reports.size());
  summary->hypothesis_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace lineloc::core::internal
