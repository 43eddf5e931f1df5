// Automatic recovery after weak / lost frames (docs/tracking.md, "Recovery").
#include "lineloc/core/options.h"
#include "lineloc/core/tracking/tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace lineloc::core {

bool RecoveryOptions::IsValid(std::string* error) const {
  const auto fail = [&](const char* what) {
    if (error) *error = std::string("recovery: ") + what;
    return false;
  };
  if (after_weak_frames < 1 || min_interval_frames < 1) {
    return fail("after_weak_frames and min_interval_frames must be >= 1");
  }
  if (recent_frames < 1 || recent_frames > 64 || recent_weak_frames < 0 ||
      recent_weak_frames > recent_frames) {
    return fail("recent_frames must be in [1, 64], recent_weak_frames in [0, recent_frames]");
  }
  if (max_interval_frames < min_interval_frames) {
    return fail("max_interval_frames must be >= min_interval_frames");
  }
  if (!(accept_sigma >= 0)) return fail("accept_sigma must be >= 0");
  if (!(max_jump_sigma >= 0 && max_jump_sigma <= 1e3)) {
    return fail("max_jump_sigma must be in [0, 1000]");
  }
  if (window_hypotheses < 0 || window_hypotheses > 20 || window_lateral_hypotheses < 0 ||
      window_lateral_hypotheses > 20 || window_diagonal_hypotheses < 0 ||
      window_diagonal_hypotheses > 20 || !(window_hypothesis_step_m > 0) ||
      !(window_hypothesis_step_m <= 10) || !(window_accept_ratio >= 1) ||
      !(window_accept_sigma >= 0)) {
    return fail(
        "window_hypotheses, window_lateral_hypotheses and window_diagonal_hypotheses must be in "
        "[0, 20], window_hypothesis_step_m in (0, 10], window_accept_ratio >= 1, "
        "window_accept_sigma >= 0");
  }
  if (!(position_search_radius_m >= 0 && position_search_radius_m <= 5)) {
    return fail("position_search_radius_m must be in [0, 5]");
  }
  if (!(position_search_min_m >= 0) || !(position_search_step_m >= 0.02)) {
    return fail("position_search_min_m must be >= 0 and position_search_step_m >= 0.02");
  }
  if (position_search_radius_m / std::max(0.02, position_search_step_m) > 20) {
    return fail("position_search_radius_m / position_search_step_m must be at most 20");
  }
  if (position_search_starts < 1 || position_search_starts > 10) {
    return fail("position_search_starts must be in [1, 10]");
  }
  if (solid_anchor_run < 0 || solid_anchor_run > 64) {
    return fail("solid_anchor_run must be in [0, 64]");
  }
  if (!(window_registration_max_deg >= 0 && window_registration_max_deg <= 180) ||
      !(window_registration_start_max_deg >= 0 && window_registration_start_max_deg <= 180)) {
    return fail("window_registration_max_deg and _start_max_deg must be in [0, 180]");
  }
  return registration.IsValid(error);
}

