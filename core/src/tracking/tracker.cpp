#include "lineloc/core/tracking/tracker.h"

#include "lineloc/core/options.h"
#include "lineloc/core/status.h"

#include "tracker_internal.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace lineloc::core {

struct Tracker::Prediction {
  Rigid3d map_from_body;
  Rigid3d body_prev_from_body;  // the predicted motion since the last frame
  PredictionSource source = PredictionSource::kVio;
};

const char* PredictionSourceName(PredictionSource source) {
  switch (source) {
    case PredictionSource::kVio:
      return "vio";
    case PredictionSource::kConstantVelocity:
      return "constant-velocity";
  }
  return "?";
}

const char* FallbackName(Fallback fallback) {
  switch (fallback) {
    case Fallback::kNone:
      return "none";
    case Fallback::kTooFewPairs:
      return "too-few-pairs";
    case Fallback::kSolverFailed:
      return "solver-failed";
    case Fallback::kJumpGuard:
      return "jump-guard";
  }
  return "?";
}

bool TrackerOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = std::string("tracker: ") + what;
    return false;
  };
  if (window_size < 0 || window_size > 1000) return fail("window_size must be in [0, 1000]");
  if (refinement_iterations < 1 || refinement_iterations > 100) {
    return fail("refinement_iterations must be in [1, 100]");
  }
  if (!(refinement_shrink > 0 && refinement_shrink <= 1)) {
    return fail("refinement_shrink must be in (0, 1]");
  }
  if (min_pairs < 1 || min_pairs > 100000) return fail("min_pairs must be in [1, 100000]");
  if (!(max_jump_m > 0) || !(max_jump_deg > 0)) return fail("max_jump_m, max_jump_deg must be > 0");
  if (!(max_jump_sigma >= 0 && max_jump_sigma <= 1e3) ||
      !(jump_floor_m >= 0 && jump_floor_m <= 1e3) ||
      !(jump_floor_deg >= 0 && jump_floor_deg <= 1e3)) {
    return fail("max_jump_sigma, jump_floor_m and jump_floor_deg must be in [0, 1000]");
  }
  if (!(dead_reckoning_sigma >= 0 && dead_reckoning_sigma <= 1e3)) {
    return fail("dead_reckoning_sigma must be in [0, 1000]");
  }
  if (!(dead_reckoning_position_sigma >= 0 && dead_reckoning_position_sigma <= 1e3)) {
    return fail("dead_reckoning_position_sigma must be in [0, 1000]");
  }
  return visibility.IsValid(error) && matcher.IsValid(error) && optimizer.IsValid(error) &&
         vio.IsValid(error) && confidence.IsValid(error) && recovery.IsValid(error);
}

void TrackerOptions::VisitFields(FieldVisitor* v) {
  v->Field("window_size", &window_size,
           "N: previous keyframes whose pairs reach the current pose through the VIO motion");
  v->Field("refinement_iterations", &refinement_iterations,
           "solve rounds per keyframe; each is followed by re-matching with shrunk gates");
  v->Field("refinement_shrink", &refinement_shrink,
           "theta0 and d0 are multiplied by this after every round");
  v->Field("min_pairs", &min_pairs,
           "fewer pairs (joint window: the frame's and the window frames'; the frame needs one): "
           "take the motion prediction");
  v->Field("max_jump_m", &max_jump_m,
           "guard: largest difference between solved and predicted motion, metres");
  v->Field("max_jump_deg", &max_jump_deg,
           "guard: largest difference between solved and predicted rotation, degrees");
  v->Field(
      "max_jump_sigma", &max_jump_sigma,
      "joint window guard: the solved position may differ from the prediction by at most this "
      "times sqrt(jump_floor_m^2 + sigma_t^2), sigma_t the vio translation sigma since the last "
      "tracked frame; 0: max_jump_m only");
  v->Field("jump_floor_m", &jump_floor_m,
           "the last tracked pose's own uncertainty in that guard (and recovery's), metres");
  v->Field("jump_floor_deg", &jump_floor_deg,
           "joint window guard on the rotation: at most max_jump_sigma times sqrt(jump_floor_deg^2 "
           "+ vio rotation sigma^2) from the predicted rotation, degrees; 0: max_jump_deg only");
  v->Field("dead_reckoning_sigma", &dead_reckoning_sigma,
           "joint window: a solve its own evidence does not call tracked is also refused when it "
           "is beyond those limits, with this sigma, of the VIO dead reckoning from the last "
           "tracked frame (or the last accepted recovery; the position limit: "
           "dead_reckoning_position_sigma); 0: off");
  v->Field("dead_reckoning_position_sigma", &dead_reckoning_position_sigma,
           "that guard's position limit with this sigma instead (the rotation keeps "
           "dead_reckoning_sigma); 0: dead_reckoning_sigma");
  v->Field("solver", &solver, kSolverModeNames,
           "fast: analytic LM, exact clipping; reference: the original configuration (Ceres, "
           "brute-force matching, 0.1-step clipping)");
  v->Field("record_candidates", &record_candidates,
           "keep every candidate pair with its gate values in the trace");
}

