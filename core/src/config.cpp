#include "lineloc/core/config.h"

namespace lineloc::core {

std::vector<ConfigSection> LinelocConfig::Sections() {
  return {
      MakeSection("dataset", "Reading dataset folders.", &dataset),
      MakeSection("pnp", "Initial pose from labelled 2D-3D point pairs.", &pnp),
      MakeSection("visibility", "Which map lines the camera sees (frustum clipping).",
                  &tracker.visibility),
      MakeSection("matcher", "2D-3D line association gates.", &tracker.matcher),
      MakeSection("optimizer", "Pose solver (robust point-to-line residuals).", &tracker.optimizer),
      MakeSection("tracker", "Per-keyframe tracking: window, refinement, guard, solver mode.",
                  &tracker),
      MakeSection("vio", "The VIO prior's relative-motion noise, for the window's VIO factors.",
                  &tracker.vio),
      MakeSection("confidence", "Per-frame confidence (tracked / weak / lost) from evidence.",
                  &tracker.confidence),
      MakeSection("recovery",
                  "Automatic recovery after weak/lost frames (registration section: its basin).",
                  &tracker.recovery),
      MakeSection("detector", "2D line detection and post-processing.", &detector),
      MakeSection("extraction", "3D line extraction from point clouds (extract-lines).",
                  &extraction),
      MakeSection("registration", "Single-frame registration from a rough pose.", &registration),
  };
}

Status LinelocConfig::Load(const std::filesystem::path& path) {
  ConfigFile file;
  LINELOC_RETURN_IF_ERROR(file.Load(path));
  const LinelocConfig before = *this;  // a failed load leaves *this as it was
  LinelocConfig loaded = before;
  const std::vector<ConfigSection> sections = loaded.Sections();
  LINELOC_RETURN_IF_ERROR(file.CheckSections(sections));
  for (const ConfigSection& section : sections) LINELOC_RETURN_IF_ERROR(file.Apply(section));
  loaded.tracker.recovery.registration = loaded.registration;  // recovery registers with these
  if (loaded.Validate().ok()) {
    *this = loaded;
    return Status::Ok();
  }
  // A value out of range: replay the file's keys one at a time on the previous values; the key
  // after which the options stop being valid is the one named, with its line.
  LinelocConfig replay = before;
  const std::vector<ConfigSection> replay_sections = replay.Sections();
  for (const ConfigFile::KeyLine& key : file.Keys()) {
    for (const ConfigSection& section : replay_sections) {
      if (section.name == key.section) LINELOC_RETURN_IF_ERROR(file.ApplyKey(section, key.key));
    }
    replay.tracker.recovery.registration = replay.registration;
    const Status status = replay.Validate();
    if (!status.ok()) return Status::ParseError(path, key.line, status.message());
  }
  return loaded.Validate().WithContext(path.string() + ": ");
}

Status LinelocConfig::Validate() const {
  std::string error;
  if (!pnp.IsValid(&error)) return Status::InvalidArgument(error);
  if (!tracker.IsValid(&error)) return Status::InvalidArgument(error);
  if (!detector.IsValid(&error)) return Status::InvalidArgument(error);
  if (!extraction.IsValid(&error)) return Status::InvalidArgument("extraction: " + error);
  if (!registration.IsValid(&error)) return Status::InvalidArgument(error);
  return Status::Ok();
}

}  // namespace lineloc::core