void RecoveryOptions::VisitFields(FieldVisitor* v) {
  v->Field("enabled", &enabled,
           "fast mode: register the frame (wide basin) after weak/lost frames, verify, resume");
  v->Field("after_weak_frames", &after_weak_frames,
           "attempt once this many frames in a row are not tracked");
  v->Field("recent_frames", &recent_frames,
           "also attempt when recent_weak_frames of the last this many frames were not tracked "
           "(at most 64)");
  v->Field("recent_weak_frames", &recent_weak_frames,
           "see recent_frames (a slow false lock alternates tracked and weak frames); 0: off");
  v->Field("min_interval_frames", &min_interval_frames,
           "at most one attempt per interval, this long at first (registration costs ~0.3 s)");
  v->Field("max_interval_frames", &max_interval_frames,
           "the interval doubles after every refused attempt up to this; back to the minimum "
           "after an accepted one or this many frames without an attempt");
  v->Field("accept_sigma", &accept_sigma,
           "accept when the registered pose fits more pairs than the tracker's by this times "
           "sqrt(sum of both counts) (and at least one more)");
  v->Field(
      "max_jump_sigma", &max_jump_sigma,
      "refuse a registered pose farther from the tracker's than this times its uncertainty "
      "(tracker.jump_floor_m grown by the vio drift since the last tracked frame), or turned "
      "more than this times sqrt(tracker.jump_floor_deg^2 + vio rotation sigma^2); 0: no limit");
  v->Field("dead_reckoning_anchor", &dead_reckoning_anchor,
           "a registered pose is also plausible within those limits of the VIO dead reckoning "
           "from the last tracked frame (the weak frames since can carry the tracker's pose "
           "farther than the VIO drift)");
  v->Field("dead_reckoning_start", &dead_reckoning_start,
           "when the registration from the tracker's pose is not accepted, register once more "
           "from the VIO dead reckoning since the last tracked frame (when that is farther than "
           "tracker.jump_floor_m / jump_floor_deg from the tracker's pose), keep the better");
  v->Field("solid_anchor_run", &solid_anchor_run,
           "when neither of those registrations is accepted, register a third time from the VIO "
           "dead reckoning since the last frame that ended a run of this many tracked frames (when "
           "that is older than the last tracked frame), which is also a plausibility anchor; "
           "0: off");
  v->Field("check_rotation", &check_rotation,
           "refuse a registered pose turned more than max_jump_sigma x sqrt(tracker."
           "jump_floor_deg^2 + vio rotation sigma^2) from both anchors; false: translation only");
  v->Field("translation_hypotheses", &translation_hypotheses,
           "register with the registration section's translation hypotheses (off: its "
           "hypothesis_shift_m is taken as 0 here; on, hard V1_03 diverged)");
  v->Field("position_search_radius_m", &position_search_radius_m,
           "when no registration verifies and the plausibility limit exceeds "
           "position_search_min_m: score camera positions within this (and that limit) of the "
           "VIO dead reckoning on the frame's lines and register from the best few; 0: off");
  v->Field("position_search_min_m", &position_search_min_m,
           "the position search only when the plausibility limit exceeds this, metres (nearer, "
           "the registration's own basin covers it)");
  v->Field("position_search_step_m", &position_search_step_m, "its grid step, metres");
  v->Field("position_search_starts", &position_search_starts,
           "registrations from its best positions (at least position_search_step_m x 3 apart)");
  v->Field("position_search_coarse", &position_search_coarse,
           "the position search coarse to fine: a grid at twice the step and truncation first, "
           "the fine one around its best points only (~5x fewer positions in a 1 m radius)");
  v->Field("window_hypotheses", &window_hypotheses,
           "joint window, when the registration is not accepted: move the whole window along "
           "the optical axis by +-k x window_hypothesis_step_m (k = 1..this), re-match and "
           "solve each; 0: off");
  v->Field("window_lateral_hypotheses", &window_lateral_hypotheses,
           "and along the camera's x and y axes by +-k x window_hypothesis_step_m (k = 1..this); "
           "0: off");
  v->Field("window_diagonal_hypotheses", &window_diagonal_hypotheses,
           "and diagonally: +-k x window_hypothesis_step_m along the optical axis together with "
           "+-k x it along the camera's x or y axis (k = 1..this); 0: off");
  v->Field("window_registration", &window_registration,
           "joint window, when the registration is not accepted: also move the whole window so "
           "the current frame lands on the registered pose, re-match and solve it, judged like "
           "the window hypotheses");
  v->Field("window_registration_max_deg", &window_registration_max_deg,
           "that hypothesis only when the registered pose is turned at most this much from the "
           "nearest anchor (the tracker's pose, the dead reckonings), degrees; 0: no limit");
  v->Field("window_registration_start_max_deg", &window_registration_start_max_deg,
           "the same limit until the track has earned a solid anchor (every anchor is then the "
           "start, which a person gave and may be a few degrees off), degrees; 0: no limit");
  v->Field("window_hypothesis_step_m", &window_hypothesis_step_m,
           "spacing of those hypotheses, metres");
  v->Field("window_accept_ratio", &window_accept_ratio,
           "accept the best when its frames fit this times as many pairs (no max_pairs budget) "
           "as the unmoved window re-matched the same way");
  v->Field("window_accept_sigma", &window_accept_sigma,
           "and at least this times sqrt(sum of both counts) more");
}

// The frame's evidence at `map_from_body`: matched with `gates` against the lines visible there,
// judged as a solved frame (Evaluate).
void Tracker::Verify(const FrameInput& frame, const Rigid3d& map_from_body,
                     const MatcherOptions& gates, FrameResult* out) const {
  out->map_from_body = map_from_body;
  ComputeVisibleLines(map_, camera_, CamFromMap(map_from_body), options_.visibility,
                      &out->trace.visible_lines);
  out->trace.visibility = CountVisibility(out->trace.visible_lines);
  Match(frame, out->trace.visible_lines, map_from_body, gates, &out->trace.final_matches,
        &out->trace.final_candidates);
  Evaluate(frame, out);
}