Tracker::Tracker(const LineMap& map, const Camera& camera, const Rigid3d& body_from_cam,
                 TrackerOptions options)
    : map_(map),
      camera_(camera),
      body_from_cam_(body_from_cam),
      cam_from_body_(body_from_cam.Inverse()),
      options_(std::move(options)) {}

void Tracker::Initialize(double time_s, const Rigid3d& map_from_body,
                         const std::optional<Rigid3d>& prior_from_body) {
  state_ = TrackerState();
  state_.initialized = true;
  state_.window.push_back({time_s, map_from_body, prior_from_body, {}, {}});
  state_.last_tracked.Set(time_s, map_from_body, prior_from_body);
  state_.solid_anchor = state_.last_tracked;
}

Rigid3d Tracker::CamFromMap(const Rigid3d& map_from_body) const {
  return cam_from_body_ * map_from_body.Inverse();
}

double Tracker::PlausibleJumpMSince(double sigma, double anchor_time_s, double time_s) const {
  const double drift = options_.vio.Sigma(time_s - anchor_time_s)[3];
  const double floor = options_.jump_floor_m;
  return sigma * std::sqrt(floor * floor + drift * drift);
}

double Tracker::PlausibleJumpDegSince(double sigma, double anchor_time_s, double time_s) const {
  const double drift = options_.vio.Sigma(time_s - anchor_time_s)[0] * 180.0 / M_PI;
  const double floor = options_.jump_floor_deg;
  return sigma * std::sqrt(floor * floor + drift * drift);
}

double Tracker::PlausibleJumpM(double sigma, double time_s) const {
  return PlausibleJumpMSince(sigma, state_.last_tracked.time_s, time_s);
}

double Tracker::PlausibleJumpDeg(double sigma, double time_s) const {
  return PlausibleJumpDegSince(sigma, state_.last_tracked.time_s, time_s);
}

std::optional<Rigid3d> Tracker::DeadReckoningFrom(const PoseAnchor& anchor,
                                                  const FrameInput& frame) {
  if (!frame.prior_map_from_body || !anchor.prior) return std::nullopt;
  return anchor.map_from_body * anchor.prior->Inverse() * *frame.prior_map_from_body;
}

// The last tracked pose moved by the VIO motion since: where the VIO alone puts the body, with
// the uncertainty PlausibleJumpM / Deg model. None without both priors.
std::optional<Rigid3d> Tracker::DeadReckoning(const FrameInput& frame) const {
  return DeadReckoningFrom(state_.last_tracked, frame);
}

std::optional<Rigid3d> Tracker::SolidAnchorDeadReckoning(const FrameInput& frame) const {
  if (options_.recovery.solid_anchor_run <= 0 ||
      !(state_.solid_anchor.time_s < state_.last_tracked.time_s)) {
    return std::nullopt;
  }
  return DeadReckoningFrom(state_.solid_anchor, frame);
}

