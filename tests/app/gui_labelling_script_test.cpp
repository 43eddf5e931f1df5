// Labelling driven by `lineloc gui --script` on the bundled sample, headless (issue 13): picks,
// Esc, undo / redo only with Ctrl, delete, the refused pairs file left byte-identical, and no
// journal written before the first pair.
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/io.h"
#include "lineloc/core/pnp/pnp.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace lineloc::app::gui {
namespace {

lineloc::testing::CommandRun RunScript(const std::filesystem::path& dir, const std::string& script,
                                       const std::string& extra) {
  const auto path = lineloc::testing::WriteFile(dir, "script.txt", script);
  return lineloc::testing::RunLineloc("gui --backend osmesa --script " + path.string() + " " +
                                      extra);
}

std::string Bytes(const std::filesystem::path& path) {
  std::string text;
  EXPECT_TRUE(core::ReadFileToString(path, &text).ok()) << path;
  return text;
}

// One pick and one pixel: a pair. Then the edit keys, each checked.
constexpr const char* kEditScript =
    "# the pointer comes from line 6 to line 25: hovering highlights it, the click picks it\n"
    "click mapview 6\n"
    "click mapview 25\n"
    "assert label.pending == 1\n"
    "assert label.hover_map_id == 25\n"
    "assert selected_map_id == 25\n"
    "key escape\n"
    "assert label.pending == 0\n"
    "click image 300 200\n"
    "assert label.pairs == 0\n"
    "click mapview 25\n"
    "click image 300 200\n"
    "assert label.pairs == 1\n"
    "click mapview 6\n"
    "click image 420 260\n"
    "assert label.pairs == 2\n"
    "# plain Z / Y are no undo / redo (was: they were)\n"
    "key z\n"
    "assert label.pairs == 2\n"
    "key ctrl+z\n"
    "assert label.pairs == 1\n"
    "key y\n"
    "assert label.pairs == 1\n"
    "key ctrl+y\n"
    "assert label.pairs == 2\n"
    "key ctrl+z\n"
    "key ctrl+shift+z\n"
    "assert label.pairs == 2\n"
    "key 1\n"
    "assert label.selected == 0\n"
    "key delete\n"
    "assert label.pairs == 1\n"
    "key ctrl+z\n"
    "assert label.pairs == 2\n"
    "assert label.can_redo == 1\n";

TEST(GuiLabellingScript, EscUndoRedoAndDeleteByKeys) {
  const auto dir = lineloc::testing::TempDir("gui_label_script_edit");
  const auto pairs = dir / "pairs.json";
  const auto run = RunScript(dir, kEditScript, "--label --pairs " + pairs.string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  core::PointPairSet saved;
  ASSERT_TRUE(core::ReadPointPairs(pairs, &saved).ok());
  EXPECT_EQ(saved.pairs.size(), 2u);
}

// A pairs file from another map is refused: it stays byte-identical, labelling goes to the
// per-map file `<name>.<map-hash>.json` beside it.
TEST(GuiLabellingScript, ARefusedPairsFileIsByteIdenticalAfterwards) {
  const auto dir = lineloc::testing::TempDir("gui_label_script_refused");
  const std::string other =
      R"({"format": "lineloc-pairs-1", "map": "V2_room/line_3d.txt", "map_fingerprint": )"
      R"("0123456789abcdef", "frame_time_s": 1.5, "pairs": [{"map_point": [1, 2, 3], )"
      R"("pixel": [100.25, 200.5], "map_line_id": 4}]})"
      "\n";
  const auto pairs = lineloc::testing::WriteFile(dir, "pairs.json", other);
  const auto run = RunScript(dir,
                             "assert label.file != " + pairs.string() +
                                 "\n"
                                 "assert label.file contains .json\n"
                                 "assert label.pairs == 0\n"
                                 "click mapview 25\n"
                                 "click image 300 200\n"
                                 "assert label.pairs == 1\n"
                                 "key ctrl+z\n"
                                 "key ctrl+y\n",
                             "--label --pairs " + pairs.string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(Bytes(pairs), other) << "the refused pairs file changed";
  int per_map = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("pairs.", 0) == 0 && name != "pairs.json" && entry.path().extension() == ".json")
      ++per_map;
  }
  EXPECT_EQ(per_map, 1) << "labelling goes to one per-map file beside it";
}

// `--cloud`: pick mode "cloud point" (key C) takes the cloud point under the cursor in the map
// view (script target `cloudpoint I`); the pair is saved with "source": "cloud". A cloud file
// that cannot be read is an input error (exit 2, naming the file).
TEST(GuiLabellingScript, PicksACloudPointFromTheCloudFlag) {
  const auto dir = lineloc::testing::TempDir("gui_label_script_cloud");
  core::PointCloud cloud;  // the bundled room spans (0, 0, 0)-(5, 4.1, 2.6): its middle first
  cloud.points = {{2.5f, 2.05f, 1.3f}, {1.0f, 1.0f, 0.0f}, {4.0f, 3.0f, 2.6f}};
  ASSERT_TRUE(core::WritePointCloud(dir / "cloud.ply", cloud).ok());
  const auto pairs = dir / "pairs.json";
  const auto run =
      RunScript(dir,
                "assert label.pick_mode == line end\n"
                "key c\n"
                "assert label.pick_mode contains cloud\n"
                "# the pointer comes from point 1 to point 0: hovering highlights it\n"
                "click cloudpoint 1\n"
                "assert label.pending_cloud_index == 1\n"
                "click cloudpoint 0\n"
                "assert label.hover_cloud_index == 0\n"
                "assert label.hover contains cloud point 0\n"
                "assert label.pending_cloud_index == 0\n"
                "click image 300 200\n"
                "assert label.pairs == 1\n"
                "assert label.cloud_pairs == 1\n",
                "--label --cloud " + (dir / "cloud.ply").string() + " --pairs " + pairs.string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  core::PointPairSet saved;
  ASSERT_TRUE(core::ReadPointPairs(pairs, &saved).ok());
  ASSERT_EQ(saved.pairs.size(), 1u);
  EXPECT_EQ(saved.pairs[0].source, core::PairSource::kCloud);
  EXPECT_LT((saved.pairs[0].point_in_map - Eigen::Vector3d(2.5, 2.05, 1.3)).norm(), 1e-6);
  const auto missing = RunScript(dir, "frames 2\n", "--cloud " + (dir / "none.ply").string());
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("none.ply"), std::string::npos) << missing.output;
}

// Was: every GUI start wrote an empty `lineloc_pairs.json.journal`, labelling on or off.
TEST(GuiLabellingScript, NoJournalBeforeTheFirstPair) {
  const auto dir = lineloc::testing::TempDir("gui_label_script_journal");
  const auto pairs = dir / "lineloc_pairs.json";
  auto run = RunScript(dir, "frames 3\n", "--pairs " + pairs.string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  run = RunScript(dir, "frames 3\nkey ctrl+z\n", "--label --pairs " + pairs.string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "lineloc_pairs.json.journal"));
  EXPECT_FALSE(std::filesystem::exists(pairs));
}

}  // namespace
}  // namespace lineloc::app::gui
