#pragma once

#include "lineloc/core/extraction/point_cloud.h"

#include <filesystem>

namespace lineloc::core::internal {

// x y z of the PLY vertex element (ascii or binary, any scalar type); see ReadPointCloud.
Status ReadPly(const std::filesystem::path& path, PointCloud* cloud);

}  // namespace lineloc::core::internal