// At least recovery.recent_weak_frames of the last recovery.recent_frames frames, this one
// included, not tracked (ConfidenceEvidence::recent_weak, counted by Evaluate).
bool Tracker::RecentlyWeak(const FrameTrace& trace) const {
  const int needed = options_.recovery.recent_weak_frames;
  return needed > 0 && trace.evidence.recent_weak >= needed;
}

// VIO motion when both this frame and the last one have a prior; else the last velocity.
Tracker::Prediction Tracker::Predict(const FrameInput& frame) const {
  const WindowFrame& last = state_.window.back();
  Prediction prediction;
  if (frame.prior_map_from_body && last.prior_from_body) {
    prediction.body_prev_from_body = last.prior_from_body->Inverse() * *frame.prior_map_from_body;
    prediction.source = PredictionSource::kVio;
  } else {
    const double dt = frame.time_s - last.time_s;
    prediction.body_prev_from_body =
        Rigid3d(QuaternionFromAxisAngle(state_.angular_rate * dt), state_.linear_rate * dt);
    prediction.source = PredictionSource::kConstantVelocity;
  }
  prediction.map_from_body = last.map_from_body * prediction.body_prev_from_body;
  return prediction;
}

void Tracker::Match(const FrameInput& frame, const std::vector<VisibleLine>& visible,
                    const Rigid3d& map_from_body, const MatcherOptions& gates,
                    std::vector<LineMatch>* matches,
                    std::vector<CandidateRecord>* candidates) const {
  std::vector<CandidateRecord>* records = options_.record_candidates ? candidates : nullptr;
  if (options_.solver == SolverMode::kReference) {  // the original matcher: no ambiguity rule
    MatcherOptions original = gates;
    original.collinear_px = 0.0;
    MatchLinesBruteForce(frame.lines, visible, camera_, CamFromMap(map_from_body), original,
                         matches, records);
  } else {
    MatchLines(frame.lines, visible, camera_, CamFromMap(map_from_body), gates, matches, records);
  }
}

bool Tracker::JointWindow() const {
  return options_.solver == SolverMode::kFast && options_.vio.in_window;
}

namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The previous frames' pairs of a joint window (frames 1..; frame 0 is the current one): they
// count towards min_pairs, the current pose being tied to them by VIO factors.
int PreviousFramePairs(const WindowProblem& joint) {
  int pairs = 0;
  for (size_t f = 1; f < joint.frames.size(); ++f) {
    pairs += static_cast<int>(joint.frames[f].observations.size());
  }
  return pairs;
}

}  // namespace

