// RegisterFrame: coarse directional chamfer alignment, then the point-to-line refinement.
#include <chrono>

#include "lineloc/core/options.h"
#include "lineloc/core/registration.h"

namespace lineloc::core {

void RegistrationOptions::VisitFields(FieldVisitor* v) { chamfer.VisitFields(v); }

bool RegistrationOptions::IsValid(std::string* error) const { return chamfer.IsValid(error); }

std::string RegistrationSummary::BriefReport() const { return chamfer.BriefReport(); }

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
    const double field_ms = std::chrono::duration<double, std::milli>(
                                std::chrono::steady_clock::now() - field_start)
                                .count();
    s.chamfer = AlignToLineField(map, camera, field, options.chamfer, cam_from_map);
    s.chamfer.field_ms = field_ms;
  }
  s.total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return Status::Ok();
}

}  // namespace lineloc::core
