#include "test_support.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace lineloc::testing {

std::filesystem::path DataDir() {
  std::error_code ec;
  for (const char* var : {"LINELOC_DATA", "LINELOC_DATA_DEFAULT"}) {
    const char* value = std::getenv(var);
    if (value && *value && std::filesystem::is_directory(value, ec)) return value;
  }
#ifdef LINELOC_DATA_DEFAULT_DIR
  if (std::filesystem::is_directory(LINELOC_DATA_DEFAULT_DIR, ec)) return LINELOC_DATA_DEFAULT_DIR;
#endif
  return {};
}

std::filesystem::path TempDir(const std::string& name) {
  // The process id keeps concurrent runs (ctest -j, several checkouts) out of each other's way.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("lineloc_test_" + name + "_" + std::to_string(getpid()));
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path WriteFile(const std::filesystem::path& dir, const std::string& name,
                                const std::string& content) {
  const std::filesystem::path path = dir / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

}  // namespace lineloc::testing
