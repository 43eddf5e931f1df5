#pragma once

#include "lineloc/core/registration/registration.h"

#include "map_samples.h"

namespace lineloc::core::internal {

// Rotates cam_from_map about the camera centre by the best rotation of the search grid of
// `options` (the start itself when nothing scores higher); fills the search_* summary fields.
void SearchRotation(const LineMap& map, const Camera& camera, const LineDistanceField& field,
                    const ChamferAlignmentOptions& options, Rigid3d* cam_from_map,
                    ChamferAlignmentSummary* summary);

}  // namespace lineloc::core::internal
