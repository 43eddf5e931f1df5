// The labelling history: undo / redo, and the journal that survives kill -9.
#include "lineloc/core/io.h"
#include "lineloc/core/pnp/label_history.h"

#include "test_support.h"
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>

namespace lineloc::core {
namespace {

PointPairSet WithPoints(int n) {
  PointPairSet set;
  set.map_name = "toy";
  for (int i = 0; i < n; ++i) set.pairs.push_back({{double(i), 0, 1}, {10.0 * i, 5}, i});
  return set;
}

TEST(LabelHistory, UndoRedoWalkTheWholeHistoryAndAnEditDropsTheRedoSteps) {
  LabelHistory history;
  ASSERT_TRUE(history.Open(WithPoints(0)).ok());
  for (int n = 1; n <= 3; ++n) ASSERT_TRUE(history.Edit(WithPoints(n), "add").ok());
  EXPECT_EQ(history.current().pairs.size(), 3u);
  ASSERT_TRUE(history.Undo().ok());
  ASSERT_TRUE(history.Undo().ok());
  EXPECT_EQ(history.current().pairs.size(), 1u);
  ASSERT_TRUE(history.Redo().ok());
  EXPECT_EQ(history.current().pairs.size(), 2u);
  ASSERT_TRUE(history.Edit(WithPoints(5), "add five").ok());
  EXPECT_FALSE(history.CanRedo());
  EXPECT_EQ(history.UndoWhat(), "add five");
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(history.Undo().ok());
  EXPECT_TRUE(history.current().pairs.empty());
  EXPECT_FALSE(history.CanUndo());
}

// Was: opening a labelling session (the GUI does at every start, labelling on or off) wrote an
// empty-history journal into the working directory.
TEST(LabelHistory, OpeningWritesNothingUntilTheFirstEdit) {
  const auto dir = lineloc::testing::TempDir("label_history_lazy");
  const auto journal = dir / "pairs.json.journal";
  LabelHistory history(journal);
  ASSERT_TRUE(history.Open(WithPoints(1)).ok());
  ASSERT_TRUE(history.Undo().ok());
  EXPECT_FALSE(std::filesystem::exists(journal));
  ASSERT_TRUE(history.Edit(WithPoints(2), "add").ok());
  ASSERT_TRUE(std::filesystem::exists(journal));
  LabelHistory reopened(journal);
  int replayed = 0;
  ASSERT_TRUE(reopened.Open(PointPairSet(), &replayed).ok());
  EXPECT_EQ(replayed, 1);
  EXPECT_EQ(reopened.current().pairs.size(), 2u);
  ASSERT_TRUE(reopened.Undo().ok());
  EXPECT_EQ(reopened.current().pairs.size(), 1u) << "the base is the state Open started from";
}

TEST(LabelHistory, AKilledSessionIsReplayedFromTheJournal) {
  const auto dir = lineloc::testing::TempDir("label_history_kill");
  const auto journal = dir / "pairs.json.journal";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child labels 4 pairs, undoes one, and is killed without any clean-up.
    LabelHistory history(journal);
    if (!history.Open(WithPoints(0)).ok()) _exit(3);
    for (int n = 1; n <= 4; ++n) {
      if (!history.Edit(WithPoints(n), "add").ok()) _exit(3);
    }
    if (!history.Undo().ok()) _exit(3);
    raise(SIGKILL);
    _exit(4);
  }
  int wstatus = 0;
  ASSERT_EQ(waitpid(child, &wstatus, 0), child);
  ASSERT_TRUE(WIFSIGNALED(wstatus) && WTERMSIG(wstatus) == SIGKILL) << wstatus;
  LabelHistory reopened(journal);
  int replayed = 0;
  ASSERT_TRUE(reopened.Open(PointPairSet(), &replayed).ok());
  EXPECT_EQ(replayed, 5);
  EXPECT_EQ(reopened.current().pairs.size(), 3u);
  ASSERT_TRUE(reopened.Redo().ok());  // the undone step is still there
  EXPECT_EQ(reopened.current().pairs.size(), 4u);
  EXPECT_EQ(reopened.current().pairs[3].pixel, Eigen::Vector2d(30, 5));
  // (The redo above is journal line 7.) A record torn by a kill mid-write is ignored; a corrupt
  // one before the end is an error.
  {
    std::ofstream out(journal, std::ios::app);
    out << R"({"op": "edit", "what": "add", "state": {"form)";
  }
  LabelHistory torn(journal);
  ASSERT_TRUE(torn.Open(PointPairSet(), &replayed).ok());
  EXPECT_EQ(torn.current().pairs.size(), 4u);
  {
    std::ofstream out(journal, std::ios::app);
    out << "\n"
        << R"({"op": "undo"})"
        << "\n";
  }
  LabelHistory corrupt(journal);
  const Status s = corrupt.Open(PointPairSet(), &replayed);
  EXPECT_NE(s.message().find("pairs.json.journal:8: expected a JSON journal record"),
            std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace lineloc::core
