#include "assets_dir.h"

#include <cstdlib>

namespace lineloc::app {

std::filesystem::path AssetsDir() {
  const char* env = std::getenv("LINELOC_ASSETS");
  return env && *env ? std::filesystem::path(env) : std::filesystem::path(LINELOC_ASSETS_DIR);
}

}  // namespace lineloc::app
