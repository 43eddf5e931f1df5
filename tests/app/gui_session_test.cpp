// The GUI's model: stepping, live re-runs from the saved state, and the headless GUI end to end.
#include "lineloc/app/gui/debug_session.h"
#include "lineloc/app/gui/gui_scenes.h"
#include "lineloc/render/image.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

namespace lineloc::app::gui {
namespace {

TrackInputs SampleInputs() {
  TrackArgs args;
  args.dataset = lineloc::testing::SourceDir() + "/assets/sample/sequence";
  args.map = lineloc::testing::SourceDir() + "/assets/sample/room_lines.txt";
  TrackInputs inputs;
  const core::Status status = LoadTrackInputs(args, &inputs);
  EXPECT_TRUE(status.ok()) << status.message();
  return inputs;
}

TEST(DebugSession, StepsForwardAndBackWithoutRetracking) {
  DebugSession session(SampleInputs());
  ASSERT_TRUE(session.GoTo(5).ok());
  EXPECT_EQ(session.current(), 5);
  EXPECT_EQ(session.tracked(), 6);
  const core::Rigid3d at5 = session.Result(5)->map_from_body;
  ASSERT_TRUE(session.GoTo(2).ok());
  EXPECT_EQ(session.tracked(), 6) << "going back keeps the later results";
  ASSERT_TRUE(session.GoTo(5).ok());
  EXPECT_LT(core::TranslationDistance(session.Result(5)->map_from_body, at5), 1e-12);
  EXPECT_FALSE(session.Result(5)->trace.final_candidates.empty()) << "the GUI records candidates";
  const auto gt = session.GroundTruthCamFromMap(5);
  ASSERT_TRUE(gt.has_value());
  EXPECT_LT(core::TranslationDistance(session.Result(5)->cam_from_map, *gt), 0.1);
}

TEST(DebugSession, RerunIsDeterministicAndDropsLaterFrames) {
  DebugSession session(SampleInputs());
  ASSERT_TRUE(session.GoTo(8).ok());
  ASSERT_TRUE(session.GoTo(4).ok());
  const core::FrameResult first = *session.Result(4);
  session.Rerun(session.options());
  EXPECT_EQ(session.tracked(), 5) << "frames after the re-run one depended on the old result";
  EXPECT_LT(core::TranslationDistance(session.Result(4)->map_from_body, first.map_from_body),
            1e-12);
  EXPECT_EQ(session.Result(4)->trace.final_matches.size(), first.trace.final_matches.size());
  core::TrackerOptions tight = session.options();
  tight.matcher.max_distance_px = 2.0;
  session.Rerun(tight);
  EXPECT_LT(session.Result(4)->trace.pairs_before_refinement, first.trace.pairs_before_refinement);
  session.Rerun(session.inputs().options);
  EXPECT_LT(core::TranslationDistance(session.Result(4)->map_from_body, first.map_from_body),
            1e-12);
  ASSERT_TRUE(session.GoTo(6).ok());
  EXPECT_EQ(session.tracked(), 7);
}

TEST(GuiScenes, ImageViewColoursMatchedAndUnmatchedLines) {
  DebugSession session(SampleInputs());
  ASSERT_TRUE(session.GoTo(3).ok());
  ViewToggles toggles;
  const render::Scene scene = BuildImageViewScene(session, 3, render::Image(), toggles);
  int matched = 0, unmatched = 0;
  for (const auto& s : scene.overlay.segments) {
    matched += s.color.g == colors::kLine2dMatched.g && s.color.r == colors::kLine2dMatched.r;
    unmatched += s.color.r == colors::kLine2dUnmatched.r && s.color.g == colors::kLine2dUnmatched.g;
  }
  EXPECT_EQ(matched + unmatched, static_cast<int>(session.Input(3)->lines.size()));
  EXPECT_GE(matched, 8);
  const render::Scene map = BuildMapViewScene(session, 3, toggles);
  EXPECT_GE(map.frustums.size(), 2u) << "tracked and ground-truth cameras";
  EXPECT_GE(map.polylines.size(), 2u);
}

TEST(GuiHeadless, ScreenshotOfTheSample) {
  const auto dir = lineloc::testing::TempDir("gui_headless");
  const auto png = dir / "gui.png";
  const auto run =
      lineloc::testing::RunLineloc("gui --frame 20 --size 960x600 --screenshot " + png.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  render::Image image;
  std::string error;
  ASSERT_TRUE(render::ReadImageFile(png, &image, &error)) << error;
  EXPECT_EQ(image.width, 960);
  EXPECT_EQ(image.height, 600);
  // Not a blank frame: many distinct colours (panels, lines, text).
  std::set<int> colours;
  for (size_t i = 0; i + 2 < image.pixels.size(); i += 3 * 7) {
    colours.insert(image.pixels[i] << 16 | image.pixels[i + 1] << 8 | image.pixels[i + 2]);
  }
  EXPECT_GT(colours.size(), 50u);
  const auto bad = lineloc::testing::RunLineloc(
      "gui --dataset /nonexistent --map /nonexistent --screenshot " + png.string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
}

}  // namespace
}  // namespace lineloc::app::gui

namespace lineloc::app::gui {
namespace {

// The same GUI in a real GLFW window under Xvfb, a few frames, then a screenshot.
TEST(GuiWindow, RunsUnderXvfb) {
  const bool have_display = std::getenv("DISPLAY") && *std::getenv("DISPLAY");
  const bool have_xvfb = std::system("command -v xvfb-run > /dev/null 2>&1") == 0;
  if (!have_display && !have_xvfb) GTEST_SKIP() << "no display and no xvfb-run";
  const auto dir = lineloc::testing::TempDir("gui_window");
  const auto png = dir / "window.png";
  const std::string args =
      "gui --backend glfw --frames 4 --size 1024x640 --screenshot " + png.string();
  const auto run = have_display ? lineloc::testing::RunLineloc(args)
                                : lineloc::testing::RunLineloc("__xvfb__ " + args);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  render::Image image;
  std::string error;
  ASSERT_TRUE(render::ReadImageFile(png, &image, &error)) << error;
  EXPECT_EQ(image.width, 1024);
}

}  // namespace
}  // namespace lineloc::app::gui
