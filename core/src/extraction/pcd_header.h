#pragma once

#include "lineloc/core/status.h"

#include <filesystem>

namespace lineloc::core::internal {

// Checks a .pcd header (keywords in order up to DATA, consistent FIELDS/SIZE/TYPE/COUNT, x y z
// present, WIDTH * HEIGHT = POINTS, DATA ascii|binary|binary_compressed, and for binary data a
// file long enough for POINTS points). Errors name the file, the line and what was expected.
Status CheckPcdHeader(const std::filesystem::path& path);

}  // namespace lineloc::core::internal
