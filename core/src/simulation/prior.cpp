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

const char* SimulationProfileName(SimulationProfile profile) {
  switch (profile) {
    case SimulationProfile::kDefault:
      return "default";
    case SimulationProfile::kStress:
      return "stress";
    case SimulationProfile::kHard:
      return "hard";
  }
  return "?";
}

bool ParseSimulationProfile(const std::string& text, SimulationProfile* profile) {
  for (SimulationProfile p :
       {SimulationProfile::kDefault, SimulationProfile::kStress, SimulationProfile::kHard}) {
    if (text == SimulationProfileName(p)) {
      *profile = p;
      return true;
    }
  }
  return false;
}

void ApplySimulationProfile(SimulationProfile profile, SimulationOptions* options) {
  const SimulationOptions defaults;
  const int seed = options->seed;
  *options = defaults;
  options->seed = seed;
  if (profile == SimulationProfile::kDefault) return;
  options->translation_walk_m_sqrt_s = 0.1;
  options->velocity_error_m_s = 0.05;
  options->velocity_correlation_s = 1.0;
  options->gyro_bias_walk_rad_s_sqrt_s = 3.2e-4;
  options->tilt_gyro_bias_walk_rad_s_sqrt_s = 3.2e-4;
  if (profile == SimulationProfile::kStress) return;
  options->clutter_ratio = 3.0;
  options->observation_probability = 0.5;
  options->noise_across_px = 1.5;
}

namespace {

// The correlated part of the prior's error, from its own random stream (the default profile,
// where it is zero, keeps the draws of the uncorrelated part): per step of dt seconds
//   e_v <- a e_v + sigma_v sqrt(1 - a^2) n,  a = exp(-dt / tau)   velocity error, m/s (world)
//   b_xy <- b_xy + sigma_tilt sqrt(dt) n                         roll/pitch gyro bias, rad/s
//   phi_xy <- phi_xy + b_xy dt                                    tilt error, rad
struct CorrelatedPriorError {
  std::mt19937_64 random;
  std::normal_distribution<double> normal{0.0, 1.0};
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector2d tilt_bias = Eigen::Vector2d::Zero(), tilt = Eigen::Vector2d::Zero();

  explicit CorrelatedPriorError(int seed)
      : random(internal::MakeRandom(seed, internal::RandomStream::kPriorCorrelated, 0)) {}
  Eigen::Vector3d Draw3() { return {normal(random), normal(random), normal(random)}; }
  void Step(double dt, const SimulationOptions& o) {
    if (o.velocity_error_m_s > 0) {
      const double a = std::exp(-dt / o.velocity_correlation_s);
      velocity = a * velocity + o.velocity_error_m_s * std::sqrt(1.0 - a * a) * Draw3();
    }
    if (o.tilt_gyro_bias_walk_rad_s_sqrt_s > 0) {
      tilt_bias += o.tilt_gyro_bias_walk_rad_s_sqrt_s * std::sqrt(dt) * Draw3().head<2>();
      tilt += tilt_bias * dt;
    }
  }
  // Exp([phi_x, phi_y, 0]): exactly the identity while the tilt error is zero.
  Eigen::Quaterniond TiltRotation() const {
    return QuaternionFromAxisAngle(Eigen::Vector3d(tilt.x(), tilt.y(), 0.0));
  }
};

}  // namespace

// Per keyframe step k (dt seconds), in the map frame with z along gravity:
//   b_k = b_{k-1} + N(0, sigma_bw^2 dt)          yaw gyro bias, rad/s (b_0 ~ N(0, sigma_b0^2))
//   psi_k = psi_{k-1} + b_k dt                    accumulated yaw error
//   E_k = Rz(psi_k) Exp([phi_k, 0])               rotation error (phi: tilt, see above)
//   p_k = p_{k-1} + (1 + s) E_k (g_k - g_{k-1}) + N(0, sigma_t^2 dt I) + e_v,k dt
//   R_k = E_k R(g_k)
// with g the ground-truth positions/rotations: the ground-truth relative motions, with their
// heading, length and position corrupted. The prior starts at the first ground-truth pose.
Trajectory SimulatePrior(const Trajectory& groundtruth, const SimulationOptions& o) {
  std::mt19937_64 random = internal::MakeRandom(o.seed, internal::RandomStream::kPrior, 0);
  std::normal_distribution<double> normal(0.0, 1.0);
  CorrelatedPriorError correlated(o.seed);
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
    correlated.Step(dt, o);
    const Eigen::Quaterniond heading =
        Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) *
        correlated.TiltRotation();
    const Eigen::Vector3d walk(normal(random), normal(random), normal(random));
    position +=
        (1.0 + o.scale_error) * (heading * (current.pose.translation - previous.pose.translation)) +
        o.translation_walk_m_sqrt_s * std::sqrt(dt) * walk + correlated.velocity * dt;
    prior.poses.push_back({current.time_s, Rigid3d(heading * current.pose.rotation, position)});
  }
  return prior;
}

}  // namespace lineloc::core
