// Keyframes in the map frame and the simulated VIO prior.
#include "lineloc/core/simulation/simulation.h"

#include "simulation_internal.h"

#include <algorithm>
#include <cmath>

namespace lineloc::core {

Status SelectKeyframes(const Trajectory& world_from_body, const Rigid3d& map_from_gt_world,
                       const SimulationOptions& options, Trajectory* map_from_body,
                       std::vector<std::int64_t>* timestamps_ns) {
  *map_from_body = Trajectory();
  timestamps_ns->clear();
  map_from_body->target_frame = "map";
  map_from_body->source_frame = "body";
  if (world_from_body.size() < 2) {
    return Status::InvalidArgument("the ground truth has fewer than 2 poses");
  }
  std::vector<double> steps;
  for (size_t i = 1; i < world_from_body.size(); ++i) {
    steps.push_back(world_from_body.poses[i].time_s - world_from_body.poses[i - 1].time_s);
  }
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double median_step = steps[steps.size() / 2];
  const int stride =
      std::max(1, static_cast<int>(std::lround(1.0 / (options.camera_rate_hz * median_step)))) *
      options.keyframe_every;
  const double t_begin = world_from_body.StartTime() + options.start_s;
  const double t_end =
      options.duration_s > 0 ? t_begin + options.duration_s : world_from_body.EndTime();
  int taken = 0;
  for (size_t i = 0; i < world_from_body.size(); ++i) {
    const StampedPose& p = world_from_body.poses[i];
    if (p.time_s < t_begin - 1e-9 || p.time_s > t_end + 1e-9) continue;
    if (taken++ % stride != 0) continue;
    // Stamps go through integer nanoseconds so frames.csv and the TUM files agree exactly.
    const std::int64_t ns = std::llround(p.time_s * 1e9);
    map_from_body->poses.push_back({static_cast<double>(ns) * 1e-9, map_from_gt_world * p.pose});
    timestamps_ns->push_back(ns);
  }
  if (map_from_body->size() < 2) {
    return Status::InvalidArgument("fewer than 2 keyframes between " + std::to_string(t_begin) +
                                   " and " + std::to_string(t_end) +
                                   " s of the ground truth; check --start/--duration");
  }
  return Status::Ok();
}

// Per keyframe step k (dt seconds), in the map frame with z along gravity:
//   b_k = b_{k-1} + N(0, sigma_bw^2 dt)          yaw gyro bias, rad/s (b_0 ~ N(0, sigma_b0^2))
//   psi_k = psi_{k-1} + b_k dt                    accumulated yaw error
//   p_k = p_{k-1} + (1 + s) Rz(psi_k) (g_k - g_{k-1}) + N(0, sigma_t^2 dt I)
//   R_k = Rz(psi_k) R(g_k)
// with g the ground-truth positions/rotations: the ground-truth relative motions, with their
// heading, length and position corrupted. The prior starts at the first ground-truth pose.
Trajectory SimulatePrior(const Trajectory& groundtruth, const SimulationOptions& o) {
  std::mt19937_64 random = internal::MakeRandom(o.seed, internal::RandomStream::kPrior, 0);
  std::normal_distribution<double> normal(0.0, 1.0);
  Trajectory prior;
  prior.target_frame = groundtruth.target_frame;
  prior.source_frame = groundtruth.source_frame;
  if (groundtruth.empty()) return prior;
  double bias = o.gyro_bias_initial_rad_s * normal(random);
  double yaw = 0.0;
  Eigen::Vector3d position = groundtruth.poses.front().pose.translation;
  prior.poses.push_back(groundtruth.poses.front());
  for (size_t k = 1; k < groundtruth.size(); ++k) {
    const StampedPose& previous = groundtruth.poses[k - 1];
    const StampedPose& current = groundtruth.poses[k];
    const double dt = current.time_s - previous.time_s;
    bias += o.gyro_bias_walk_rad_s_sqrt_s * std::sqrt(dt) * normal(random);
    yaw += bias * dt;
    const Eigen::Quaterniond heading(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    const Eigen::Vector3d walk(normal(random), normal(random), normal(random));
    position +=
        (1.0 + o.scale_error) * (heading * (current.pose.translation - previous.pose.translation)) +
        o.translation_walk_m_sqrt_s * std::sqrt(dt) * walk;
    prior.poses.push_back({current.time_s, Rigid3d(heading * current.pose.rotation, position)});
  }
  return prior;
}

}  // namespace lineloc::core
