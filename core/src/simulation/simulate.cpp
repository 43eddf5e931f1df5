// Simulation options, the whole-sequence driver, its statistics and the synthetic PnP pairs.
#include "lineloc/core/simulation/simulation.h"

#include "simulation_internal.h"

#include <algorithm>
#include <cmath>

namespace lineloc::core {
namespace {

// Clickable corners of the first keyframe: map-line endpoints inside the view, spread over the
// image by farthest-point sampling; raw (distorted) pixels with Gaussian noise.
PointPairSet MakePnpPairs(const LineMap& map, const CameraCalibration& calibration,
                          const Rigid3d& map_from_body, double time_s, const SimulationOptions& o) {
  const Camera& camera = calibration.camera;
  const Rigid3d cam_from_map = (map_from_body * calibration.body_from_cam).Inverse();
  struct Candidate {
    Eigen::Vector3d point;
    Eigen::Vector2d pixel;
    int line;
  };
  std::vector<Candidate> candidates;
  for (size_t id = 0; id < map.size(); ++id) {
    for (const Eigen::Vector3d& p : {map.segments[id].p1, map.segments[id].p2}) {
      const Eigen::Vector3d in_cam = cam_from_map * p;
      if (in_cam.z() <= std::max(o.near_plane_m, 0.3)) continue;
      const Eigen::Vector2d px = camera.UndistortedPixelFromCam(in_cam);
      if (!camera.InImage(px, -20.0)) continue;  // at least 20 px inside the border
      candidates.push_back({p, px, static_cast<int>(id)});
    }
  }
  PointPairSet set;
  set.frame_time_s = time_s;
  set.map_fingerprint = MapFingerprint(map);
  if (candidates.empty() || o.pnp_pairs <= 0) return set;
  std::vector<int> chosen = {0};
  std::vector<double> distance(candidates.size(), 1e30);
  while (static_cast<int>(chosen.size()) < std::min<int>(o.pnp_pairs, candidates.size())) {
    int best = -1;
    for (size_t i = 0; i < candidates.size(); ++i) {
      distance[i] =
          std::min(distance[i], (candidates[i].pixel - candidates[chosen.back()].pixel).norm());
      if (best < 0 || distance[i] > distance[best]) best = static_cast<int>(i);
    }
    if (distance[best] < 10.0) break;  // the remaining corners coincide with chosen ones
    chosen.push_back(best);
  }
  std::mt19937_64 random = internal::MakeRandom(o.seed, internal::RandomStream::kPnp, 0);
  std::normal_distribution<double> noise(0.0, std::max(o.pnp_pixel_noise_px, 1e-12));
  for (int i : chosen) {
    PointPair pair;
    pair.point_in_map = candidates[i].point;
    pair.pixel =
        camera.DistortPixel(candidates[i].pixel) + Eigen::Vector2d(noise(random), noise(random));
    pair.map_line_id = candidates[i].line;
    set.pairs.push_back(pair);
  }
  return set;
}

void ComputeStatistics(Simulation* sim) {
  SimulationStatistics& s = sim->statistics;
  s.frames = static_cast<int>(sim->frames.size());
  double clutter = 0, truth = 0;
  for (const SimulatedFrame& f : sim->frames) {
    s.mean_visible_lines += f.visible_lines;
    s.mean_observed_lines += f.observed_lines;
    s.mean_segments += f.observations.size();
    int true_segments = 0;
    for (const SimulatedObservation& o : f.observations) {
      const bool is_clutter =
          o.kind == ObservationKind::kParallelClutter || o.kind == ObservationKind::kRandomClutter;
      (is_clutter ? clutter : truth) += 1;
      true_segments += is_clutter ? 0 : 1;
    }
    if (true_segments < 8) ++s.frames_below_8_segments;
  }
  if (s.frames > 0) {
    s.mean_visible_lines /= s.frames;
    s.mean_observed_lines /= s.frames;
    s.mean_segments /= s.frames;
  }
  s.clutter_fraction = truth > 0 ? clutter / truth : 0.0;
  double sum = 0;
  for (size_t i = 0; i < sim->prior.size(); ++i) {
    sum += (sim->prior.poses[i].pose.translation - sim->groundtruth.poses[i].pose.translation)
               .squaredNorm();
  }
  s.prior_ate_rmse_m = std::sqrt(sum / std::max<size_t>(1, sim->prior.size()));
  s.prior_final_error_m =
      TranslationDistance(sim->prior.poses.back().pose, sim->groundtruth.poses.back().pose);
  s.prior_final_yaw_error_deg =
      RotationDistanceDeg(sim->prior.poses.back().pose, sim->groundtruth.poses.back().pose);
  s.path_length_m = sim->groundtruth.PathLength();
}

}  // namespace

void SimulationOptions::VisitFields(FieldVisitor* v) {
  v->Field("camera_rate_hz", &camera_rate_hz, "keyframe rate, Hz (ground-truth stride)");
  v->Field("keyframe_every", &keyframe_every, "keep every k-th camera-rate keyframe");
  v->Field("start_s", &start_s, "skip this much of the ground truth, seconds");
  v->Field("duration_s", &duration_s, "simulate this long, seconds; 0 = to the end");
  v->Field("near_plane_m", &near_plane_m, "near clipping plane, metres");
  v->Field("min_length_px", &min_length_px, "clipped projected length to be visible, pixels");
  v->Field("observation_probability", &observation_probability, "a visible line is observed");
  v->Field("fragment_probability", &fragment_probability, "an observed line splits into pieces");
  v->Field("max_fragments", &max_fragments, "pieces of a split line: 2..max_fragments");
  v->Field("fragment_gap_min_px", &fragment_gap_min_px, "gap between pieces, pixels, min");
  v->Field("fragment_gap_max_px", &fragment_gap_max_px, "gap between pieces, pixels, max");
  v->Field("min_fragment_length_px", &min_fragment_length_px, "shorter pieces are dropped");
  v->Field("noise_across_px", &noise_across_px, "endpoint noise sigma across the line, pixels");
  v->Field("noise_along_px", &noise_along_px, "endpoint noise sigma along the line, pixels");
  v->Field("clutter_ratio", &clutter_ratio, "extra segments per true segment");
  v->Field("clutter_parallel_fraction", &clutter_parallel_fraction,
           "share of near-parallel copies");
  v->Field("parallel_offset_min_px", &parallel_offset_min_px, "parallel copy offset, pixels, min");
  v->Field("parallel_offset_max_px", &parallel_offset_max_px, "parallel copy offset, pixels, max");
  v->Field("parallel_angle_max_deg", &parallel_angle_max_deg, "parallel copy tilt, degrees, max");
  v->Field("random_length_min_px", &random_length_min_px, "random clutter length, pixels, min");
  v->Field("random_length_max_px", &random_length_max_px, "random clutter length, pixels, max");
  v->Field("gyro_bias_initial_rad_s", &gyro_bias_initial_rad_s,
           "sigma of the initial yaw gyro bias, rad/s");
  v->Field("gyro_bias_walk_rad_s_sqrt_s", &gyro_bias_walk_rad_s_sqrt_s,
           "yaw gyro bias random walk, rad/s/sqrt(s)");
  v->Field("scale_error", &scale_error, "prior travels (1 + scale_error) times the true distance");
  v->Field("translation_walk_m_sqrt_s", &translation_walk_m_sqrt_s,
           "position random walk, m/sqrt(s)");
  v->Field(
      "velocity_error_m_s", &velocity_error_m_s,
      "stationary sigma of a correlated VIO velocity error that integrates into position, m/s");
  v->Field("velocity_correlation_s", &velocity_correlation_s,
           "correlation time of that velocity error, seconds");
  v->Field("tilt_gyro_bias_walk_rad_s_sqrt_s", &tilt_gyro_bias_walk_rad_s_sqrt_s,
           "roll and pitch gyro bias random walk, rad/s/sqrt(s)");
  v->Field("pnp_pairs", &pnp_pairs, "synthetic 2D-3D point pairs on the first keyframe");
  v->Field("pnp_pixel_noise_px", &pnp_pixel_noise_px, "pixel noise sigma of those pairs");
  v->Field("seed", &seed, "random seed: the same seed gives the same sequence");
}

bool SimulationOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  auto probability = [](double p) { return p >= 0.0 && p <= 1.0; };
  if (!(camera_rate_hz > 0)) return fail("camera_rate_hz must be > 0");
  if (keyframe_every < 1) return fail("keyframe_every must be >= 1");
  if (start_s < 0 || duration_s < 0) return fail("start_s and duration_s must be >= 0");
  if (!(near_plane_m > 0)) return fail("near_plane_m must be > 0");
  if (!probability(observation_probability) || !probability(fragment_probability) ||
      !probability(clutter_parallel_fraction)) {
    return fail(
        "observation_probability, fragment_probability and clutter_parallel_fraction must be in "
        "[0, 1]");
  }
  if (max_fragments < 2) return fail("max_fragments must be >= 2");
  if (fragment_gap_min_px < 0 || fragment_gap_max_px < fragment_gap_min_px)
    return fail("need 0 <= fragment_gap_min_px <= fragment_gap_max_px");
  if (noise_across_px < 0 || noise_along_px < 0) return fail("endpoint noise sigmas must be >= 0");
  if (clutter_ratio < 0) return fail("clutter_ratio must be >= 0");
  if (parallel_offset_min_px < 0 || parallel_offset_max_px < parallel_offset_min_px)
    return fail("need 0 <= parallel_offset_min_px <= parallel_offset_max_px");
  if (random_length_min_px <= 0 || random_length_max_px < random_length_min_px)
    return fail("need 0 < random_length_min_px <= random_length_max_px");
  if (gyro_bias_initial_rad_s < 0 || gyro_bias_walk_rad_s_sqrt_s < 0 ||
      translation_walk_m_sqrt_s < 0 || velocity_error_m_s < 0 ||
      tilt_gyro_bias_walk_rad_s_sqrt_s < 0)
    return fail("prior noise densities must be >= 0");
  if (!(scale_error > -1)) return fail("scale_error must be > -1");
  if (!(velocity_correlation_s > 0)) return fail("velocity_correlation_s must be > 0");
  if (pnp_pairs < 0 || pnp_pixel_noise_px < 0)
    return fail("pnp_pairs and pnp_pixel_noise_px must be >= 0");
  return true;
}

