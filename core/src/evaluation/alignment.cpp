// Umeyama alignment and timestamp association (see evaluation.h for the definitions).
#include "lineloc/core/evaluation/evaluation.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace lineloc::core {
namespace {

std::string Seconds(double t) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.3f", t);
  return buffer;
}

}  // namespace

const char* AlignmentModeName(AlignmentMode mode) {
  switch (mode) {
    case AlignmentMode::kNone:
      return "none";
    case AlignmentMode::kSe3:
      return "se3";
    case AlignmentMode::kSim3:
      return "sim3";
  }
  return "none";
}

bool ParseAlignmentMode(const std::string& text, AlignmentMode* mode) {
  for (AlignmentMode m : {AlignmentMode::kNone, AlignmentMode::kSe3, AlignmentMode::kSim3}) {
    if (text == AlignmentModeName(m)) {
      *mode = m;
      return true;
    }
  }
  return false;
}

// Umeyama (1991): with means mu_s, mu_t, source variance sigma2 = mean |s - mu_s|^2 and
// covariance C = mean (t - mu_t)(s - mu_s)^T = U D V^T,
//   R = U S V^T, S = diag(1, 1, sign(det U det V)),  s = trace(D S) / sigma2,  t = mu_t - s R mu_s.
StatusOr<Sim3d> UmeyamaAlignment(const std::vector<Eigen::Vector3d>& source,
                                 const std::vector<Eigen::Vector3d>& target, bool with_scale) {
  if (source.size() != target.size()) {
    return Status::InvalidArgument("alignment: " + std::to_string(source.size()) +
                                   " source positions but " + std::to_string(target.size()) +
                                   " target positions");
  }
  const int n = static_cast<int>(source.size());
  if (n < 3) {
    return Status::InvalidArgument("alignment needs at least 3 positions, got " +
                                   std::to_string(n));
  }
  Eigen::Vector3d mu_s = Eigen::Vector3d::Zero(), mu_t = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    mu_s += source[i];
    mu_t += target[i];
  }
  mu_s /= n;
  mu_t /= n;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d source_scatter = Eigen::Matrix3d::Zero();
  double sigma2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d ds = source[i] - mu_s;
    covariance += (target[i] - mu_t) * ds.transpose();
    source_scatter += ds * ds.transpose();
    sigma2 += ds.squaredNorm();
  }
  covariance /= n;
  sigma2 /= n;
  const Eigen::Vector3d spread = Eigen::JacobiSVD<Eigen::Matrix3d>(source_scatter).singularValues();
  if (!(spread(0) > 1e-18) || spread(1) < 1e-9 * spread(0)) {
    return Status::InvalidArgument(
        "alignment is undetermined: the positions are collinear or all equal (" +
        std::to_string(n) + " positions); use more of the trajectory (--align-first)");
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s_diag(1.0, 1.0, 1.0);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s_diag(2) = -1.0;
  const Eigen::Matrix3d rotation = svd.matrixU() * s_diag.asDiagonal() * svd.matrixV().transpose();
  Sim3d result;
  result.scale = with_scale ? svd.singularValues().dot(s_diag) / sigma2 : 1.0;
  result.rigid = Rigid3d(rotation, mu_t - result.scale * (rotation * mu_s));
  return result;
}

Status AssociateByTimestamp(const Trajectory& estimate, const Trajectory& reference,
                            double max_time_diff_s, AssociatedPoses* associated) {
  *associated = AssociatedPoses();
  associated->estimate_total = static_cast<int>(estimate.size());
  associated->reference_total = static_cast<int>(reference.size());
  if (estimate.empty() || reference.empty()) {
    return Status::InvalidArgument(std::string("the ") +
                                   (estimate.empty() ? "estimate" : "reference") +
                                   " trajectory has no poses");
  }
  const std::string spans = "estimate covers " + Seconds(estimate.StartTime()) + " .. " +
                            Seconds(estimate.EndTime()) + " s, reference " +
                            Seconds(reference.StartTime()) + " .. " + Seconds(reference.EndTime()) +
                            " s";
  if (estimate.EndTime() < reference.StartTime() - max_time_diff_s ||
      estimate.StartTime() > reference.EndTime() + max_time_diff_s) {
    return Status::InvalidArgument("the trajectories do not overlap in time: " + spans);
  }
  // reference index -> (estimate index, |dt|): each reference pose pairs with its nearest estimate.
  std::map<int, std::pair<int, double>> best;
  for (size_t i = 0; i < estimate.size(); ++i) {
    const double t = estimate.poses[i].time_s;
    if (t >= reference.StartTime() - max_time_diff_s &&
        t <= reference.EndTime() + max_time_diff_s) {
      ++associated->estimate_in_overlap;
    }
    const int j = reference.NearestIndex(t, max_time_diff_s);
    if (j < 0) continue;
    const double dt = std::abs(reference.poses[j].time_s - t);
    auto it = best.find(j);
    if (it == best.end() || dt < it->second.second) best[j] = {static_cast<int>(i), dt};
  }
  for (const StampedPose& p : reference.poses) {
    if (p.time_s >= estimate.StartTime() - max_time_diff_s &&
        p.time_s <= estimate.EndTime() + max_time_diff_s) {
      ++associated->reference_in_overlap;
    }
  }
  std::vector<std::pair<int, int>> pairs;  // (estimate, reference), in estimate order
  for (const auto& [j, match] : best) pairs.emplace_back(match.first, j);
  std::sort(pairs.begin(), pairs.end());
  if (pairs.size() < 3) {
    return Status::InvalidArgument("only " + std::to_string(pairs.size()) +
                                   " poses pair up within " + Seconds(max_time_diff_s) + " s (" +
                                   spans + "); expected the same clock and rate");
  }
  for (const auto& [i, j] : pairs) {
    associated->times_s.push_back(estimate.poses[i].time_s);
    associated->estimate.push_back(estimate.poses[i].pose);
    associated->reference.push_back(reference.poses[j].pose);
  }
  return Status::Ok();
}

}  // namespace lineloc::core
