#include "lineloc/app/png_output.h"

#include "lineloc/core/io.h"

#include <string>

namespace lineloc::app {

core::Status WritePngAtomic(const std::filesystem::path& path, const render::Image& image) {
  std::string bytes, error;
  if (!render::EncodePng(image, &bytes, &error)) {
    return core::Status::Internal(path.string() + ": " + error);
  }
  return core::WriteFileAtomic(path, bytes);
}

}  // namespace lineloc::app