Status Simulate(const LineMap& map, const CameraCalibration& calibration,
                const Trajectory& world_from_body, const Rigid3d& map_from_gt_world,
                const SimulationOptions& options, Simulation* simulation) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("simulation options: " + error);
  if (map.empty()) return Status::InvalidArgument("the line map is empty");
  if (!calibration.has_image_size || calibration.camera.width <= 0) {
    return Status::InvalidArgument("the camera file gives no image size; expected a resolution");
  }
  *simulation = Simulation();
  simulation->calibration = calibration;
  std::vector<std::int64_t> stamps_ns;
  LINELOC_RETURN_IF_ERROR(SelectKeyframes(world_from_body, map_from_gt_world, options,
                                          &simulation->groundtruth, &stamps_ns));
  simulation->prior = SimulatePrior(simulation->groundtruth, options);
  for (size_t i = 0; i < simulation->groundtruth.size(); ++i) {
    const StampedPose& p = simulation->groundtruth.poses[i];
    simulation->frames.push_back(
        SimulateFrame(map, calibration, p.pose, stamps_ns[i], static_cast<int>(i), options));
  }
  const StampedPose& first = simulation->groundtruth.poses.front();
  simulation->pnp_pairs = MakePnpPairs(map, calibration, first.pose, first.time_s, options);
  ComputeStatistics(simulation);
  return Status::Ok();
}

}  // namespace lineloc::core