// The frame registered (RegisterFrame, the wide basin) from one start and verified at its result.
struct Tracker::Registration {
  Status status;
  RegistrationSummary summary;
  FrameResult candidate;  // the registered pose with its evidence (Verify)
  bool ok = false;        // registered, finite

  bool tracked() const { return ok && candidate.trace.confidence == Confidence::kTracked; }
  int inliers() const { return candidate.trace.evidence.inliers; }
};

void Tracker::RegisterFrom(const FrameInput& frame, const LineDistanceField& field,
                           const Rigid3d& from_map_from_body, Registration* out) const {
  RegistrationOptions registration = options_.recovery.registration;
  if (!options_.recovery.translation_hypotheses) registration.chamfer.hypothesis_shift_m = 0.0;
  Rigid3d cam_from_map = CamFromMap(from_map_from_body);
  out->status = RegisterFrame(map_, camera_, field, registration, &cam_from_map, &out->summary);
  out->candidate.map_from_body = (body_from_cam_ * cam_from_map).Inverse();
  out->ok = out->status.ok() && out->candidate.map_from_body.translation.allFinite();
  if (out->ok) Verify(frame, out->candidate.map_from_body, options_.matcher, &out->candidate);
}

// From the tracker's pose; then, when that does not verify as tracked with more fitting pairs
// than the tracker's and the dead reckoning is farther from the tracker's pose than the guards'
// floors (nearer, it is the same start), once more from the VIO dead reckoning since the last
// tracked frame: a tracker carried 0.2-0.4 m off by clutter in a lost stretch lies outside the
// registration's basin where the dead reckoning often does not (RecoveryOptions::
// dead_reckoning_start). Then, when neither verifies, once more from the VIO dead reckoning since
// the solid anchor, when there is one older than the last tracked frame and it is farther than
// the floors from the dead reckoning: frames locked onto clutter that look tracked move the last
// tracked frame with them (RecoveryOptions::solid_anchor_run). A later start replaces the best so
// far when it verifies as tracked and the best does not, or both do and it fits more pairs (or
// the best did not register at all).
void Tracker::RegisterForRecovery(const FrameInput& frame, const Rigid3d& tracker_pose,
                                  int tracker_inliers, const std::optional<Rigid3d>& dead_reckoning,
                                  const std::optional<Rigid3d>& solid_dead_reckoning,
                                  RecoveryAttempt* attempt, Registration* best) const {
  // One distance field of the frame's lines for every start and the position search (each
  // registration built its own before: 2-7 per attempt, ~20 ms each).
  const auto field_start = std::chrono::steady_clock::now();
  const LineDistanceField field(camera_, frame.lines, options_.recovery.registration.chamfer);
  attempt->field_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - field_start)
          .count();
  RegisterFrom(frame, field, tracker_pose, best);
  attempt->starts = 1;
  const auto verified = [&] { return best->tracked() && best->inliers() > tracker_inliers; };
  const auto same_start = [&](const Rigid3d& a, const Rigid3d& b) {
    return TranslationDistance(a, b) <= options_.jump_floor_m &&
           RotationDistanceDeg(a, b) <= options_.jump_floor_deg;
  };
  // Another start; its registration replaces the best when it verifies as tracked and the best
  // does not, or both do and it fits more pairs (or the best did not register at all).
  const auto register_again = [&](const Rigid3d& start) {
    Registration again;
    RegisterFrom(frame, field, start, &again);
    ++attempt->starts;
    const bool replaces =
        again.ok &&
        (!best->ok || (again.tracked() && (!best->tracked() || again.inliers() > best->inliers())));
    if (replaces) *best = std::move(again);
    return replaces;
  };
  if (options_.recovery.dead_reckoning_start && dead_reckoning && !verified() &&
      !same_start(*dead_reckoning, tracker_pose)) {
    attempt->from_dead_reckoning = register_again(*dead_reckoning);
  }
  const Rigid3d& nearest = dead_reckoning ? *dead_reckoning : tracker_pose;
  if (solid_dead_reckoning && !verified() && !same_start(*solid_dead_reckoning, nearest) &&
      register_again(*solid_dead_reckoning)) {
    attempt->from_dead_reckoning = false;
    attempt->from_solid_anchor = true;
  }
  // The position search about the dead reckoning, within the plausibility limit.
  const RecoveryOptions& recovery = options_.recovery;
  const double limit_m = recovery.max_jump_sigma > 0
                             ? PlausibleJumpM(recovery.max_jump_sigma, frame.time_s)
                             : recovery.position_search_radius_m;
  if (recovery.position_search_radius_m > 0 && !verified() &&
      limit_m > recovery.position_search_min_m) {
    PositionSearchOptions search;
    search.radius_m = std::min(recovery.position_search_radius_m, limit_m);
    search.step_m = recovery.position_search_step_m;
    search.keep = recovery.position_search_starts;
    search.min_separation_m = 3.0 * search.step_m;
    search.truncation_px = recovery.registration.chamfer.search_truncation_px;
    search.coarse = recovery.position_search_coarse;
    attempt->position_search_radius_m = search.radius_m;
    const std::vector<PositionCandidate> candidates = SearchPositions(
        map_, camera_, field, recovery.registration.chamfer, search, CamFromMap(nearest));
    for (const PositionCandidate& c : candidates) {
      const Rigid3d start = (body_from_cam_ * c.cam_from_map).Inverse();
      if (same_start(start, nearest) || same_start(start, tracker_pose)) continue;
      if (register_again(start)) {
        attempt->from_dead_reckoning = false;
        attempt->from_solid_anchor = false;
        attempt->from_position_search = true;
      }
      if (verified()) break;
    }
  }
}