void Tracker::BuildWindowProblem(const FrameInput& frame, Window* window) const {
  PoseProblem& fixed = window->fixed;
  fixed.SetIntrinsics(camera_);
  fixed.cam_from_current_body.assign(1, cam_from_body_);
  PoseProblem single = fixed;  // one frame of the joint problem: its own camera, no pairs yet
  window->joint.frames.assign(1, single);
  window->starts.assign(1, Rigid3d());
  // The usable window frames: newest first, up to the first without a prior.
  const int count = static_cast<int>(state_.window.size());
  int oldest = count;
  while (frame.prior_map_from_body && oldest > std::max(0, count - options_.window_size) &&
         state_.window[oldest - 1].prior_from_body) {
    --oldest;
  }
  for (int i = oldest; i < count && !JointWindow(); ++i) {  // oldest first, as the original
    const WindowFrame& window_frame = state_.window[i];
    if (window_frame.matches.empty()) continue;
    const int index = static_cast<int>(fixed.cam_from_current_body.size());
    fixed.cam_from_current_body.push_back(cam_from_body_ * window_frame.prior_from_body->Inverse() *
                                          *frame.prior_map_from_body);
    internal::AppendPairs(window_frame.matches, index, &fixed);
  }
  std::vector<double> times = {frame.time_s};  // of the joint window's frames, newest first
  for (int i = count - 1; i >= oldest && JointWindow(); --i) {  // frame f is tied to f - 1
    const WindowFrame& window_frame = state_.window[i];
    times.push_back(window_frame.time_s);
    const bool newest = i == count - 1;
    const Rigid3d& newer_prior =
        newest ? *frame.prior_map_from_body : *state_.window[i + 1].prior_from_body;
    const double newer_time = newest ? frame.time_s : state_.window[i + 1].time_s;
    const int index = static_cast<int>(window->joint.frames.size());
    window->joint.frames.push_back(single);
    internal::AppendPairs(window_frame.matches, 0, &window->joint.frames.back());
    window->starts.push_back(window_frame.map_from_body);
    window->joint.motions.push_back({index, index - 1,
                                     window_frame.prior_from_body->Inverse() * newer_prior,
                                     options_.vio.Sigma(newer_time - window_frame.time_s)});
  }
  // The motion prior on every three consecutive frames of the joint window (frame 0 newest).
  // Only after a tracked frame: after weak or lost ones the window's estimates carry the
  // excursion's velocity, and the prior carried it on (hard V1_03 seeds 2 and 3 diverged, 5.6 and
  // 5.0 m, with the prior on every frame; docs/tracking.md).
  const double acceleration =
      state_.last_confidence == Confidence::kTracked ? options_.vio.acceleration_m_s2 : 0.0;
  for (size_t a = 0; acceleration > 0 && a + 2 < window->joint.frames.size(); ++a) {
    SmoothnessFactor s;
    s.a = static_cast<int>(a);
    s.b = s.a + 1;
    s.c = s.a + 2;
    s.dt_ab = std::max(options_.vio.min_dt_s, times[a] - times[a + 1]);
    s.dt_bc = std::max(options_.vio.min_dt_s, times[a + 1] - times[a + 2]);
    s.sigma_m_s = acceleration * 0.5 * (s.dt_ab + s.dt_bc);
    window->joint.smoothness.push_back(s);
  }
}

// The window plus the round's current-frame pairs (problem frame 0), solved from *estimate;
// *estimate moves only when the solution is usable.
bool Tracker::SolveRound(const Window& window, RefinementRound* round, Rigid3d* estimate) const {
  PoseOptimizerOptions optimizer = options_.optimizer;
  optimizer.mode = options_.solver;
  Rigid3d solved = *estimate;
  if (JointWindow()) {
    WindowProblem problem = window.joint;
    internal::AppendPairs(round->matches, 0, &problem.frames[0]);
    std::vector<Rigid3d> poses = window.starts;
    poses[0] = *estimate;
    round->window_pairs = 0;
    for (const PoseProblem& f : problem.frames) round->window_pairs += f.observations.size();
    round->summary = OptimizeWindow(problem, optimizer, &poses);
    solved = poses[0];
  } else {
    PoseProblem problem = window.fixed;
    internal::AppendPairs(round->matches, 0, &problem);
    round->window_pairs = static_cast<int>(problem.observations.size());
    round->summary = OptimizePose(problem, optimizer, &solved);
  }
  if (!round->summary.IsSolutionUsable()) return false;
  *estimate = solved;
  return true;
}

