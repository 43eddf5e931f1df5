#pragma once

#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/extraction/line_extraction.h"
#include "lineloc/core/options.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/registration/registration.h"
#include "lineloc/core/tracking/tracker.h"

#include <filesystem>
#include <vector>

namespace lineloc::core {

// Every option of every component, with its default; one YAML file serialises all of it
// (`lineloc config --dump`). Components add their Options struct here and a line to Sections().
struct LinelocConfig {
  DatasetLoadOptions dataset;
  PnpOptions pnp;
  // Sections visibility, matcher, optimizer (nested in the tracker's options) and tracker.
  TrackerOptions tracker;
  LineDetectorOptions detector;
  LineExtractionOptions extraction;
  RegistrationOptions registration;

  std::vector<ConfigSection> Sections();
  // Loads `path` over the defaults; unknown sections/keys and bad values are errors.
  Status Load(const std::filesystem::path& path);
  // Each component's IsValid; the first failure is returned.
  Status Validate() const;
};

}  // namespace lineloc::core
