// The runs of `lineloc-bench euroc` (see euroc_bench.cpp).
#include "lineloc/core/io.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/sensor_yaml.h"

#include "bench.h"
#include "euroc_bench_internal.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

namespace lineloc::bench {
namespace {

namespace fs = std::filesystem;

core::EvaluationOptions EvalOptions(bool se3_first_200) {
  core::EvaluationOptions options;
  options.max_time_diff_s = 1e-3;
  if (se3_first_200) {
    options.alignment = core::AlignmentMode::kSe3;
    options.align_first = 200;
    options.rpe_lengths_m = {};
  }
  return options;
}

core::StatusOr<core::Rigid3d> StartPose(const core::Simulation& sim, const std::string& start) {
  if (start == "gt") return sim.groundtruth.poses.front().pose;
  if (start != "pnp")
    return core::Status::InvalidArgument("start '" + start + "': expected gt or pnp");
  core::Rigid3d cam_from_map;
  core::PnpSummary summary;
  LINELOC_RETURN_IF_ERROR(core::SolvePnp(sim.pnp_pairs, sim.calibration.camera, core::PnpOptions(),
                                         &cam_from_map, &summary));
  return cam_from_map.Inverse() * sim.calibration.body_from_cam.Inverse();
}

// Counts the final matches whose 2D line was simulated from that map line, or from clutter.
void ScoreMatches(const core::SimulatedFrame& frame, const core::FrameResult& result,
                  double* correct, double* clutter, double* parallel, double* total) {
  for (const core::LineMatch& m : result.trace.final_matches) {
    const core::SimulatedObservation& o = frame.observations[m.line2d_index];
    const bool is_clutter = o.kind == core::ObservationKind::kParallelClutter ||
                            o.kind == core::ObservationKind::kRandomClutter;
    *clutter += is_clutter;
    *parallel += o.kind == core::ObservationKind::kParallelClutter;
    *correct += !is_clutter && o.map_id == m.map_id;
    *total += 1;
  }
}

core::Status Score(const core::Simulation& sim, const core::Trajectory& tracked, RunResult* run) {
  const auto evaluate = [&](const core::Trajectory& est, bool se3) {
    return core::EvaluateTrajectory(est, sim.groundtruth, EvalOptions(se3));
  };
  const auto prior = evaluate(sim.prior, false), prior200 = evaluate(sim.prior, true);
  const auto track = evaluate(tracked, false), track200 = evaluate(tracked, true);
  for (const auto* r : {&prior, &prior200, &track, &track200}) LINELOC_RETURN_IF_ERROR(r->status());
  run->prior_ate_m = prior->ate_translation_m.rmse;
  run->prior_ate_se3_200_m = prior200->ate_translation_m.rmse;
  run->tracked_ate_m = track->ate_translation_m.rmse;
  run->tracked_ate_max_m = track->ate_translation_m.max;
  run->tracked_rot_rmse_deg = track->ate_rotation_deg.rmse;
  run->tracked_ate_se3_200_m = track200->ate_translation_m.rmse;
  for (size_t i = 0; i < track->rpe.size(); ++i) {
    run->rpe_lengths_m.push_back(track->rpe[i].segment_length_m);
    run->tracked_rpe_m.push_back(track->rpe[i].translation_m.rmse);
    run->prior_rpe_m.push_back(prior->rpe[i].translation_m.rmse);
  }
  run->diverged = run->tracked_ate_m > run->prior_ate_m || run->tracked_ate_max_m > 1.0;
  return core::Status::Ok();
}

core::Status WriteRun(const std::string& out_dir, const SequenceInputs& inputs,
                      const core::Simulation& sim, const core::SimulationOptions& options,
                      const core::Trajectory& tracked, const RunResult& run) {
  const fs::path dir = fs::path(out_dir) / (run.sequence + "_seed" + std::to_string(run.seed));
  LINELOC_RETURN_IF_ERROR(core::WriteSimulation(dir, sim, options, {inputs.name, "", "", ""},
                                                inputs.map_from_gt_world));
  return core::WriteTumTrajectory(dir / ("tracked_" + run.start + ".tum"), tracked);
}

}  // namespace

core::Status LoadSequenceInputs(const std::string& data_dir, const std::string& sequence,
                                SequenceInputs* inputs) {
  const fs::path euroc = fs::path(data_dir) / "euroc";
  inputs->name = sequence;
  const std::string room = sequence.rfind("V1", 0) == 0 ? "V1_room" : "V2_room";
  LINELOC_RETURN_IF_ERROR(core::ReadLineMap(euroc / room / "line_3d.txt", &inputs->map));
  LINELOC_RETURN_IF_ERROR(core::ReadKalibrCamera(euroc / "cam0_sensor.yaml", &inputs->calibration));
  inputs->map_from_gt_world = core::Rigid3d();
  if (sequence == "V1_01_easy") {
    return core::ReadTrajectory(euroc / sequence / "groundtruth_vicon2gt.csv",
                                &inputs->world_from_body);
  }
  LINELOC_RETURN_IF_ERROR(
      core::ReadTrajectory(euroc / sequence / "groundtruth.csv", &inputs->world_from_body));
  core::CameraCalibration unused;
  core::PaperSettings settings;
  LINELOC_RETURN_IF_ERROR(
      core::ReadPaperSensorYaml(euroc / sequence / "sensor_original.yaml", &unused, &settings));
  inputs->map_from_gt_world = settings.map_from_gt_world;
  return core::Status::Ok();
}

namespace {

struct Counters {
  double correct = 0, clutter = 0, parallel = 0, matches = 0;
  std::vector<std::string> frame_rows;  // --frames-dir: one CSV row per tracked frame
};

constexpr const char* kFrameColumns =
    "frame,time_s,error_m,error_deg,confidence,fallback,pairs,expected,inliers,inlier_ratio,"
    "rms_px,spread,correct,clutter,window_frames,window_pairs,recovery,visibility_ms,"
    "matching_ms,solve_ms,evaluate_ms,recovery_ms,total_ms,iterations,excess_after_5,visible_true,"
    "observed_true,recovery_error_m,recovery_error_deg,recovery_inliers,recovery_tracker_inliers,"
    "recovery_jump_m,recovery_max_jump_m,recovery_jump_deg,recovery_max_jump_deg,error_body_x_m,"
    "error_body_y_m,error_body_z_m,predicted_error_m,predicted_body_z_m,window_shift_z_m,"
    "window_score,window_base_score,window_accepted,window_registered,window_shift_x_m,window_"
    "shift_y_m,recovery_starts,recovery_from_dead_reckoning,recovery_from_solid_anchor,"
    "recovery_solid_anchor_jump_m,recovery_solid_anchor_max_jump_m,recovery_position_search_m,"
    "recovery_from_position_search,recovery_inlier_ratio,recovery_dead_reckoning_jump_m,"
    "recovery_dead_reckoning_jump_deg,recovery_solid_anchor_jump_deg,"
    "recovery_solid_anchor_max_jump_deg,recovery_field_ms";

// One row of --frames-dir's CSV: the frame's error against the simulated ground truth, its
// evidence and confidence, its matches' truth and the stage times.
std::string FrameRow(size_t k, const core::Simulation& sim, const core::FrameResult& r) {
  double correct = 0, clutter = 0, parallel = 0, total = 0;
  ScoreMatches(sim.frames[k], r, &correct, &clutter, &parallel, &total);
  const core::Rigid3d& gt = sim.groundtruth.poses[k].pose;
  const core::FrameTrace& t = r.trace;
  const core::ConfidenceEvidence& e = t.evidence;
  const core::FrameTiming& ms = t.timing;
  const int window_pairs = t.rounds.empty() ? 0 : t.rounds.back().window_pairs;
  // The solver's iterations (all rounds) and, in the last round, how much of the cost the
  // iterations after the fifth still removed (relative to the final cost).
  int iterations = 0;
  for (const core::RefinementRound& round : t.rounds) iterations += round.summary.num_iterations;
  double excess = 0.0;
  if (!t.rounds.empty() && t.rounds.back().summary.iterates.size() > 6) {
    const auto& it = t.rounds.back().summary.iterates;
    excess = (it[5].cost - it.back().cost) / std::max(1e-12, it.back().cost);
  }
  const char* recovery = !t.recovery.attempted ? "none"
                         : t.recovery.accepted ? "accepted"
                                               : "refused";
  // A recovery attempt: its registered pose against the ground truth and the verification.
  const core::RecoveryAttempt& a = t.recovery;
  const double rec_m = a.attempted ? core::TranslationDistance(a.registered_map_from_body, gt) : 0;
  const double rec_deg =
      a.attempted ? core::RotationDistanceDeg(a.registered_map_from_body, gt) : 0;
  // The position error in the true body frame (EuRoC: z is about the camera's optical axis).
  const Eigen::Vector3d eb =
      gt.rotation.conjugate() * (r.map_from_body.translation - gt.translation);
  const Eigen::Vector3d pb =
      gt.rotation.conjugate() * (t.predicted_map_from_body.translation - gt.translation);
  char row[768];
  std::snprintf(row, sizeof(row),
                "%zu,%.6f,%.5f,%.4f,%s,%s,%d,%d,%d,%.3f,%.3f,%.3f,%.0f,%.0f,%d,%d,%s,%.4f,%.4f,"
                "%.4f,%.4f,%.4f,%.4f,%d,%.3g,%d,%d,%.5f,%.4f,%d,%d,%.4f,%.4f,%.3f,%.3f,%.4f,%.4f,%."
                "4f,%.5f,%.4f,%.2f,%d,%d,%d,%d,%.2f,%.2f,%d,%d,%d,%.4f,%.4f,%.2f,%d,%.3f,%.4f,%.3f,"
                "%.3f,%.3f,%.4f",
                k, t.time_s, core::TranslationDistance(r.map_from_body, gt),
                core::RotationDistanceDeg(r.map_from_body, gt), core::ConfidenceName(t.confidence),
                core::FallbackName(r.fallback), e.pairs, e.expected_pairs, e.inliers,
                e.inlier_ratio, e.residual_rms_px, e.direction_spread, correct, clutter,
                t.window_frames, window_pairs, recovery, ms.visibility_ms, ms.matching_ms,
                ms.solve_ms, ms.evaluate_ms, ms.recovery_ms, ms.total_ms, iterations, excess,
                sim.frames[k].visible_lines, sim.frames[k].observed_lines, rec_m, rec_deg,
                a.evidence.inliers, a.tracker_inliers, a.jump_m, a.max_jump_m, a.jump_deg,
                a.max_jump_deg, eb.x(), eb.y(), eb.z(),
                core::TranslationDistance(t.predicted_map_from_body, gt), pb.z(),
                a.window_shift_cam.z(), a.window_score, a.window_base_score, int(a.window_accepted),
                int(a.window_registered), a.window_shift_cam.x(), a.window_shift_cam.y(), a.starts,
                int(a.from_dead_reckoning), int(a.from_solid_anchor), a.solid_anchor_jump_m,
                a.solid_anchor_max_jump_m, a.position_search_radius_m, int(a.from_position_search),
                a.evidence.inlier_ratio, a.dead_reckoning_jump_m, a.dead_reckoning_jump_deg,
                a.solid_anchor_jump_deg, a.solid_anchor_max_jump_deg, a.field_ms);
  return row;
}

// Lost episodes: maximal runs of lost frames; recovered when a tracked frame follows.
void CountEpisodes(const std::vector<core::Confidence>& confidence, TrackStats* stats) {
  int run = 0, recovered_frames = 0;
  for (size_t k = 0; k <= confidence.size(); ++k) {
    const bool lost = k < confidence.size() && confidence[k] == core::Confidence::kLost;
    if (lost) {
      ++run;
      continue;
    }
    if (run > 0) {
      ++stats->lost_episodes;
      if (k < confidence.size()) {
        ++stats->recovered_episodes;
        recovered_frames += run;
      }
    }
    run = 0;
  }
  stats->ends_lost = !confidence.empty() && confidence.back() == core::Confidence::kLost;
  stats->frames_to_recover =
      stats->recovered_episodes > 0 ? double(recovered_frames) / stats->recovered_episodes : 0.0;
}

// --frames-dir: <sequence>_seed<N>_<start>_frames.csv, the main tracker's frames.
core::Status WriteFrameRows(const std::string& dir, const RunResult& run,
                            const std::vector<std::string>& rows) {
  std::error_code error;
  fs::create_directories(dir, error);
  const fs::path path = fs::path(dir) / (run.sequence + "_seed" + std::to_string(run.seed) + "_" +
                                         run.start + "_frames.csv");
  std::FILE* file = std::fopen(path.string().c_str(), "w");
  if (!file) return core::Status::IoError(path.string() + ": cannot write");
  std::fprintf(file, "%s\n", kFrameColumns);
  for (const std::string& row : rows) std::fprintf(file, "%s\n", row.c_str());
  return std::fclose(file) == 0 ? core::Status::Ok()
                                : core::Status::IoError(path.string() + ": write failed");
}

// Tracks the simulated frames 1.. from the start pose at frame 0.
TrackStats TrackSimulation(const SequenceInputs& inputs, const core::Simulation& sim,
                           const core::Rigid3d& start_pose, const core::TrackerOptions& options,
                           core::Trajectory* tracked, Counters* counters) {
  core::Tracker tracker(inputs.map, inputs.calibration.camera, inputs.calibration.body_from_cam,
                        options);
  tracker.Initialize(sim.groundtruth.poses[0].time_s, start_pose, sim.prior.poses[0].pose);
  tracked->poses.assign(1, {sim.groundtruth.poses[0].time_s, start_pose});
  TrackStats stats;
  std::vector<double> ms;
  std::vector<core::Confidence> confidence;
  double fallbacks = 0, weak = 0, lost = 0, recovery_ms = 0;
  for (size_t k = 1; k < sim.frames.size(); ++k) {
    core::FrameInput input;
    input.time_s = sim.groundtruth.poses[k].time_s;
    for (const core::SimulatedObservation& o : sim.frames[k].observations)
      input.lines.push_back(o.segment);
    input.prior_map_from_body = sim.prior.poses[k].pose;
    Stopwatch watch;
    const core::FrameResult result = tracker.Track(input);
    ms.push_back(watch.ElapsedMs());
    fallbacks += result.is_fallback();
    confidence.push_back(result.trace.confidence);
    weak += result.trace.confidence == core::Confidence::kWeak;
    stats.recovery_attempts += result.trace.recovery.attempted;
    stats.recoveries_accepted += result.trace.recovery.accepted;
    recovery_ms += result.trace.recovery.ms;
    lost += result.trace.confidence == core::Confidence::kLost;
    if (counters) {
      ScoreMatches(sim.frames[k], result, &counters->correct, &counters->clutter,
                   &counters->parallel, &counters->matches);
      counters->frame_rows.push_back(FrameRow(k, sim, result));
    }
    tracked->poses.push_back({input.time_s, result.map_from_body});
  }
  const double frames = std::max<size_t>(1, sim.frames.size() - 1);
  stats.fallback_rate = fallbacks / frames;
  stats.weak_rate = weak / frames;
  stats.lost_rate = lost / frames;
  double total_ms = 0;
  for (double m : ms) total_ms += m;
  stats.recovery_share = total_ms > 0 ? recovery_ms / total_ms : 0.0;
  stats.ms_p50 = Percentile(ms, 50);
  stats.ms_p99 = Percentile(ms, 99);
  CountEpisodes(confidence, &stats);
  return stats;
}

}  // namespace

core::StatusOr<RunResult> RunSequence(const SequenceInputs& inputs,
                                      const core::SimulationOptions& simulation,
                                      const core::TrackerOptions& tracker_options,
                                      const std::vector<TrackerVariant>& variants,
                                      const std::string& start, const std::string& out_dir,
                                      const std::string& frames_dir) {
  core::Simulation sim;
  LINELOC_RETURN_IF_ERROR(core::Simulate(inputs.map, inputs.calibration, inputs.world_from_body,
                                         inputs.map_from_gt_world, simulation, &sim));
  const core::StatusOr<core::Rigid3d> start_pose = StartPose(sim, start);
  LINELOC_RETURN_IF_ERROR(start_pose.status());
  RunResult run;
  run.sequence = inputs.name, run.start = start, run.seed = simulation.seed;
  run.frames = static_cast<int>(sim.frames.size());
  run.path_length_m = sim.statistics.path_length_m;
  run.start_error_m = core::TranslationDistance(*start_pose, sim.groundtruth.poses[0].pose);
  run.start_error_deg = core::RotationDistanceDeg(*start_pose, sim.groundtruth.poses[0].pose);
  core::Trajectory tracked;
  Counters c;
  Stopwatch watch;
  run.main = TrackSimulation(inputs, sim, *start_pose, tracker_options, &tracked, &c);
  run.main.name = "main";
  run.ms_per_frame = watch.ElapsedMs() / std::max<size_t>(1, sim.frames.size() - 1);
  run.fallback_rate = run.main.fallback_rate;
  run.match_precision = c.matches > 0 ? c.correct / c.matches : 0.0;
  run.clutter_match_rate = c.matches > 0 ? c.clutter / c.matches : 0.0;
  run.parallel_match_rate = c.matches > 0 ? c.parallel / c.matches : 0.0;
  run.mean_matches = c.matches / std::max<size_t>(1, sim.frames.size() - 1);
  LINELOC_RETURN_IF_ERROR(Score(sim, tracked, &run));
  run.main.tracked_ate_m = run.tracked_ate_m;
  for (const TrackerVariant& variant : variants) {
    core::Trajectory other;
    TrackStats stats = TrackSimulation(inputs, sim, *start_pose, variant.options, &other, nullptr);
    stats.name = variant.name;
    const auto ate = core::EvaluateTrajectory(other, sim.groundtruth, EvalOptions(false));
    LINELOC_RETURN_IF_ERROR(ate.status());
    stats.tracked_ate_m = ate->ate_translation_m.rmse;
    run.variants.push_back(stats);
  }
  if (!out_dir.empty())
    LINELOC_RETURN_IF_ERROR(WriteRun(out_dir, inputs, sim, simulation, tracked, run));
  if (!frames_dir.empty()) LINELOC_RETURN_IF_ERROR(WriteFrameRows(frames_dir, run, c.frame_rows));
  return run;
}

void PrintRun(const RunResult& r) {
  std::printf(
      "%-16s seed %d %-3s: %d frames, start %.3f m / %.2f deg; prior ATE %.3f m; tracked ATE "
      "%.4f m (max %.3f, rot %.3f deg), fallback %.1f %%, %.1f matches/frame, precision "
      "%.1f %%, clutter %.1f %% (parallel %.1f %%), %.2f ms/frame%s\n",
      r.sequence.c_str(), r.seed, r.start.c_str(), r.frames, r.start_error_m, r.start_error_deg,
      r.prior_ate_m, r.tracked_ate_m, r.tracked_ate_max_m, r.tracked_rot_rmse_deg,
      100 * r.fallback_rate, r.mean_matches, 100 * r.match_precision, 100 * r.clutter_match_rate,
      100 * r.parallel_match_rate, r.ms_per_frame, r.diverged ? "  DIVERGED" : "");
  std::printf(
      "    weak %.1f %%, lost %.1f %%, lost episodes %d (recovered %d, %.1f frames)%s, "
      "%.2f / %.2f ms p50 / p99, recovery %d/%d (%.1f %% of the time)",
      100 * r.main.weak_rate, 100 * r.main.lost_rate, r.main.lost_episodes,
      r.main.recovered_episodes, r.main.frames_to_recover, r.main.ends_lost ? ", ENDS LOST" : "",
      r.main.ms_p50, r.main.ms_p99, r.main.recoveries_accepted, r.main.recovery_attempts,
      100 * r.main.recovery_share);
  for (const TrackStats& v : r.variants) {
    std::printf("; %s ATE %.4f m (fallback %.1f %%)", v.name.c_str(), v.tracked_ate_m,
                100 * v.fallback_rate);
  }
  std::printf("\n");
  std::fflush(stdout);
}

std::vector<SequenceSummary> Summarise(const std::vector<RunResult>& runs, double max_ate_m,
                                       double min_prior_ratio) {
  std::vector<SequenceSummary> rows;
  for (const RunResult& r : runs) {
    auto it = std::find_if(rows.begin(), rows.end(), [&](const SequenceSummary& s) {
      return s.sequence == r.sequence && s.start == r.start;
    });
    if (it == rows.end()) {
      rows.emplace_back();
      rows.back().sequence = r.sequence;
      rows.back().start = r.start;
      rows.back().pass = true;
      it = rows.end() - 1;
    }
    SequenceSummary& s = *it;
    ++s.seeds;
    s.prior_ate_m += r.prior_ate_m, s.prior_ate_se3_200_m += r.prior_ate_se3_200_m;
    s.tracked_ate_m += r.tracked_ate_m, s.tracked_ate_se3_200_m += r.tracked_ate_se3_200_m;
    s.tracked_ate_worst_m = std::max(s.tracked_ate_worst_m, r.tracked_ate_m);
    s.tracked_rpe7_m += r.tracked_rpe_m.empty() ? 0 : r.tracked_rpe_m.front();
    s.tracked_rpe37_m += r.tracked_rpe_m.empty() ? 0 : r.tracked_rpe_m.back();
    s.fallback_rate += r.fallback_rate, s.match_precision += r.match_precision;
    s.clutter_match_rate += r.clutter_match_rate;
    s.pass &= !r.diverged && !r.main.ends_lost;
    s.lost_episodes += r.main.lost_episodes;
    s.recovered_episodes += r.main.recovered_episodes;
    s.runs_ending_lost += r.main.ends_lost;
    s.frames_to_recover += r.main.frames_to_recover;
    s.ms_p50 += r.main.ms_p50, s.ms_p99 += r.main.ms_p99;
    s.variant_ate_m.resize(r.variants.size(), 0.0);
    s.variant_names.resize(r.variants.size());
    for (size_t v = 0; v < r.variants.size(); ++v) {
      s.variant_names[v] = r.variants[v].name;
      s.variant_ate_m[v] += r.variants[v].tracked_ate_m;
    }
  }
  for (SequenceSummary& s : rows) {
    for (double* v :
         {&s.prior_ate_m, &s.prior_ate_se3_200_m, &s.tracked_ate_m, &s.tracked_ate_se3_200_m,
          &s.tracked_rpe7_m, &s.tracked_rpe37_m, &s.fallback_rate, &s.match_precision,
          &s.clutter_match_rate, &s.frames_to_recover, &s.ms_p50, &s.ms_p99}) {
      *v /= s.seeds;
    }
    for (double& v : s.variant_ate_m) v /= s.seeds;
    s.pass &= s.tracked_ate_m <= max_ate_m && min_prior_ratio * s.tracked_ate_m <= s.prior_ate_m;
  }
  return rows;
}

nlohmann::json ToJson(const std::vector<RunResult>& runs, const std::vector<SequenceSummary>& rows,
                      double total_s) {
  nlohmann::json json = {{"total_s", total_s}, {"occlusion_modelled", false}};
  for (const RunResult& r : runs) {
    json["runs"].push_back({{"sequence", r.sequence},
                            {"seed", r.seed},
                            {"start", r.start},
                            {"frames", r.frames},
                            {"path_length_m", r.path_length_m},
                            {"start_error_m", r.start_error_m},
                            {"start_error_deg", r.start_error_deg},
                            {"prior_ate_m", r.prior_ate_m},
                            {"prior_ate_se3_200_m", r.prior_ate_se3_200_m},
                            {"tracked_ate_m", r.tracked_ate_m},
                            {"tracked_ate_max_m", r.tracked_ate_max_m},
                            {"tracked_ate_se3_200_m", r.tracked_ate_se3_200_m},
                            {"tracked_rot_rmse_deg", r.tracked_rot_rmse_deg},
                            {"rpe_lengths_m", r.rpe_lengths_m},
                            {"tracked_rpe_m", r.tracked_rpe_m},
                            {"prior_rpe_m", r.prior_rpe_m},
                            {"fallback_rate", r.fallback_rate},
                            {"match_precision", r.match_precision},
                            {"clutter_match_rate", r.clutter_match_rate},
                            {"parallel_match_rate", r.parallel_match_rate},
                            {"mean_matches", r.mean_matches},
                            {"ms_per_frame", r.ms_per_frame},
                            {"diverged", r.diverged},
                            {"weak_rate", r.main.weak_rate},
                            {"lost_rate", r.main.lost_rate},
                            {"lost_episodes", r.main.lost_episodes},
                            {"recovered_episodes", r.main.recovered_episodes},
                            {"frames_to_recover", r.main.frames_to_recover},
                            {"ends_lost", r.main.ends_lost},
                            {"ms_p50", r.main.ms_p50},
                            {"ms_p99", r.main.ms_p99},
                            {"recovery_attempts", r.main.recovery_attempts},
                            {"recoveries_accepted", r.main.recoveries_accepted},
                            {"recovery_share", r.main.recovery_share}});
    for (const TrackStats& v : r.variants) {
      json["runs"].back()[v.name] = {{"tracked_ate_m", v.tracked_ate_m},
                                     {"fallback_rate", v.fallback_rate},
                                     {"lost_episodes", v.lost_episodes},
                                     {"ends_lost", v.ends_lost},
                                     {"ms_p50", v.ms_p50},
                                     {"ms_p99", v.ms_p99}};
    }
  }
  for (const SequenceSummary& s : rows) {
    json["table"].push_back({{"sequence", s.sequence},
                             {"start", s.start},
                             {"seeds", s.seeds},
                             {"prior_ate_m", s.prior_ate_m},
                             {"prior_ate_se3_200_m", s.prior_ate_se3_200_m},
                             {"tracked_ate_m", s.tracked_ate_m},
                             {"tracked_ate_worst_m", s.tracked_ate_worst_m},
                             {"tracked_ate_se3_200_m", s.tracked_ate_se3_200_m},
                             {"tracked_rpe7_m", s.tracked_rpe7_m},
                             {"tracked_rpe37_m", s.tracked_rpe37_m},
                             {"fallback_rate", s.fallback_rate},
                             {"match_precision", s.match_precision},
                             {"clutter_match_rate", s.clutter_match_rate},
                             {"lost_episodes", s.lost_episodes},
                             {"recovered_episodes", s.recovered_episodes},
                             {"runs_ending_lost", s.runs_ending_lost},
                             {"frames_to_recover", s.frames_to_recover},
                             {"ms_p50", s.ms_p50},
                             {"ms_p99", s.ms_p99},
                             {"pass", s.pass}});
    for (size_t v = 0; v < s.variant_names.size(); ++v) {
      json["table"].back()[s.variant_names[v] + "_tracked_ate_m"] = s.variant_ate_m[v];
    }
  }
  return json;
}

}  // namespace lineloc::bench
