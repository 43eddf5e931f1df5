#pragma once

#include "lineloc/core/evaluation/evaluation.h"
#include "lineloc/core/simulation/simulation.h"
#include "lineloc/core/tracking/tracker.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lineloc::bench {

// One EuRoC sequence's real inputs: map, camera, ground truth and its map-from-world bias.
struct SequenceInputs {
  std::string name;
  core::LineMap map;
  core::CameraCalibration calibration;
  core::Trajectory world_from_body;
  core::Rigid3d map_from_gt_world;
};
// V1_01_easy: vicon2gt ground truth, identity bias; others: groundtruth.csv, the bias of their
// sensor_original.yaml. Maps V1_room / V2_room, camera euroc/cam0_sensor.yaml.
core::Status LoadSequenceInputs(const std::string& data_dir, const std::string& sequence,
                                SequenceInputs* inputs);

// How one tracker configuration did on a run's inputs.
struct TrackStats {
  std::string name;  // "main" or the variant (window0, paper)
  double tracked_ate_m = 0;
  double fallback_rate = 0;
  double weak_rate = 0, lost_rate = 0;  // frames by confidence
  int lost_episodes = 0;                // runs of lost frames
  int recovered_episodes = 0;           // ... followed by a tracked frame
  double frames_to_recover = 0;         // mean length of the recovered episodes, frames
  bool ends_lost = false;               // the last frame is lost
  double ms_p50 = 0, ms_p99 = 0;        // per-frame Track() time
  int recovery_attempts = 0, recoveries_accepted = 0;
  double recovery_share = 0;  // of the total Track() time
};

// One simulate -> track -> eval run.
struct RunResult {
  std::string sequence, start;
  int seed = 0;
  int frames = 0;
  double path_length_m = 0;
  double start_error_m = 0, start_error_deg = 0;
  double prior_ate_m = 0, prior_ate_se3_200_m = 0;
  double tracked_ate_m = 0, tracked_ate_se3_200_m = 0, tracked_ate_max_m = 0;
  double tracked_rot_rmse_deg = 0;
  std::vector<double> rpe_lengths_m, tracked_rpe_m, prior_rpe_m;  // translation RMSE
  double fallback_rate = 0;
  double match_precision = 0;      // final matches whose 2D line comes from that map line
  double clutter_match_rate = 0;   // final matches whose 2D line is clutter
  double parallel_match_rate = 0;  // ... a near-parallel copy of a map line
  double mean_matches = 0;
  double ms_per_frame = 0;
  bool diverged = false;             // tracked worse than the prior, or an error above 1 m
  TrackStats main;                   // the configured tracker (tracked_ate_m is repeated there)
  std::vector<TrackStats> variants;  // the same inputs with the compared configurations
};

// A tracker configuration compared side by side on the same inputs.
struct TrackerVariant {
  std::string name;
  core::TrackerOptions options;
};

core::StatusOr<RunResult> RunSequence(const SequenceInputs& inputs,
                                      const core::SimulationOptions& simulation,
                                      const core::TrackerOptions& tracker_options,
                                      const std::vector<TrackerVariant>& variants,
                                      const std::string& start, const std::string& out_dir,
                                      const std::string& frames_dir);
void PrintRun(const RunResult& run);

// Per sequence and start, means over seeds.
struct SequenceSummary {
  std::string sequence, start;
  int seeds = 0;
  double prior_ate_m = 0, prior_ate_se3_200_m = 0;
  double tracked_ate_m = 0, tracked_ate_worst_m = 0, tracked_ate_se3_200_m = 0;
  double tracked_rpe7_m = 0, tracked_rpe37_m = 0;
  double fallback_rate = 0, match_precision = 0, clutter_match_rate = 0;
  int lost_episodes = 0, recovered_episodes = 0, runs_ending_lost = 0;  // sums over seeds
  double frames_to_recover = 0, ms_p50 = 0, ms_p99 = 0;                 // means over seeds
  std::vector<std::string> variant_names;
  std::vector<double> variant_ate_m;  // means over seeds, per variant
  bool pass = false;                  // tracked ATE <= 0.05 m, <= prior / 5, no run diverged
};
// pass: mean tracked ATE <= max_ate_m and min_prior_ratio times below the prior, no run diverged
// or ended lost.
std::vector<SequenceSummary> Summarise(const std::vector<RunResult>& runs, double max_ate_m,
                                       double min_prior_ratio);
nlohmann::json ToJson(const std::vector<RunResult>& runs, const std::vector<SequenceSummary>& rows,
                      double total_s);

}  // namespace lineloc::bench
