#pragma once

// Where the commands find assets/ (the bundled sample): $LINELOC_ASSETS, else the source tree's
// assets/ (LINELOC_ASSETS_DIR, set for assets_dir.cpp alone by app/CMakeLists.txt: a define on
// every command file would put the source tree's path into each one's compile line, and a second
// checkout would then miss the compiler cache for all of them).

#include <filesystem>

namespace lineloc::app {

std::filesystem::path AssetsDir();

}  // namespace lineloc::app
