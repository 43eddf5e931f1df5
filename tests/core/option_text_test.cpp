// Options from text: the one rule the config file, GUI scripts and GUI sessions share.
#include "lineloc/core/option_text.h"

#include "lineloc/core/config.h"

#include <gtest/gtest.h>

namespace lineloc::core {
namespace {

ConfigSection SectionNamed(LinelocConfig* config, const std::string& name) {
  for (const ConfigSection& s : config->Sections()) {
    if (s.name == name) return s;
  }
  ADD_FAILURE() << "no section " << name;
  return {};
}

TEST(OptionText, SetsEachTypeAndNamesTheExpectation) {
  LinelocConfig config;
  const ConfigSection matcher = SectionNamed(&config, "matcher");
  ASSERT_TRUE(SetOptionFromText(matcher, "max_angle_deg", "7.5").ok());
  EXPECT_DOUBLE_EQ(config.tracker.matcher.max_angle_deg, 7.5);
  ASSERT_TRUE(SetOptionFromText(matcher, "max_pairs", "12").ok());
  EXPECT_EQ(config.tracker.matcher.max_pairs, 12);
  Status s = SetOptionFromText(matcher, "max_pairs", "12.5");
  EXPECT_EQ(s.message(), "matcher.max_pairs must be an integer, not '12.5'");
  s = SetOptionFromText(matcher, "max_angle_deg", "inf");
  EXPECT_EQ(s.message(), "matcher.max_angle_deg must be a finite number, not 'inf'");
  EXPECT_DOUBLE_EQ(config.tracker.matcher.max_angle_deg, 7.5);  // untouched on error
  s = SetOptionFromText(matcher, "max_angel_deg", "3");
  EXPECT_EQ(s.message(), "no option matcher.max_angel_deg");
  const ConfigSection tracker = SectionNamed(&config, "tracker");
  ASSERT_TRUE(SetOptionFromText(tracker, "solver", "reference").ok());
  EXPECT_EQ(config.tracker.solver, SolverMode::kReference);
  s = SetOptionFromText(tracker, "solver", "quick");
  EXPECT_EQ(s.message(), "tracker.solver must be one of fast, reference, not 'quick'");
  ASSERT_TRUE(SetOptionFromText(tracker, "record_candidates", "off").ok());
  EXPECT_FALSE(config.tracker.record_candidates);
  ASSERT_TRUE(SetOptionFromText(tracker, "record_candidates", "True").ok());
  EXPECT_TRUE(config.tracker.record_candidates);
  s = SetOptionFromText(tracker, "record_candidates", "1");
  EXPECT_EQ(s.message(), "tracker.record_candidates must be true or false, not '1'");
}

}  // namespace
}  // namespace lineloc::core
