// RegisterFrame: coarse directional chamfer alignment, then the point-to-line refinement.
#include "lineloc/core/options.h"
#include "lineloc/core/registration/registration.h"

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace lineloc::core {

void RegistrationOptions::VisitFields(FieldVisitor* v) {
  chamfer.VisitFields(v);
  refinement.VisitFields(v);
}

bool RegistrationOptions::IsValid(std::string* error) const {
  return chamfer.IsValid(error) && refinement.IsValid(error);
}

std::string RegistrationSummary::BriefReport() const {
  std::string text = chamfer.BriefReport() + "; refinement:";
  for (const LineRefinementRound& r : refinement) {
    char round[64];
    std::snprintf(round, sizeof(round), " [d0 %.1f px: %d pairs%s]", r.max_distance_px, r.pairs,
                  r.solved ? "" : ", not solved");
    text += round;
  }
  return text;
}

namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

Status CheckInputs(const Camera& camera, const RegistrationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  if (!camera.IsValid(&error)) return Status::InvalidArgument("camera: " + error);
  return Status::Ok();
}

// The chamfer alignment on `field` (when on and given), then the refinement on `lines`; the
// summary's times from `start` (field_ms: the field's, 0 when it was built elsewhere).
Status Register(const LineMap& map, const Camera& camera, const std::vector<Segment2d>& lines,
                const LineDistanceField* field, double field_ms, Clock::time_point start,
                const RegistrationOptions& options, Rigid3d* cam_from_map,
                RegistrationSummary* summary) {
  RegistrationSummary local;
  RegistrationSummary& s = summary ? *summary : local;
  if (options.chamfer.enabled && field) {
    s.chamfer = AlignToLineField(map, camera, *field, options.chamfer, cam_from_map);
    s.chamfer.field_ms = field_ms;
  }
  if (options.refinement.enabled) {
    RefineWithLineMatches(map, camera, lines, options.refinement, cam_from_map, &s);
  }
  s.total_ms = MsSince(start);
  return Status::Ok();
}

}  // namespace

Status RegisterFrame(const LineMap& map, const Camera& camera, const std::vector<Segment2d>& lines,
                     const RegistrationOptions& options, Rigid3d* cam_from_map,
                     RegistrationSummary* summary) {
  LINELOC_RETURN_IF_ERROR(CheckInputs(camera, options));
  const Clock::time_point start = Clock::now();
  std::optional<LineDistanceField> field;
  if (options.chamfer.enabled) field.emplace(camera, lines, options.chamfer);
  return Register(map, camera, lines, field ? &*field : nullptr, MsSince(start), start, options,
                  cam_from_map, summary);
}

Status RegisterFrame(const LineMap& map, const Camera& camera, const LineDistanceField& field,
                     const RegistrationOptions& options, Rigid3d* cam_from_map,
                     RegistrationSummary* summary) {
  LINELOC_RETURN_IF_ERROR(CheckInputs(camera, options));
  return Register(map, camera, field.lines(), &field, 0.0, Clock::now(), options, cam_from_map,
                  summary);
}

}  // namespace lineloc::core
