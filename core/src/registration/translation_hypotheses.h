#pragma once

// Translation hypotheses after the rotation search (docs/detection.md, "Registration").

#include "lineloc/core/registration/registration.h"

namespace lineloc::core::internal {

// The rotation search absorbs a start translation error into a compensating rotation, and the
// chamfer alignment then often stays in that rotation-translation valley (a local minimum). This
// tries a grid of camera shifts around cam_from_map, each with the rotation that cancels its
// first-order image motion, aligns each on sparse samples with the truncation schedule, and
// moves cam_from_map to the hypothesis with the lowest truncated cost (the unshifted one
// competes too). Fills the hypothesis_* summary fields.
void SelectTranslationHypothesis(const LineMap& map, const Camera& camera,
                                 const LineDistanceField& field,
                                 const ChamferAlignmentOptions& options, Rigid3d* cam_from_map,
                                 ChamferAlignmentSummary* summary);

}  // namespace lineloc::core::internal
