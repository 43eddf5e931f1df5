#pragma once

// Where the commands find assets/ (the bundled sample): $LINELOC_ASSETS, else the source tree's
// assets/ (LINELOC_ASSETS_DIR, set for the lineloc executable by app/CMakeLists.txt).

#include <cstdlib>
#include <filesystem>

namespace lineloc::app {

inline std::filesystem::path AssetsDir() {
  const char* env = std::getenv("LINELOC_ASSETS");
  return env && *env ? std::filesystem::path(env) : std::filesystem::path(LINELOC_ASSETS_DIR);
}

}  // namespace lineloc::app
