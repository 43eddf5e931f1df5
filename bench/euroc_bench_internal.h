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
  bool diverged = false;  // tracked worse than the prior, or an error above 1 m
};

core::StatusOr<RunResult> RunSequence(const SequenceInputs& inputs,
                                      const core::SimulationOptions& simulation,
                                      const core::TrackerOptions& tracker_options,
                                      const std::string& start, const std::string& out_dir);
void PrintRun(const RunResult& run);

// Per sequence and start, means over seeds.
struct SequenceSummary {
  std::string sequence, start;
  int seeds = 0;
  double prior_ate_m = 0, prior_ate_se3_200_m = 0;
  double tracked_ate_m = 0, tracked_ate_worst_m = 0, tracked_ate_se3_200_m = 0;
  double tracked_rpe7_m = 0, tracked_rpe37_m = 0;
  double fallback_rate = 0, match_precision = 0, clutter_match_rate = 0;
  bool pass = false;  // tracked ATE <= 0.05 m, <= prior / 5, no run diverged
};
std::vector<SequenceSummary> Summarise(const std::vector<RunResult>& runs);
nlohmann::json ToJson(const std::vector<RunResult>& runs, const std::vector<SequenceSummary>& rows,
                      double total_s);

}  // namespace lineloc::bench
