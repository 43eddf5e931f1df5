// RegisterFrame: coarse directional chamfer alignment, then the point-to-line refinement.
#include "lineloc/core/options.h"
#include "lineloc/core/registration/registration.h"

#include <chrono>
#include <cstdio>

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

Status RegisterFrame(const LineMap& map, const Camera& camera, const std::vector<Segment2d>& lines,
                     const RegistrationOptions& options, Rigid3d* cam_from_map,
                     RegistrationSummary* summary) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  if (!camera.IsValid(&error)) return Status::InvalidArgument("camera: " + error);
  RegistrationSummary local;
  RegistrationSummary& s = summary ? *summary : local;
  const auto start = std::chrono::steady_clock::now();
  if (options.chamfer.enabled) {
    const auto field_start = std::chrono::steady_clock::now();
    const LineDistanceField field(camera, lines, options.chamfer);
    const double field_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - field_start)
            .count();
    s.chamfer = AlignToLineField(map, camera, field, options.chamfer, cam_from_map);
    s.chamfer.field_ms = field_ms;
  }
  if (options.refinement.enabled) {
    RefineWithLineMatches(map, camera, lines, options.refinement, cam_from_map, &s);
  }
  s.total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return Status::Ok();
}

}  // namespace lineloc::core
