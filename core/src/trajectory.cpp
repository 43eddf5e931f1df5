#include "lineloc/core/trajectory.h"

#include <algorithm>
#include <cmath>

namespace lineloc::core {
namespace {

// First index with time > t.
size_t UpperBound(const std::vector<StampedPose>& poses, double t) {
  return std::upper_bound(poses.begin(), poses.end(), t,
                          [](double value, const StampedPose& p) { return value < p.time_s; }) -
         poses.begin();
}

}  // namespace

double Trajectory::PathLength() const {
  double length = 0.0;
  for (size_t i = 1; i < poses.size(); ++i) {
    length += (poses[i].pose.translation - poses[i - 1].pose.translation).norm();
  }
  return length;
}

std::optional<Rigid3d> Trajectory::AtOrBefore(double t, double max_gap_s) const {
  const size_t upper = UpperBound(poses, t);
  if (upper == 0) return std::nullopt;
  const StampedPose& p = poses[upper - 1];
  if (t - p.time_s > max_gap_s) return std::nullopt;
  return p.pose;
}

std::optional<Rigid3d> Trajectory::Interpolated(double t, double max_gap_s) const {
  if (poses.empty() || t < poses.front().time_s - 1e-9 || t > poses.back().time_s + 1e-9) {
    return std::nullopt;
  }
  const size_t upper = UpperBound(poses, t);
  if (upper == 0) return poses.front().pose;
  if (upper >= poses.size()) return poses.back().pose;
  const StampedPose& a = poses[upper - 1];
  const StampedPose& b = poses[upper];
  if (b.time_s - a.time_s > max_gap_s) return std::nullopt;
  const double span = b.time_s - a.time_s;
  return Interpolate(a.pose, b.pose, span > 0 ? (t - a.time_s) / span : 0.0);
}

int Trajectory::NearestIndex(double t, double tolerance_s) const {
  if (poses.empty()) return -1;
  const size_t upper = UpperBound(poses, t);
  int best = -1;
  double best_dt = tolerance_s;
  for (size_t i : {upper > 0 ? upper - 1 : upper, upper}) {
    if (i >= poses.size()) continue;
    const double dt = std::abs(poses[i].time_s - t);
    if (dt <= best_dt) {
      best_dt = dt;
      best = static_cast<int>(i);
    }
  }
  return best;
}

Trajectory Trajectory::Transformed(const Rigid3d& a_from_target, const Rigid3d& source_from_b,
                                   const std::string& new_target,
                                   const std::string& new_source) const {
  Trajectory out;
  out.target_frame = new_target;
  out.source_frame = new_source;
  out.poses.reserve(poses.size());
  for (const StampedPose& p : poses) {
    out.poses.push_back({p.time_s, a_from_target * p.pose * source_from_b});
  }
  return out;
}

}  // namespace lineloc::core
