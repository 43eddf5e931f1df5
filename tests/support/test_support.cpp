#include "test_support.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

namespace lineloc::testing {
namespace {

// The folders TempDir made, removed when the test process ends: the suite left ~190 folders
// (~190 MB of simulated sequences, images, maps) in /tmp per run (7.7 GB after a day's runs).
// Kept when a test of the process failed (a golden test writes its diff there) or with
// LINELOC_KEEP_TEST_DIRS=1.
class TempDirRegistry {
 public:
  ~TempDirRegistry() {
    const char* keep = std::getenv("LINELOC_KEEP_TEST_DIRS");
    if ((keep && *keep && std::string(keep) != "0") || getpid() != owner_ ||
        ::testing::UnitTest::GetInstance()->Failed()) {
      return;
    }
    std::error_code ec;
    for (const std::filesystem::path& dir : dirs_) std::filesystem::remove_all(dir, ec);
  }
  void Add(const std::filesystem::path& dir) {
    const std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(dir);
  }

 private:
  const pid_t owner_ = getpid();  // a forked child that exits must not remove them
  std::mutex mutex_;
  std::vector<std::filesystem::path> dirs_;
};

TempDirRegistry& Registry() {
  static TempDirRegistry registry;
  return registry;
}

}  // namespace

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
  Registry().Add(dir);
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