// Rounds of (match at the current estimate, solve); stops early when a round's re-matching
// leaves fewer than min_pairs. Fills result->map_from_body (the estimate) and the trace.
void Tracker::Solve(const FrameInput& frame, const Prediction& prediction,
                    FrameResult* result) const {
  FrameTrace& trace = result->trace;
  const Clock::time_point build = Clock::now();
  Window window;
  BuildWindowProblem(frame, &window);
  trace.timing.solve_ms += MsSince(build);
  trace.window_frames = static_cast<int>(window.fixed.cam_from_current_body.size()) - 1;
  for (size_t f = 1; f < window.joint.frames.size(); ++f) {
    trace.window_frames += !window.joint.frames[f].observations.empty();
  }
  Rigid3d estimate = prediction.map_from_body;
  // Gates shrink after each completed round only: when refinement stops early, the final
  // re-match keeps the gates of the round that stopped (as the original code does). Shrinking
  // them once more there starved the window under a poor VIO prior (stress run: 0.16 -> 1.7 m).
  double shrink = 1.0;
  int solved_rounds = 0;
  // Joint window: the current pose is tied to the window's by a VIO factor, so a frame with few
  // pairs of its own is still constrained (the window's pairs, the VIO covariance); it is solved
  // when the window problem as a whole has min_pairs and the frame at least one. Taking the
  // prediction instead dropped the frame's pairs from later windows: on sparse frames (hard
  // V2_03) the window emptied within a few frames and the track drifted off (docs/tracking.md).
  const int window_pairs = JointWindow() ? PreviousFramePairs(window.joint) : 0;
  for (int index = 0; index < options_.refinement_iterations; ++index) {
    RefinementRound& round = trace.rounds.emplace_back();
    MatcherOptions gates = options_.matcher.Shrunk(shrink);
    // The image-side rule from the second round on: the first matches at the prediction, whose
    // error can match the spacing of near-parallel map lines, and rejecting every line between
    // two of them starved the solve (hard V1_03 s22 diverged; docs/tracking.md, fourteenth pass).
    if (index == 0) gates.second_best_margin_px = 0.0;
    round.max_angle_deg = gates.max_angle_deg;
    round.max_distance_px = gates.max_distance_px;
    round.start_map_from_body = estimate;
    const Clock::time_point match = Clock::now();
    Match(frame, trace.visible_lines, estimate, gates, &round.matches, &round.candidates);
    trace.timing.matching_ms += MsSince(match);
    const int pairs = static_cast<int>(round.matches.size());
    if (index == 0) trace.pairs_before_refinement = pairs;
    if (pairs < 1 || pairs + window_pairs < options_.min_pairs) {
      trace.note = "round " + std::to_string(index) + " has " + std::to_string(pairs) + " pairs (" +
                   std::to_string(window_pairs) + " in the window), need " +
                   std::to_string(options_.min_pairs);
      break;
    }
    const Clock::time_point solve = Clock::now();
    const bool solved = SolveRound(window, &round, &estimate);
    trace.timing.solve_ms += MsSince(solve);
    if (!solved) {  // the gates stay: no solution to shrink around
      trace.note = "solver failed in round " + std::to_string(index) + ": " + round.summary.message;
      continue;
    }
    ++solved_rounds;
    trace.final_cost = round.summary.final_cost;
    trace.degeneracy = round.summary.degeneracy;
    shrink *= options_.refinement_shrink;
  }
  result->map_from_body = estimate;
  if (solved_rounds == 0) {
    const int first = trace.pairs_before_refinement;
    result->fallback = first < 1 || first + window_pairs < options_.min_pairs
                           ? Fallback::kTooFewPairs
                           : Fallback::kSolverFailed;
    result->fallback_detail = trace.note;
    return;
  }
  const Clock::time_point match = Clock::now();
  Match(frame, trace.visible_lines, estimate, options_.matcher.Shrunk(shrink), &trace.final_matches,
        &trace.final_candidates);
  trace.timing.matching_ms += MsSince(match);
  trace.pairs_after_refinement = static_cast<int>(trace.final_matches.size());
}

