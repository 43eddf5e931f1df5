#pragma once

#include "lineloc/core/status.h"
#include "lineloc/render/image.h"

#include <filesystem>

namespace lineloc::app {

// An image as a PNG file, encoded in memory and written with core::WriteFileAtomic (temp file,
// then rename): a kill or a full disk never leaves a truncated PNG over the old one.
core::Status WritePngAtomic(const std::filesystem::path& path, const render::Image& image);

}  // namespace lineloc::app
