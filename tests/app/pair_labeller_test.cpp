// The labelling model: nothing lost (another map's pairs untouched, the per-map file, the
// journal), edits, undo / redo, duplicates, cancel, snapping.
#include "lineloc/app/gui/pair_labeller.h"

#include "lineloc/core/io.h"

#include "test_support.h"
#include <gtest/gtest.h>

namespace lineloc::app::gui {
namespace {

core::Camera ToyCamera() {
  core::Camera camera;
  camera.width = 640;
  camera.height = 480;
  camera.fx = camera.fy = 500;
  camera.cx = 320;
  camera.cy = 240;
  return camera;
}

core::LineMap ToyMap(double shift) {
  core::LineMap map;
  map.segments.push_back({{0, 0, 4}, {1 + shift, 0, 4}});
  map.segments.push_back({{0, 0, 4}, {0, 1, 4}});
  map.segments.push_back({{0, 1, 4}, {0, 1, 5}});
  return map;
}

std::string Bytes(const std::filesystem::path& path) {
  std::string text;
  EXPECT_TRUE(core::ReadFileToString(path, &text).ok()) << path;
  return text;
}

TEST(PairLabeller, PairsOfAnotherMapStayByteIdenticalAndLabellingGoesToThePerMapFile) {
  const auto dir = lineloc::testing::TempDir("labeller_other_map");
  const core::LineMap map_a = ToyMap(0.0), map_b = ToyMap(0.5);
  const core::Camera camera = ToyCamera();
  const auto pairs_path = dir / "pairs.json";
  {
    PairLabeller a(map_a, camera, pairs_path, dir / "V1_room/line_3d.txt");
    std::string note;
    ASSERT_TRUE(a.Load(&note).ok());
    a.PickMap(MapPickMode::kEndpoint, 0, {0.9, 0, 4});
    ASSERT_TRUE(a.PlacePixel({400.5, 240.25}, 1.0).ok());
  }
  const std::string before = Bytes(pairs_path);
  PairLabeller b(map_b, camera, pairs_path, dir / "V2_room/line_3d.txt");
  std::string note;
  ASSERT_TRUE(b.Load(&note).ok());
  EXPECT_NE(note.find("kept untouched"), std::string::npos) << note;
  EXPECT_NE(note.find("V2_room/line_3d.txt"), std::string::npos) << note;
  EXPECT_NE(note.find(core::MapFingerprint(map_b)), std::string::npos) << note;
  EXPECT_EQ(b.autosave_path(), dir / ("pairs." + core::MapFingerprint(map_b) + ".json"));
  EXPECT_EQ(b.pairs().size(), 0);
  b.PickMap(MapPickMode::kEndpoint, 1, {0, 0.9, 4});
  ASSERT_TRUE(b.PlacePixel({320, 300}, 1.0).ok());
  EXPECT_EQ(Bytes(pairs_path), before) << "the refused pairs file must not change";
  // Reopened: each map finds its own pairs.
  PairLabeller b2(map_b, camera, pairs_path, dir / "V2_room/line_3d.txt");
  ASSERT_TRUE(b2.Load(&note).ok());
  EXPECT_EQ(b2.pairs().size(), 1);
  EXPECT_EQ(Bytes(pairs_path), before);
  PairLabeller a2(map_a, camera, pairs_path, dir / "V1_room/line_3d.txt");
  ASSERT_TRUE(a2.Load(&note).ok());
  ASSERT_EQ(a2.pairs().size(), 1);
  EXPECT_NEAR(a2.pairs().pairs[0].pixel.x(), 400.5, 1e-9);  // sub-pixel kept
}

TEST(PairLabeller, EditsUndoRedoDuplicatesAndCancelAreSavedAndRecovered) {
  const auto dir = lineloc::testing::TempDir("labeller_edits");
  const core::LineMap map = ToyMap(0.0);
  const core::Camera camera = ToyCamera();
  PairLabeller labeller(map, camera, dir / "pairs.json", dir / "map.txt");
  std::string note;
  ASSERT_TRUE(labeller.Load(&note).ok());
  labeller.PickMap(MapPickMode::kEndpoint, 0, {0.9, 0, 4});
  EXPECT_EQ(labeller.pending()->point_in_map, Eigen::Vector3d(1, 0, 4));
  EXPECT_TRUE(labeller.CancelPending());
  EXPECT_FALSE(labeller.pending());
  EXPECT_FALSE(labeller.PlacePixel({100, 100}, 0).ok()) << "no pending pick after cancel";
  labeller.PickMap(MapPickMode::kEndpoint, 0, {0.9, 0, 4});
  ASSERT_TRUE(labeller.PlacePixel({445, 240}, 0).ok());
  labeller.PickMap(MapPickMode::kEndpoint, 0, {0.9, 0, 4});  // the same map point again
  const core::Status duplicate = labeller.PlacePixel({300, 200}, 0);
  EXPECT_NE(duplicate.message().find("duplicate: pair 1"), std::string::npos)
      << duplicate.message();
  labeller.PickMap(MapPickMode::kAlongLine, 1, {0, 0.5, 4});
  ASSERT_TRUE(labeller.PlacePixel({320, 302.5}, 0).ok());
  // A line pair from two clicks.
  labeller.PickMap(MapPickMode::kLine, 2, {0, 1, 4.5});
  ASSERT_TRUE(labeller.PlacePixel({320, 340}, 0).ok());
  ASSERT_TRUE(labeller.PlacePixel({320, 330}, 0).ok());
  ASSERT_EQ(labeller.pairs().size(), 3);
  ASSERT_EQ(labeller.pairs().line_pairs.size(), 1u);
  // Move pair 2, delete pair 1, undo both, redo one.
  labeller.Select(1);
  ASSERT_TRUE(labeller.StartMoveSelected().ok());
  ASSERT_TRUE(labeller.PlacePixel({321, 303}, 0).ok());
  EXPECT_EQ(labeller.pairs().pairs[1].pixel, Eigen::Vector2d(321, 303));
  labeller.Select(0);
  ASSERT_TRUE(labeller.DeleteSelected().ok());
  EXPECT_EQ(labeller.pairs().size(), 2);
  ASSERT_TRUE(labeller.Undo().ok());
  ASSERT_TRUE(labeller.Undo().ok());
  EXPECT_EQ(labeller.pairs().pairs[1].pixel, Eigen::Vector2d(320, 302.5));
  ASSERT_TRUE(labeller.Redo().ok());
  EXPECT_EQ(labeller.pairs().pairs[1].pixel, Eigen::Vector2d(321, 303));
  // The pairs file holds the current state; a new session recovers the history too.
  core::PointPairSet saved;
  ASSERT_TRUE(core::ReadPointPairs(dir / "pairs.json", &saved).ok());
  EXPECT_EQ(saved.size(), 3);
  PairLabeller again(map, camera, dir / "pairs.json", dir / "map.txt");
  ASSERT_TRUE(again.Load(&note).ok());
  EXPECT_NE(note.find("recovered"), std::string::npos) << note;
  EXPECT_EQ(again.pairs().size(), 3);
  ASSERT_TRUE(again.Redo().ok());  // the delete, still redoable
  EXPECT_EQ(again.pairs().size(), 2);
  while (again.history().CanUndo()) ASSERT_TRUE(again.Undo().ok());
  EXPECT_EQ(again.pairs().size(), 0);
  EXPECT_FALSE(again.Undo().ok()) << "nothing to undo is said, and writes nothing";
  PairLabeller emptied(map, camera, dir / "pairs.json", dir / "map.txt");
  ASSERT_TRUE(emptied.Load(&note).ok()) << "an emptied pairs file is still this map's file";
  EXPECT_EQ(emptied.autosave_path(), dir / "pairs.json");
}

TEST(PairLabeller, SnapsToDetectedEndsThenIntersections) {
  const std::vector<core::Segment2d> lines = {
      {{100, 100}, {200, 100}}, {{150, 50}, {150, 95}}, {{300, 300}, {400, 400}}};
  SnapResult s = SnapToDetectedLines({198, 103}, lines, 6.0);
  EXPECT_STREQ(SnapKindName(s.kind), SnapKindName(SnapKind::kEndpoint));
  EXPECT_EQ(s.pixel, Eigen::Vector2d(200, 100));
  // The vertical line stops 5 px short of the horizontal one: their intersection.
  s = SnapToDetectedLines({151.5, 99.0}, lines, 6.0);
  EXPECT_STREQ(SnapKindName(s.kind), SnapKindName(SnapKind::kIntersection));
  EXPECT_NEAR((s.pixel - Eigen::Vector2d(150, 100)).norm(), 0.0, 1e-9);
  s = SnapToDetectedLines({250.3, 250.7}, lines, 6.0);
  EXPECT_STREQ(SnapKindName(s.kind), SnapKindName(SnapKind::kNone));
  EXPECT_EQ(s.pixel, Eigen::Vector2d(250.3, 250.7));
}

}  // namespace
}  // namespace lineloc::app::gui