FrameResult Tracker::Track(const FrameInput& frame) {
  LINELOC_CHECK(state_.initialized);
  const Clock::time_point start = Clock::now();
  FrameResult result;
  FrameTrace& trace = result.trace;
  trace.time_s = frame.time_s;
  trace.mode = options_.solver;
  const Prediction prediction = Predict(frame);
  trace.predicted_map_from_body = prediction.map_from_body;
  trace.prediction_source = prediction.source;
  VisibilityOptions visibility = options_.visibility;
  if (trace.mode == SolverMode::kReference) visibility.fixed_step_clipping = true;
  ComputeVisibleLines(map_, camera_, CamFromMap(prediction.map_from_body), visibility,
                      &trace.visible_lines);
  trace.visibility = CountVisibility(trace.visible_lines);
  trace.timing.visibility_ms = MsSince(start);
  Solve(frame, prediction, &result);
  // Guard: the solved motion since the last frame against the predicted one.
  const Rigid3d& last = state_.window.back().map_from_body;
  const Rigid3d solved_motion = last.Inverse() * result.map_from_body;
  trace.jump_m = TranslationDistance(solved_motion, prediction.body_prev_from_body);
  trace.jump_deg = RotationDistanceDeg(solved_motion, prediction.body_prev_from_body);
  const double jump_sigma = options_.max_jump_sigma;
  const bool sigma_guard = JointWindow() && jump_sigma > 0;
  const double max_jump_m =
      sigma_guard ? std::min(options_.max_jump_m, PlausibleJumpM(jump_sigma, frame.time_s))
                  : options_.max_jump_m;
  // Joint window: also the rotation (hard V2_01 seed 5 turned 12 degrees in 2-5 degree steps on
  // 1-4 clutter pairs per frame while lost; docs/tracking.md), when the VIO predicted it (a
  // constant-velocity prediction knows nothing of a turn).
  const double max_jump_deg =
      sigma_guard && options_.jump_floor_deg > 0 && prediction.source == PredictionSource::kVio
          ? std::min(options_.max_jump_deg, PlausibleJumpDeg(jump_sigma, frame.time_s))
          : options_.max_jump_deg;
  if (!result.is_fallback() && (trace.jump_m > max_jump_m || trace.jump_deg > max_jump_deg)) {
    result.fallback = Fallback::kJumpGuard;
    char detail[96];
    std::snprintf(detail, sizeof(detail), "%.3f m, %.2f deg from the prediction", trace.jump_m,
                  trace.jump_deg);
    result.fallback_detail = detail;
  }
  // Dead-reckoning guard: a solve its own evidence does not call tracked stays within the
  // guard's limits, with dead_reckoning_sigma, of the VIO dead reckoning (TrackerOptions).
  const double dead_reckoning_sigma = options_.dead_reckoning_sigma;
  const std::optional<Rigid3d> dead_reckoning =
      !result.is_fallback() && JointWindow() && dead_reckoning_sigma > 0 ? DeadReckoning(frame)
                                                                         : std::nullopt;
  if (dead_reckoning) {
    const double off_m = TranslationDistance(result.map_from_body, *dead_reckoning);
    const double off_deg = RotationDistanceDeg(result.map_from_body, *dead_reckoning);
    const double limit_deg = options_.jump_floor_deg > 0
                                 ? PlausibleJumpDeg(dead_reckoning_sigma, frame.time_s)
                                 : std::numeric_limits<double>::infinity();
    const double position_sigma = options_.dead_reckoning_position_sigma > 0
                                      ? options_.dead_reckoning_position_sigma
                                      : dead_reckoning_sigma;
    if (off_m > PlausibleJumpM(position_sigma, frame.time_s) || off_deg > limit_deg) {
      Evaluate(frame, &result);
      if (result.trace.confidence != Confidence::kTracked) {
        result.fallback = Fallback::kJumpGuard;
        char detail[112];
        std::snprintf(detail, sizeof(detail),
                      "%.3f m, %.2f deg from the VIO dead reckoning since the last tracked frame",
                      off_m, off_deg);
        result.fallback_detail = detail;
      }
    }
  }
  if (result.is_fallback()) {
    result.map_from_body = prediction.map_from_body;
    trace.final_matches.clear();
    trace.pairs_after_refinement = 0;
  }
  const Clock::time_point evaluate = Clock::now();
  Evaluate(frame, &result);
  trace.timing.evaluate_ms = MsSince(evaluate);
  const RecoveryOptions& recovery = options_.recovery;
  const int interval =
      state_.recovery_interval > 0 ? state_.recovery_interval : recovery.min_interval_frames;
  if (recovery.enabled && trace.mode == SolverMode::kFast &&
      (trace.evidence.weak_run >= recovery.after_weak_frames || RecentlyWeak(trace)) &&
      state_.frames_since_recovery >= interval) {
    Recover(frame, &result);
    // Rate limit: a refused attempt doubles the interval (RecoveryOptions).
    trace.recovery.interval_frames = trace.recovery.accepted
                                         ? recovery.min_interval_frames
                                         : std::min(recovery.max_interval_frames, 2 * interval);
  }
  result.cam_from_map = CamFromMap(result.map_from_body);
  Commit(frame, result);
  trace.timing.recovery_ms = trace.recovery.ms;
  trace.timing.total_ms = MsSince(start);
  return result;
}

