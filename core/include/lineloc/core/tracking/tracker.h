#pragma once

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/registration/registration.h"
#include "lineloc/core/rigid3.h"
#include "lineloc/core/tracking/matcher.h"
#include "lineloc/core/tracking/pose_optimizer.h"
#include "lineloc/core/tracking/visibility.h"
#include "lineloc/core/tracking/window_optimizer.h"

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace lineloc::core {

class FieldVisitor;

// How far a frame's result can be trusted, from its evidence (FrameTrace::evidence):
// kTracked: enough of the expected pairs matched and fit; kWeak: thin or ambiguous evidence, or the
// prediction was taken; kLost: the evidence contradicts the pose (few of the expected pairs match,
// or the matched ones do not fit), or too many weak frames in a row.
enum class Confidence { kTracked, kWeak, kLost };
const char* ConfidenceName(Confidence confidence);

// Thresholds of the confidence (config section `confidence`).
struct ConfidenceOptions {
  double inlier_px = 3.0;              // a pair fits when its endpoint residual RMS is below this
  double tracked_match_ratio = 0.3;    // pairs / expected pairs for kTracked
  double lost_match_ratio = 0.1;       // below: kLost (when at least min_pairs are expected)
  double tracked_inlier_ratio = 0.6;   // fitting pairs / pairs for kTracked
  double lost_inlier_ratio = 0.3;      // below: kLost
  double min_direction_spread = 0.05;  // below (all matched lines near parallel): kWeak
  int lost_after_weak_frames = 10;     // this many non-tracked frames in a row: kLost

  bool IsValid(std::string* error) const;
  void VisitFields(FieldVisitor* v);
};

// Automatic recovery (config section `recovery`), fast mode only: the reference mode keeps the
// original behaviour. Once `after_weak_frames` frames in a row are not tracked, the frame is
// registered (RegisterFrame, the wide basin) from the tracker's pose. Verification: at the
// registered pose the frame is matched with the normal gates and judged like any frame; the pose
// is accepted only when that says tracked and it fits more pairs than the tracker's result by
// accept_sigma * sqrt(sum of both counts) (0: any more); tracking then resumes from it with a
// fresh window. Rate limit: at most one attempt per interval, which starts at
// `min_interval_frames` and doubles after every refused attempt up to `max_interval_frames`
// (back to the minimum after an accepted attempt, or when the track went longer than
// max_interval_frames without one). The default keeps the interval fixed (max = min): backing
// off to 160 frames let hard V2_01 diverge (docs/tracking.md), the attempts during an excursion
// are what end it.
struct RecoveryOptions {
  bool enabled = true;
  int after_weak_frames = 3;
  // Also attempt when at least recent_weak_frames of the last recent_frames frames (this one
  // included) were not tracked: a slow false lock onto near-parallel lines alternates tracked and
  // weak frames and never makes a run of after_weak_frames (hard V2_01 seed 12 slid 1.2 m in 4 s
  // that way); recent_weak_frames 0: off.
  int recent_frames = 20;
  int recent_weak_frames = 8;
  int min_interval_frames = 20;
  int max_interval_frames = 20;
  double accept_sigma = 0.0;
  // Plausibility: the registered pose may move the body at most max_jump_sigma x the tracker's
  // uncertainty (TrackerOptions::jump_floor_m grown by the VIO drift since the last tracked
  // frame) from the tracker's pose, and turn it at most max_jump_sigma x sqrt(jump_floor_deg^2 +
  // VIO rotation sigma^2) (when check_rotation and TrackerOptions::jump_floor_deg > 0); 0 = no
  // limit. With
  // dead_reckoning_anchor the registered pose is also plausible when it is that close to the
  // VIO dead reckoning from the last tracked frame: the weak frames' solves since can carry the
  // tracker's pose farther than the VIO drift (hard V2_03 seed 2: a registration 0.07 m from
  // the truth refused as 0.63 m from the tracker's pose; docs/tracking.md, eighth pass).
  double max_jump_sigma = 3.0;
  bool dead_reckoning_anchor = true;
  // dead_reckoning_start: when the registration from the tracker's pose does not verify as
  // tracked with more fitting pairs than the tracker's, register a second time from the VIO dead
  // reckoning since the last tracked frame (when that is farther from the tracker's pose than
  // TrackerOptions::jump_floor_m / jump_floor_deg) and judge the better of the two. In a lost
  // stretch the solves on clutter carry the tracker 0.2-0.4 m off, outside the registration's
  // basin, while the dead reckoning drifts only with the VIO: hard V2_01 seed 33 3.79 -> 0.38 m,
  // seed 6 0.21 -> 0.04 m (docs/tracking.md, twelfth pass).
  bool dead_reckoning_start = true;
  // solid_anchor_run: the dead reckoning starts at the last frame called tracked, and in a long
  // lost stretch single frames locked onto clutter look tracked 0.6-1.5 m off (hard V1_03 seed
  // 27 frames 700-780): both starts above then lie outside the registration's basin and every
  // later registration is refused as implausible (2.35 m at the end). The solid anchor is the
  // last frame that ended a run of this many tracked frames in a row (this one included). When it
  // is older than the last tracked frame and neither registration above verifies as tracked with
  // more fitting pairs than the tracker's, a third one starts at the VIO dead reckoning from the
  // solid anchor (when that is farther than the floors from the dead reckoning, or from the
  // tracker's pose without one; judged as the second is), and a registered pose within the
  // plausibility limits of that dead reckoning, grown by the VIO drift since the solid anchor,
  // is plausible too. 0: off (docs/tracking.md, thirteenth pass).
  int solid_anchor_run = 11;
  bool check_rotation = true;  // the rotation limit above (false: the translation only)
  // The registration's translation hypotheses (on by default for `register` and the GUI) make
  // the wide basin wider but let recovery accept more wrong poses: with them hard V1_03 seed 1
  // diverged (3.95 m, was 0.098) and V2_01 ended 0.78 m (was 0.088). Off: recovery registers
  // as before them.
  bool translation_hypotheses = false;
  // Position search (position_search_radius_m > 0): when none of the registrations above
  // verifies and the plausibility limit (max_jump_sigma x the tracker's uncertainty) exceeds
  // position_search_min_m, camera positions on a grid (position_search_step_m) within the
  // smaller of position_search_radius_m and that limit of the VIO dead reckoning since the last
  // tracked frame (of the tracker's pose without one) are scored on the frame's line distance
  // field at its rotation (SearchPositions), and the frame is registered from the
  // position_search_starts best; each is judged as the starts above. A tracker lost in a sparse
  // stretch comes out of it 0.5-1.5 m off, far outside the registration's basin (~0.2 m), where
  // every start above stays (hard V2_01 seed 49 frames 1032-1460: 21 refused attempts in rich
  // views, the registrations 0.5-1.8 m off; docs/tracking.md, fifteenth pass).
  double position_search_radius_m = 1.0;
  double position_search_min_m = 0.3;
  double position_search_step_m = 0.1;
  int position_search_starts = 3;
  bool position_search_coarse = true;  // coarse to fine (PositionSearchOptions::coarse)
  // Window hypotheses (joint window only), tried when the registration is not accepted: the
  // whole window and the current frame moved along the camera's optical axis by +-k x
  // window_hypothesis_step_m (k = 1..window_hypotheses), every frame re-matched at its moved pose
  // and the window solved again; the best is accepted when its frames fit (without the max_pairs
  // budget) window_accept_ratio times as many pairs as the unmoved window re-matched the same
  // way, and window_accept_sigma x sqrt(sum of both) more. The window is kept (moved, with its
  // new pairs). A slow false lock onto near-parallel lines slides the whole window along the
  // depth, which the frame's own evidence and the VIO hardly see (docs/tracking.md, ninth pass).
  // window_registration: one more such hypothesis, the window moved rigidly so the current
  // frame lands on the registered pose (however far; the window's evidence judges it). A
  // registration refused on its own frame's few pairs in a sparse view is often right: hard
  // V2_01 seed 1 frame 1088, registered 0.055 m from the truth with the tracker 0.25 m off,
  // fitted 17 pairs against the tracker's 6, short of the margin; the window there fits 167
  // against 64 (docs/tracking.md, tenth pass).
  // window_registration_max_deg: that hypothesis only when the registered pose is turned at most
  // this much from the nearest of the anchors (the tracker's pose, the VIO dead reckonings since
  // the last tracked frame and since the solid anchor; 0: no limit). The VIO's rotation drifts a
  // few tenths of a degree in 10 s, a tracker lost for a while is 1-5 degrees off; of the 49
  // accepted in hard V2_01 / V1_03 seeds 1-36, the 18 that turned the window more than 5 degrees
  // from the tracker's all left the rotation worse (2 -> 12 degrees at V2_01 seed 13 frame 1092;
  // docs/tracking.md, eleventh pass). The good ones of hard V2_01 seeds 1-54 were 1.2-2.3
  // degrees from the nearest anchor; one 3.0 degrees from all three (hard V1_01 seed 10 frame
  // 2847) took the track from 0.39 to 3.3 degrees off and the run ended lost (sixteenth pass).
  // window_registration_start_max_deg: the same limit until the track has earned a solid anchor
  // (solid_anchor_run tracked frames in a row): until then every anchor is the start, a pose a
  // person gave, which can be a few degrees off (`lineloc track` from 5 degrees / 20 cm off
  // recovers at frame 2 this way: tests/app/track_register_first_test.cpp).
  // window_lateral_hypotheses: the same shifts, +-k x window_hypothesis_step_m for k = 1..this,
  // along the camera's x and y axes (an excursion in a sparse view has a lateral part as large
  // as its depth one: hard V2_01 seed 1 frame 686, 0.43 m off, 0.34 m of it along z).
  // window_diagonal_hypotheses: +-k x step along the optical axis together with +-k x step
  // along the camera's x or y axis, k = 1..this (a false lock in a dense view drifts along y and
  // z together: hard V2_01 seed 1 frames 659-712, body y -0.26 m and z -0.34 m at frame 686).
  int window_hypotheses = 4;
  int window_lateral_hypotheses = 2;
  int window_diagonal_hypotheses = 2;
  bool window_registration = true;
  double window_registration_max_deg = 2.5;
  double window_registration_start_max_deg = 5.0;
  double window_hypothesis_step_m = 0.1;
  double window_accept_ratio = 1.2;
  double window_accept_sigma = 3.0;
  RegistrationOptions registration;  // LinelocConfig copies its `registration` section here

  bool IsValid(std::string* error) const;
  void VisitFields(FieldVisitor* v);  // this struct's own fields (registration aside)
};

// The per-keyframe pipeline: prediction -> visibility -> matching -> window optimisation ->
// refinement -> jump guard (Yu et al. 2020). The component options are nested; the config file
// has one section each (visibility, matcher, optimizer, tracker).
struct TrackerOptions {
  int window_size = 10;            // N: previous keyframes whose pairs join the current frame's
  int refinement_iterations = 2;   // solve rounds; each is followed by re-matching
  double refinement_shrink = 0.8;  // theta0 and d0 are multiplied by this after every round
  int min_pairs = 8;               // fewer pairs in the current frame: take the prediction
  double max_jump_m = 0.8;         // guard: the solution may differ from the predicted motion by
  double max_jump_deg = 10.0;      //   at most this much, else the prediction is taken
  // Joint window: the solved position may also differ from the prediction by at most
  // max_jump_sigma x sqrt(jump_floor_m^2 + sigma_t^2), sigma_t the vio translation sigma over the
  // time since the last tracked frame (the prediction's uncertainty: the last tracked pose's own,
  // jump_floor_m, grown by the VIO's drift since); 0 = only max_jump_m.
  double max_jump_sigma = 3.0;
  double jump_floor_m = 0.05;
  // The same guard on the rotation: at most max_jump_sigma x sqrt(jump_floor_deg^2 + vio rotation
  // sigma^2) from the predicted rotation (3 x 0.33 = 1 degree per frame after a tracked one; the
  // VIO's own relative rotation is good to ~0.01 degree per frame); only when the VIO predicted
  // the frame. 0: max_jump_deg only.
  double jump_floor_deg = 0.33;
  // Dead-reckoning guard (joint window; 0: off): a solve its own evidence does not call tracked
  // is also refused (the prediction taken) when it is farther from the VIO dead reckoning since
  // the last tracked frame than the limits above with dead_reckoning_sigma instead of
  // max_jump_sigma (the rotation, with jump_floor_deg; the position with
  // dead_reckoning_position_sigma below, when that is not 0). The guard above measures each
  // step against its own prediction with a limit that grows with the time lost, so in a lost
  // stretch solves on clutter turn and walk the pose away step by step (hard V2_01 seed 13,
  // frames 1025-1090: 0.04 -> 1.1 m and 2.4 degrees in 3 s, where the VIO's rotation drifts a
  // few hundredths of a degree). A solve its evidence calls tracked passes: the anchor itself can
  // be wrong. The anchor is the last tracked frame or, with this guard, the last accepted
  // recovery. 6 (about 2 degrees): at 3 the guard refused right solves after a poor anchor, and
  // its rotation limit is what matters (docs/tracking.md, eleventh pass).
  double dead_reckoning_sigma = 6.0;
  // The same guard's position limit with this sigma instead (0: dead_reckoning_sigma). 3: a
  // weak stretch can be a slow false lock that walks the window off along lines it re-matches at
  // each shifted pose (hard V2_01 seed 61, frames 1128-1170: weak frames 0.09 -> 1.3 m off in 2 s,
  // within the 6 sigma limit, and a 4.8 m divergence after); the rotation keeps 6 (at 3 it refused
  // right solves after a poor anchor; docs/tracking.md, eleventh and seventeenth passes).
  double dead_reckoning_position_sigma = 3.0;
  SolverMode solver = SolverMode::kFast;  // kReference: the original configuration
  bool record_candidates = true;          // the trace keeps every candidate pair (for the GUI)

  VisibilityOptions visibility;
  MatcherOptions matcher;
  PoseOptimizerOptions optimizer;
  VioNoiseOptions vio;  // fast mode: the window's VIO factors (reference mode: VIO exact)
  ConfidenceOptions confidence;
  RecoveryOptions recovery;

  bool IsValid(std::string* error) const;  // this struct's fields and the nested options
  void VisitFields(FieldVisitor* v);       // this struct's own fields (section `tracker`)
};

// One keyframe's input.
struct FrameInput {
  double time_s = 0.0;
  std::vector<Segment2d> lines;  // detected 2D lines, undistorted px
  // The VIO pose of the body in the VIO's own frame; only relative motion between frames is used.
  // Without it the tracker predicts with constant velocity.
  std::optional<Rigid3d> prior_map_from_body;
};

// One solve round: matching with the round's gates at the round's start pose, then the solver.
struct RefinementRound {
  double max_angle_deg = 0.0, max_distance_px = 0.0;  // the round's gates
  Rigid3d start_map_from_body;
  std::vector<LineMatch> matches;           // the current frame's pairs
  std::vector<CandidateRecord> candidates;  // every pair looked at (record_candidates)
  int window_pairs = 0;                     // pairs in the problem, current frame included
  PoseOptimizerSummary summary;             // iterates: pose and cost after each iteration
};

// Where a frame's predicted pose came from.
enum class PredictionSource {
  kVio,               // the VIO relative motion since the last frame
  kConstantVelocity,  // no prior on this or the last frame: the last estimated velocity
};
const char* PredictionSourceName(PredictionSource source);

// Why a frame's result is the prediction rather than a solve (kNone: it was solved).
enum class Fallback {
  kNone,
  kTooFewPairs,   // the first round's matching left fewer than min_pairs
  kSolverFailed,  // every round ended without a usable solution (or a later round starved)
  kJumpGuard,     // the solved motion differs from the predicted one by more than the guard
};
const char* FallbackName(Fallback fallback);

// What a frame's confidence was decided from (at the result; for a fallback, at the prediction).
struct ConfidenceEvidence {
  int pairs = 0;           // current-frame pairs: final_matches, or the first round's on fallback
  int expected_pairs = 0;  // min(2D lines, visible map lines, matcher.max_pairs)
  double match_ratio = 0.0;
  int inliers = 0;  // pairs whose endpoint residual RMS is below confidence.inlier_px
  double inlier_ratio = 0.0;
  double residual_rms_px = 0.0;  // over the pairs
  double direction_spread = 0.0;
  // Few of the expected pairs fit, or few of the pairs do: lost on this evidence alone (not
  // only after lost_after_weak_frames non-tracked frames).
  bool contradicted = false;
  int weak_run = 0;     // non-tracked frames in a row, this one included
  int recent_weak = 0;  // non-tracked frames among the last recovery.recent_frames, this one too
};

// A recovery attempt on this frame (FrameTrace::recovery).
struct RecoveryAttempt {
  bool attempted = false;
  bool accepted = false;  // the frame's result is the registered pose; the window restarts
  double ms = 0.0;        // registration and verification
  double field_ms = 0.0;  // of ms: the frame's distance field, built once for every start
  Rigid3d registered_map_from_body;
  ConfidenceEvidence evidence;  // of the registered pose (the verification)
  int tracker_inliers = 0;      // the tracker's result's fitting pairs (its evidence)
  double jump_m = 0.0;          // body translation from the tracker's pose to the registered one
  double jump_deg = 0.0;        // and rotation
  double max_jump_m = 0.0;      // what the plausibility limits allowed (0: no limit)
  double max_jump_deg = 0.0;
  // From the VIO dead reckoning since the last tracked frame (RecoveryOptions::
  // dead_reckoning_anchor; -1: not used).
  double dead_reckoning_jump_m = -1.0, dead_reckoning_jump_deg = -1.0;
  // From the VIO dead reckoning since the solid anchor (RecoveryOptions::solid_anchor_run; -1:
  // not used), that anchor's age and its limits, grown with the time since it (0: none).
  double solid_anchor_jump_m = -1.0, solid_anchor_jump_deg = -1.0;
  double solid_anchor_age_s = 0.0;
  double solid_anchor_max_jump_m = 0.0, solid_anchor_max_jump_deg = 0.0;
  // Registrations run (1 to 3: RecoveryOptions::dead_reckoning_start, solid_anchor_run) and
  // where the pose judged above started: the VIO dead reckoning, or the one from the solid anchor
  // (neither: the tracker's pose).
  int starts = 0;
  bool from_dead_reckoning = false;
  bool from_solid_anchor = false;
  // The position search (RecoveryOptions::position_search_radius_m): its radius (0: not run) and
  // whether the pose judged above started at one of its positions.
  double position_search_radius_m = 0.0;
  bool from_position_search = false;
  int interval_frames = 0;  // the rate limit after this attempt
  std::string detail;       // why it was refused, or the registration's report
  // Window hypotheses (RecoveryOptions::window_hypotheses, window_lateral_hypotheses,
  // window_diagonal_hypotheses, window_registration): whether any was tried; the best one, a
  // shift (metres in the current camera's frame: x, y, z along the optical axis) or the
  // registered pose (window_registered, shift zero); the fitting pairs of the moved and the
  // unmoved window; and, when accepted, the window's new poses and pairs (newest first).
  bool window_tried = false;
  bool window_registered = false;
  // The hypothesis at the registered pose: the registration's turn from the nearest anchor and
  // the limit it was held to (RecoveryOptions::window_registration_max_deg, or _start_max_deg
  // before the track earned a solid anchor; 0: no limit); turned farther, it was not tried.
  double window_registration_turn_deg = -1.0;  // -1: not considered
  double window_registration_limit_deg = 0.0;
  Eigen::Vector3d window_shift_cam = Eigen::Vector3d::Zero();
  int window_score = 0, window_base_score = 0;
  bool window_accepted = false;
  std::vector<Rigid3d> window_poses;
  std::vector<std::vector<LineMatch>> window_matches;
};

// Wall time of Track()'s stages, ms (steady clock; the bench's per-stage breakdown).
struct FrameTiming {
  double visibility_ms = 0.0;  // prediction and visible lines
  double matching_ms = 0.0;    // every round's matching and the final re-match
  double solve_ms = 0.0;       // window building and the solver, every round
  double evaluate_ms = 0.0;    // the confidence
  double recovery_ms = 0.0;    // registration and verification (RecoveryAttempt::ms)
  double total_ms = 0.0;       // Track() as a whole
};

// Everything a frame's result came from, read-only, for the GUI and the stats.
struct FrameTrace {
  double time_s = 0.0;
  SolverMode mode = SolverMode::kFast;
  Rigid3d predicted_map_from_body;
  PredictionSource prediction_source = PredictionSource::kVio;
  std::vector<VisibleLine> visible_lines;  // every map line with its state, at the prediction
  VisibilityCounts visibility;
  std::vector<RefinementRound> rounds;
  std::vector<LineMatch> final_matches;  // re-matched at the result: the frame's window pairs
  std::vector<CandidateRecord> final_candidates;
  int pairs_before_refinement = 0;  // current-frame pairs of the first round
  int pairs_after_refinement = 0;   // final_matches.size()
  int window_frames = 0;            // previous keyframes contributing pairs
  double final_cost = 0.0;
  PoseDegeneracy degeneracy;            // of the last solve
  double jump_m = 0.0, jump_deg = 0.0;  // solution vs predicted motion
  std::string note;                     // e.g. why refinement stopped early
  Confidence confidence = Confidence::kTracked;
  ConfidenceEvidence evidence;
  RecoveryAttempt recovery;
  FrameTiming timing;
};

struct FrameResult {
  Rigid3d map_from_body;
  Rigid3d cam_from_map;
  Fallback fallback = Fallback::kNone;  // kNone unless the prediction was taken
  std::string fallback_detail;          // human-readable why (counts, guard values); empty if kNone
  bool is_fallback() const { return fallback != Fallback::kNone; }
  FrameTrace trace;
};

// A keyframe kept in the window.
struct WindowFrame {
  double time_s = 0.0;
  Rigid3d map_from_body;                   // the tracker's estimate
  std::optional<Rigid3d> prior_from_body;  // the VIO pose, in the VIO frame
  std::vector<LineMatch> matches;          // its final pairs (empty for fallback frames)
  std::vector<Segment2d> lines;            // its 2D lines (re-matched by window hypotheses)
};

// A frame's pose the tracker trusts, with its VIO pose: where a dead reckoning starts.
struct PoseAnchor {
  double time_s = 0.0;
  Rigid3d map_from_body;
  std::optional<Rigid3d> prior;  // the VIO pose, in the VIO frame

  void Set(double time, const Rigid3d& pose, const std::optional<Rigid3d>& vio_pose) {
    time_s = time;
    map_from_body = pose;
    prior = vio_pose;
  }
};

// What Track() depends on besides its input and options: copy it to re-run a frame.
struct TrackerState {
  bool initialized = false;
  std::deque<WindowFrame> window;  // oldest first; back() is the last tracked frame
  // Body velocity for constant-velocity prediction: axis-angle rate (rad/s) and translation rate
  // (m/s) of body_prev_from_body.
  Eigen::Vector3d angular_rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_rate = Eigen::Vector3d::Zero();
  int frames_tracked = 0;
  int weak_run = 0;               // non-tracked frames in a row up to the last one
  std::uint64_t recent_weak = 0;  // bit k set: the frame k + 1 frames back was not tracked
  // The last frame judged tracked (or the start; with the dead-reckoning guard also the last
  // accepted recovery): the anchor of the guard's limits and of the dead reckoning.
  PoseAnchor last_tracked;
  Confidence last_confidence = Confidence::kTracked;  // of the last frame
  int frames_since_recovery = 1 << 20;                // frames since the last recovery attempt
  int recovery_interval = 0;  // the current rate limit, frames (0: min_interval_frames)
  // The last frame that ended a run of RecoveryOptions::solid_anchor_run tracked frames (or the
  // start): the third registration start's anchor.
  PoseAnchor solid_anchor;
  bool solid_anchor_earned = false;  // set by such a run (not the start)
};

class Tracker {
 public:
  // The map is referenced, not copied: it must outlive the tracker.
  Tracker(const LineMap& map, const Camera& camera, const Rigid3d& body_from_cam,
          TrackerOptions options);

  // Starts (or restarts) at a known pose, e.g. ground truth or PnP.
  void Initialize(double time_s, const Rigid3d& map_from_body,
                  const std::optional<Rigid3d>& prior_from_body = std::nullopt);
  bool initialized() const { return state_.initialized; }

  // Tracks one keyframe (frames in time order). Requires Initialize().
  FrameResult Track(const FrameInput& frame);
  // Track() is a pure function of (state, options, input): restoring a saved state and tracking
  // the same frame again gives the same result (the GUI re-runs frames so).
  TrackerState SaveState() const { return state_; }
  void RestoreState(const TrackerState& state) { state_ = state; }
  const TrackerOptions& options() const { return options_; }
  void set_options(const TrackerOptions& options) { options_ = options; }

 private:
  struct Prediction;
  struct Window;
  Prediction Predict(const FrameInput& frame) const;
  bool JointWindow() const;
  void BuildWindowProblem(const FrameInput& frame, Window* window) const;
  void Solve(const FrameInput& frame, const Prediction& prediction, FrameResult* result) const;
  bool SolveRound(const Window& window, RefinementRound* round, Rigid3d* estimate) const;
  void Evaluate(const FrameInput& frame, FrameResult* result) const;
  void Recover(const FrameInput& frame, FrameResult* result) const;
  struct Registration;
  void RegisterFrom(const FrameInput& frame, const LineDistanceField& field,
                    const Rigid3d& from_map_from_body, Registration* out) const;
  void RegisterForRecovery(const FrameInput& frame, const Rigid3d& tracker_pose,
                           int tracker_inliers, const std::optional<Rigid3d>& dead_reckoning,
                           const std::optional<Rigid3d>& solid_dead_reckoning,
                           RecoveryAttempt* attempt, Registration* best) const;
  void Verify(const FrameInput& frame, const Rigid3d& map_from_body, const MatcherOptions& gates,
              FrameResult* out) const;
  struct Reassociation;
  void Reassociate(const FrameInput& frame, const Rigid3d& current, const Rigid3d& moved_from_map,
                   Reassociation* out) const;
  void TryWindowHypotheses(const FrameInput& frame, const Rigid3d* registered,
                           FrameResult* result) const;
  int FittingPairs(const std::vector<LineMatch>& matches, const Rigid3d& map_from_body) const;
  void Commit(const FrameInput& frame, const FrameResult& result);
  Rigid3d CamFromMap(const Rigid3d& map_from_body) const;
  // sigma x the prediction's uncertainty at time_s (TrackerOptions::max_jump_sigma), metres.
  double PlausibleJumpM(double sigma, double time_s) const;
  double PlausibleJumpDeg(double sigma, double time_s) const;
  // The same for the time since `anchor_time_s` instead of the last tracked frame.
  double PlausibleJumpMSince(double sigma, double anchor_time_s, double time_s) const;
  double PlausibleJumpDegSince(double sigma, double anchor_time_s, double time_s) const;
  bool RecentlyWeak(const FrameTrace& trace) const;
  std::optional<Rigid3d> DeadReckoning(const FrameInput& frame) const;
  // `anchor` moved by the VIO motion since (none without both VIO poses).
  static std::optional<Rigid3d> DeadReckoningFrom(const PoseAnchor& anchor,
                                                  const FrameInput& frame);
  // From the solid anchor, when it is older than the last tracked frame (else none: it is the
  // same as DeadReckoning) and the option is on.
  std::optional<Rigid3d> SolidAnchorDeadReckoning(const FrameInput& frame) const;
  void Match(const FrameInput& frame, const std::vector<VisibleLine>& visible,
             const Rigid3d& map_from_body, const MatcherOptions& gates,
             std::vector<LineMatch>* matches, std::vector<CandidateRecord>* candidates) const;

  const LineMap& map_;
  Camera camera_;
  Rigid3d body_from_cam_;
  Rigid3d cam_from_body_;
  TrackerOptions options_;
  TrackerState state_;
};

}  // namespace lineloc::core
