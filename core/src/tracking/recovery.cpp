// Automatic recovery after weak / lost frames (docs/tracking.md, "Recovery").
#include "lineloc/core/options.h"
#include "lineloc/core/tracking/tracker.h"

#include <chrono>

namespace lineloc::core {

bool RecoveryOptions::IsValid(std::string* error) const {
  if (after_weak_frames >= 1 && min_interval_frames >= 1) return registration.IsValid(error);
  if (error) *error = "recovery: after_weak_frames and min_interval_frames must be >= 1";
  return false;
}

void RecoveryOptions::VisitFields(FieldVisitor* v) {
  v->Field("enabled", &enabled,
           "fast mode: register the frame (wide basin) after weak/lost frames, verify, resume");
  v->Field("after_weak_frames", &after_weak_frames,
           "attempt once this many frames in a row are not tracked");
  v->Field("min_interval_frames", &min_interval_frames,
           "at most one attempt per this many frames (registration costs ~0.3 s)");
}

// Registers the frame from the tracker's pose, then verifies: the registered pose's own evidence
// (matched with the normal gates at that pose) must say tracked and have more fitting pairs than
// the tracker's result. A false registration (e.g. 70 degrees off) fits few of the expected pairs.
void Tracker::Recover(const FrameInput& frame, FrameResult* result) const {
  RecoveryAttempt& attempt = result->trace.recovery;
  attempt.attempted = true;
  const auto start = std::chrono::steady_clock::now();
  Rigid3d cam_from_map = CamFromMap(result->map_from_body);
  RegistrationSummary summary;
  const Status status = RegisterFrame(map_, camera_, frame.lines, options_.recovery.registration,
                                      &cam_from_map, &summary);
  FrameResult candidate;
  candidate.map_from_body = (body_from_cam_ * cam_from_map).Inverse();
  if (status.ok() && candidate.map_from_body.translation.allFinite()) {
    VisibilityOptions visibility = options_.visibility;
    ComputeVisibleLines(map_, camera_, cam_from_map, visibility, &candidate.trace.visible_lines);
    candidate.trace.visibility = CountVisibility(candidate.trace.visible_lines);
    Match(frame, candidate.trace.visible_lines, candidate.map_from_body, options_.matcher,
          &candidate.trace.final_matches, &candidate.trace.final_candidates);
    Evaluate(frame, &candidate);
  }
  attempt.registered_map_from_body = candidate.map_from_body;
  attempt.evidence = candidate.trace.evidence;
  attempt.accepted = status.ok() && candidate.trace.confidence == Confidence::kTracked &&
                     candidate.trace.evidence.inliers > result->trace.evidence.inliers;
  attempt.detail = !status.ok()       ? status.message()
                   : attempt.accepted ? summary.BriefReport()
                                      : "refused: the registered pose's evidence is " +
                                            std::string(ConfidenceName(candidate.trace.confidence));
  if (attempt.accepted) {
    result->map_from_body = candidate.map_from_body;
    result->fallback = Fallback::kNone;
    result->fallback_detail.clear();
    result->trace.final_matches = candidate.trace.final_matches;
    result->trace.pairs_after_refinement = static_cast<int>(candidate.trace.final_matches.size());
    result->trace.confidence = Confidence::kTracked;
    result->trace.evidence = candidate.trace.evidence;
  }
  attempt.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace lineloc::core