// Appends the frame to the window, drops the oldest beyond window_size, updates the velocity.
void Tracker::Commit(const FrameInput& frame, const FrameResult& result) {
  const WindowFrame& last = state_.window.back();
  const double dt = frame.time_s - last.time_s;
  const RecoveryAttempt& recovery = result.trace.recovery;
  state_.frames_since_recovery = recovery.attempted ? 0 : state_.frames_since_recovery + 1;
  if (recovery.attempted) {
    state_.recovery_interval = recovery.interval_frames;
  } else if (state_.frames_since_recovery > options_.recovery.max_interval_frames) {
    state_.recovery_interval = 0;  // a long time without an attempt: back to the minimum
  }
  if (recovery.window_accepted) {  // the window moved: its new poses and pairs, newest first
    const int count = static_cast<int>(state_.window.size());
    for (size_t f = 0; f < recovery.window_poses.size() && static_cast<int>(f) < count; ++f) {
      WindowFrame& moved = state_.window[count - 1 - f];
      moved.map_from_body = recovery.window_poses[f];
      moved.matches = recovery.window_matches[f];
    }
  }
  if (recovery.accepted && !recovery.window_accepted) {  // the window belongs to the lost track
    state_.window.clear();
    state_.angular_rate.setZero();
    state_.linear_rate.setZero();
  } else if (dt > 0) {  // `last` is the window's newest frame, moved if the window moved
    const Rigid3d motion = last.map_from_body.Inverse() * result.map_from_body;
    state_.angular_rate = AxisAngleFromQuaternion(motion.rotation) / dt;
    state_.linear_rate = motion.translation / dt;
  }
  state_.window.push_back({frame.time_s, result.map_from_body, frame.prior_map_from_body,
                           result.trace.final_matches, frame.lines});
  while (static_cast<int>(state_.window.size()) > std::max(1, options_.window_size)) {
    state_.window.pop_front();
  }
  ++state_.frames_tracked;
  state_.weak_run = result.trace.evidence.weak_run;
  state_.recent_weak =
      (state_.recent_weak << 1) | std::uint64_t{result.trace.confidence != Confidence::kTracked};
  // The anchor of the limits and of the dead reckoning: the last tracked frame, or (with the
  // dead-reckoning guard) the last accepted recovery, whose pose the track now follows.
  if (result.trace.confidence == Confidence::kTracked ||
      (options_.dead_reckoning_sigma > 0 && recovery.accepted)) {
    state_.last_tracked.Set(frame.time_s, result.map_from_body, frame.prior_map_from_body);
  }
  state_.last_confidence = result.trace.confidence;
  // The solid anchor: this frame ends a run of solid_anchor_run tracked frames (recent_weak's
  // bit 0 is this frame).
  const int run = options_.recovery.solid_anchor_run;
  if (run > 0 && state_.frames_tracked >= run &&
      (state_.recent_weak & ((std::uint64_t{2} << (run - 1)) - 1)) == 0) {
    state_.solid_anchor.Set(frame.time_s, result.map_from_body, frame.prior_map_from_body);
    state_.solid_anchor_earned = true;
  }
}

}  // namespace lineloc::core
