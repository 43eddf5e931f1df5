#pragma once

#include <filesystem>
#include <string>

namespace lineloc::testing {

// The real data folder: $LINELOC_DATA, else the configured default (../shared/data). Empty path
// when neither exists; tests then GTEST_SKIP() with RequireData().
std::filesystem::path DataDir();

// A fresh, empty folder for one test's files (under the temp dir, unique to this process),
// removed when the process ends unless one of its tests failed or LINELOC_KEEP_TEST_DIRS=1.
std::filesystem::path TempDir(const std::string& name);

// Writes `content` to `dir/name` and returns the path.
std::filesystem::path WriteFile(const std::filesystem::path& dir, const std::string& name,
                                const std::string& content);

}  // namespace lineloc::testing

// Skips the current test, with the reason, when the real data folder is missing.
#define LINELOC_REQUIRE_DATA()                                                           \
  do {                                                                                   \
    if (::lineloc::testing::DataDir().empty()) {                                         \
      GTEST_SKIP() << "real data not found: set LINELOC_DATA to the shared data folder"; \
    }                                                                                    \
  } while (false)
