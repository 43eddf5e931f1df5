#pragma once

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/options.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/sensor_yaml.h"
#include "lineloc/core/status.h"
#include "lineloc/core/tracking/visibility.h"
#include "lineloc/core/trajectory.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lineloc::core {

// Simulated tracking problems on a real line map and a real ground truth (protocol A,
// bench/README.md). Every default below is the protocol's. Occlusion is NOT modelled: a map line is
// observed whenever its clipped projection is long enough, even behind a wall.
struct SimulationOptions {
  // Keyframes: ground-truth poses at the camera rate, or every k-th of them.
  double camera_rate_hz = 20.0;
  int keyframe_every = 1;
  double start_s = 0.0;     // skip this much of the ground truth, seconds
  double duration_s = 0.0;  // 0 = to the end of the ground truth
  // Visibility: exact clipping to z > near_plane_m and the image rectangle (visibility.h, the
  // tracker's own ComputeVisibleLines).
  double near_plane_m = 0.1;
  double min_length_px = 20.0;  // projected (clipped) length to count as visible
  // 2D observations of visible lines.
  double observation_probability = 0.7;
  double fragment_probability = 0.3;  // a line splits into 2..max_fragments pieces
  int max_fragments = 3;
  double fragment_gap_min_px = 3.0;  // gap between consecutive pieces, pixels
  double fragment_gap_max_px = 12.0;
  double min_fragment_length_px = 10.0;  // shorter pieces are dropped (as a detector would)
  double noise_across_px = 1.0;          // endpoint noise sigma perpendicular to the line
  double noise_along_px = 3.0;           // endpoint noise sigma along the line
  // Clutter: extra segments, this fraction of the true ones; a part are near-parallel copies.
  double clutter_ratio = 0.3;
  double clutter_parallel_fraction = 0.5;
  double parallel_offset_min_px = 5.0;
  double parallel_offset_max_px = 15.0;
  double parallel_angle_max_deg = 2.0;  // near-parallel: tilted by up to this
  double random_length_min_px = 20.0;
  double random_length_max_px = 150.0;
  // VIO prior: ground-truth relative motions corrupted by a yaw gyro-bias random walk (tilt is
  // observable from gravity in VIO), a scale error and a translation random walk.
  double gyro_bias_initial_rad_s = 2e-4;      // sigma of the initial yaw bias
  double gyro_bias_walk_rad_s_sqrt_s = 5e-5;  // yaw bias random walk density
  double scale_error = 0.01;                  // the prior travels (1 + scale_error) x
  double translation_walk_m_sqrt_s = 0.02;    // position random walk density
  // Correlated errors (0 by default; the stress and hard profiles set them): a velocity error,
  // a first-order Gauss-Markov process of stationary sigma velocity_error_m_s and correlation time
  // velocity_correlation_s, integrates into position; a gyro bias random walk on the roll and
  // pitch axes too (tilt_gyro_bias_walk_rad_s_sqrt_s), integrating into a tilt error.
  double velocity_error_m_s = 0.0;
  double velocity_correlation_s = 1.0;
  double tilt_gyro_bias_walk_rad_s_sqrt_s = 0.0;
  // Synthetic PnP pairs for the first keyframe (the second start of the protocol).
  int pnp_pairs = 8;
  double pnp_pixel_noise_px = 1.5;
  int seed = 1;

  void VisitFields(FieldVisitor* v);
  bool IsValid(std::string* error) const;
};

// Named input profiles (protocols A, A-stress, A-hard of bench/README.md). kDefault: the protocol's
// defaults; kStress: a VIO drifting about 4x faster (translation walk 0.1 m/sqrt(s), a velocity
// error of correlation time 1 s, gyro bias walk 3.2e-4 rad/s/sqrt(s) on all three axes); kHard:
// stress plus 3 clutter segments per true one, observation probability 0.5 and 1.5 px across-line
// noise.
enum class SimulationProfile { kDefault, kStress, kHard };
const char* SimulationProfileName(SimulationProfile profile);
bool ParseSimulationProfile(const std::string& text, SimulationProfile* profile);
// Sets the profile's noise fields of *options (the others, e.g. seed, are kept).
void ApplySimulationProfile(SimulationProfile profile, SimulationOptions* options);

// Where an observed 2D segment comes from (written beside the lines as lines_truth/*.txt).
enum class ObservationKind { kLine, kFragment, kParallelClutter, kRandomClutter };
const char* ObservationKindName(ObservationKind kind);

struct SimulatedObservation {
  Segment2d segment;
  ObservationKind kind = ObservationKind::kLine;
  int map_id = -1;  // the map line (for parallel clutter: the line it copies), -1 random
};

struct SimulatedFrame {
  std::int64_t timestamp_ns = 0;
  int visible_lines = 0;
  int observed_lines = 0;
  std::vector<SimulatedObservation> observations;  // shuffled
};

struct SimulationStatistics {
  int frames = 0;
  double mean_visible_lines = 0;
  double mean_observed_lines = 0;
  double mean_segments = 0;
  double clutter_fraction = 0;      // clutter / true segments
  int frames_below_8_segments = 0;  // true (non-clutter) segments
  double prior_ate_rmse_m = 0;      // unaligned, against the simulated ground truth
  double prior_final_error_m = 0;
  double prior_final_yaw_error_deg = 0;
  double path_length_m = 0;
};

struct Simulation {
  CameraCalibration calibration;  // camera.yaml of the output
  Trajectory groundtruth;         // body in map at the keyframes
  Trajectory prior;               // simulated VIO, body in map
  std::vector<SimulatedFrame> frames;
  PointPairSet pnp_pairs;  // first keyframe, raw pixels with noise
  SimulationStatistics statistics;
};

// Keyframe selection and map-frame ground truth: map_from_body = map_from_gt_world *
// world_from_body, at the camera rate (stride = round(1 / (rate * median ground-truth step))).
// timestamps_ns are the keyframe stamps as written to frames.csv (the poses' time_s agree).
Status SelectKeyframes(const Trajectory& world_from_body, const Rigid3d& map_from_gt_world,
                       const SimulationOptions& options, Trajectory* map_from_body,
                       std::vector<std::int64_t>* timestamps_ns);
// The VIO prior from the keyframe ground truth (deterministic for a seed).
Trajectory SimulatePrior(const Trajectory& groundtruth, const SimulationOptions& options);
// The tracker's visibility settings for the simulation's near plane and minimum length.
VisibilityOptions SimulationVisibility(const SimulationOptions& options);
// The observations of one keyframe (deterministic for seed and frame index).
SimulatedFrame SimulateFrame(const LineMap& map, const CameraCalibration& calibration,
                             const Rigid3d& map_from_body, std::int64_t timestamp_ns,
                             int frame_index, const SimulationOptions& options);

Status Simulate(const LineMap& map, const CameraCalibration& calibration,
                const Trajectory& world_from_body, const Rigid3d& map_from_gt_world,
                const SimulationOptions& options, Simulation* simulation);

// Inputs named in simulation.yaml.
struct SimulationSources {
  std::string groundtruth, map, camera, bias;
};

// Writes the layout LoadDataset reads: DIR/{simulation.yaml, camera.yaml, frames.csv,
// lines/<timestamp_ns>.txt, lines_truth/<timestamp_ns>.txt, groundtruth.tum, prior.tum,
// pnp_pairs.json}.
Status WriteSimulation(const std::filesystem::path& dir, const Simulation& simulation,
                       const SimulationOptions& options, const SimulationSources& sources,
                       const Rigid3d& map_from_gt_world);

}  // namespace lineloc::core