// Registers the frame from the tracker's pose, then verifies: at the registered pose the frame is
// matched with the normal gates and judged like any frame; accepted when that says tracked and it
// fits more pairs than the tracker's result, by accept_sigma * sqrt(sum of both counts). A false
// registration (e.g. 70 degrees off) fits few of the expected pairs. (Scoring both poses with the
// final re-match's tighter gates refused most of the registrations that ended excursions: hard
// V2_01 diverged, docs/tracking.md.) When the first registration does not verify, a second one
// starts at the VIO dead reckoning (RecoveryOptions::dead_reckoning_start), a third at the one
// from the solid anchor (solid_anchor_run), and the best is judged; the solid anchor's dead
// reckoning is also a plausibility anchor. Then, when none is accepted, the window hypotheses.
void Tracker::Recover(const FrameInput& frame, FrameResult* result) const {
  RecoveryAttempt& attempt = result->trace.recovery;
  attempt.attempted = true;
  const auto start = std::chrono::steady_clock::now();
  // The registration: from the tracker's pose, and perhaps from the VIO dead reckonings (since the
  // last tracked frame, since the solid anchor).
  const std::optional<Rigid3d> dead_reckoning = DeadReckoning(frame);
  const std::optional<Rigid3d> solid_dead_reckoning = SolidAnchorDeadReckoning(frame);
  const int tracker_inliers = result->trace.evidence.inliers;
  Registration best;
  RegisterForRecovery(frame, result->map_from_body, tracker_inliers, dead_reckoning,
                      solid_dead_reckoning, &attempt, &best);
  const Status& status = best.status;
  const RegistrationSummary& summary = best.summary;
  const FrameResult& candidate = best.candidate;
  const bool registered = best.ok;
  const ConfidenceEvidence& e = candidate.trace.evidence;
  attempt.registered_map_from_body = candidate.map_from_body;
  attempt.evidence = e;
  attempt.tracker_inliers = tracker_inliers;
  const double margin =
      options_.recovery.accept_sigma * std::sqrt(double(e.inliers + attempt.tracker_inliers));
  const bool better =
      e.inliers > attempt.tracker_inliers && e.inliers >= attempt.tracker_inliers + margin;
  // Plausible when close enough, in translation and in rotation (each limit 0: none), to one
  // anchor: the tracker's pose or the VIO dead reckoning from the last tracked frame.
  const Rigid3d& registered_pose = candidate.map_from_body;
  attempt.jump_m = TranslationDistance(registered_pose, result->map_from_body);
  attempt.jump_deg = RotationDistanceDeg(registered_pose, result->map_from_body);
  const double jump_sigma = options_.recovery.max_jump_sigma;
  if (jump_sigma > 0) {
    attempt.max_jump_m = PlausibleJumpM(jump_sigma, frame.time_s);
    if (options_.recovery.check_rotation && options_.jump_floor_deg > 0)
      attempt.max_jump_deg = PlausibleJumpDeg(jump_sigma, frame.time_s);
  }
  if (options_.recovery.dead_reckoning_anchor && dead_reckoning) {
    attempt.dead_reckoning_jump_m = TranslationDistance(registered_pose, *dead_reckoning);
    attempt.dead_reckoning_jump_deg = RotationDistanceDeg(registered_pose, *dead_reckoning);
  }
  if (jump_sigma > 0 && solid_dead_reckoning) {
    attempt.solid_anchor_jump_m = TranslationDistance(registered_pose, *solid_dead_reckoning);
    attempt.solid_anchor_jump_deg = RotationDistanceDeg(registered_pose, *solid_dead_reckoning);
    attempt.solid_anchor_age_s = frame.time_s - state_.solid_anchor.time_s;
    attempt.solid_anchor_max_jump_m =
        PlausibleJumpMSince(jump_sigma, state_.solid_anchor.time_s, frame.time_s);
    if (options_.recovery.check_rotation && options_.jump_floor_deg > 0) {
      attempt.solid_anchor_max_jump_deg =
          PlausibleJumpDegSince(jump_sigma, state_.solid_anchor.time_s, frame.time_s);
    }
  }
  const auto within = [](double jump, double limit) {
    return limit == 0.0 || (jump >= 0.0 && jump <= limit);  // jump -1: no such anchor
  };
  const bool near_tracker =
      within(attempt.jump_m, attempt.max_jump_m) && within(attempt.jump_deg, attempt.max_jump_deg);
  const bool near_dead_reckoning = within(attempt.dead_reckoning_jump_m, attempt.max_jump_m) &&
                                   within(attempt.dead_reckoning_jump_deg, attempt.max_jump_deg);
  const bool near_solid_anchor =
      attempt.solid_anchor_jump_m >= 0 &&
      within(attempt.solid_anchor_jump_m, attempt.solid_anchor_max_jump_m) &&
      within(attempt.solid_anchor_jump_deg, attempt.solid_anchor_max_jump_deg);
  const bool plausible = near_tracker || near_dead_reckoning || near_solid_anchor;
  // For the message: the limit the tracker's pose missed (translation first).
  const bool plausible_m = within(attempt.jump_m, attempt.max_jump_m);
  attempt.accepted =
      registered && candidate.trace.confidence == Confidence::kTracked && better && plausible;
  char detail[200];
  if (registered && !plausible && !plausible_m) {
    std::snprintf(detail, sizeof(detail),
                  "refused: the registered pose is %.3f m from the tracker's, more than the %.3f m "
                  "the time since the last tracked frame allows",
                  attempt.jump_m, attempt.max_jump_m);
  } else if (registered && !plausible) {
    std::snprintf(detail, sizeof(detail),
                  "refused: the registered pose is turned %.2f deg from the tracker's, more than "
                  "the %.2f deg the time since the last tracked frame allows",
                  attempt.jump_deg, attempt.max_jump_deg);
  } else {
    std::snprintf(detail, sizeof(detail),
                  "refused: the registered pose is %s and fits %d pairs, the tracker's %d",
                  ConfidenceName(candidate.trace.confidence), e.inliers, attempt.tracker_inliers);
  }
  attempt.detail = !status.ok()       ? status.message()
                   : attempt.accepted ? summary.BriefReport()
                                      : detail;
  if (attempt.accepted) {
    result->map_from_body = candidate.map_from_body;
    result->fallback = Fallback::kNone;
    result->fallback_detail.clear();
    result->trace.final_matches = candidate.trace.final_matches;
    result->trace.pairs_after_refinement = static_cast<int>(candidate.trace.final_matches.size());
    result->trace.confidence = Confidence::kTracked;
    result->trace.evidence = candidate.trace.evidence;
  }
  // (TryWindowHypotheses returns at once when none is on.)
  if (!attempt.accepted && JointWindow() && frame.prior_map_from_body) {
    // (A registered pose turned far from every anchor is no window hypothesis: RecoveryOptions.)
    const double max_deg = state_.solid_anchor_earned
                               ? options_.recovery.window_registration_max_deg
                               : options_.recovery.window_registration_start_max_deg;
    double nearest_deg = attempt.jump_deg;
    for (const double deg : {attempt.dead_reckoning_jump_deg, attempt.solid_anchor_jump_deg}) {
      if (deg >= 0) nearest_deg = std::min(nearest_deg, deg);  // -1: no such anchor
    }
    const bool onto_registered = registered && options_.recovery.window_registration &&
                                 (max_deg <= 0 || nearest_deg <= max_deg);
    if (registered && options_.recovery.window_registration) {
      attempt.window_registration_turn_deg = nearest_deg;
      attempt.window_registration_limit_deg = max_deg;
    }
    TryWindowHypotheses(frame, onto_registered ? &registered_pose : nullptr, result);
  }
  attempt.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace lineloc::core
