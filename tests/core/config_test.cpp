// Enum options in the config file: read and written by name, a bad name is an error naming the
// file, the line and the allowed names.
#include "lineloc/core/config.h"

#include "test_support.h"
#include <gtest/gtest.h>

namespace lineloc::core {
namespace {

using lineloc::testing::TempDir;
using lineloc::testing::WriteFile;

TEST(ConfigEnums, NameTablesRoundTrip) {
  for (const auto& row : kSolverModeNames) {
    SolverMode mode = row.value == SolverMode::kFast ? SolverMode::kReference : SolverMode::kFast;
    ASSERT_TRUE(ParseSolverMode(SolverModeName(row.value), &mode));
    EXPECT_EQ(mode, row.value);
  }
  UndistortionMode mode = UndistortionMode::kNone;
  EXPECT_FALSE(ParseUndistortionMode("Image", &mode).ok());
  EXPECT_EQ(mode, UndistortionMode::kNone);
  EXPECT_TRUE(ParseUndistortionMode("image", &mode).ok());
  EXPECT_EQ(mode, UndistortionMode::kImage);
  EXPECT_EQ(AllowedNames(kUndistortionModeNames), "endpoints | image | none");
}

TEST(ConfigEnums, ReadByNameAndDumpedByName) {
  const auto dir = TempDir("config_enums");
  LinelocConfig config;
  ASSERT_TRUE(config
                  .Load(WriteFile(dir, "set.yaml",
                                  "tracker:\n  solver: reference\ndetector:\n  detector: lsd\n"
                                  "  undistortion: none\n"))
                  .ok());
  EXPECT_EQ(config.tracker.solver, SolverMode::kReference);
  EXPECT_EQ(config.detector.detector, DetectorKind::kLsd);
  EXPECT_EQ(config.detector.undistortion, UndistortionMode::kNone);
  const std::string dump = DumpSections(config.Sections());
  EXPECT_NE(dump.find("  solver: reference  # "), std::string::npos) << dump;
  EXPECT_NE(dump.find("  detector: lsd  # "), std::string::npos) << dump;
  EXPECT_NE(dump.find("  undistortion: none  # "), std::string::npos) << dump;
  LinelocConfig reloaded;
  ASSERT_TRUE(reloaded.Load(WriteFile(dir, "dump.yaml", dump)).ok());
  EXPECT_EQ(reloaded.tracker.solver, SolverMode::kReference);
  EXPECT_EQ(reloaded.detector.detector, DetectorKind::kLsd);
}

TEST(ConfigEnums, BadNameNamesFileLineAndAllowedNames) {
  const auto dir = TempDir("config_enums_bad");
  LinelocConfig config;
  Status s = config.Load(WriteFile(dir, "bad.yaml",
                                   "detector:\n  min_length_px: 3\n"
                                   "  undistortion: sometimes\n"));
  EXPECT_NE(s.message().find("bad.yaml:3: detector.undistortion must be one of endpoints, image, "
                             "none, not 'sometimes'"),
            std::string::npos)
      << s.message();
  s = config.Load(WriteFile(dir, "map.yaml", "tracker:\n  solver: [fast]\n"));
  EXPECT_NE(s.message().find("map.yaml:2: tracker.solver must be one of fast, reference"),
            std::string::npos)
      << s.message();
  s = config.Load(WriteFile(dir, "case.yaml", "detector:\n  detector: FLD\n"));
  EXPECT_NE(s.message().find("not 'FLD'"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace lineloc::core
