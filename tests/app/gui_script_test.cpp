// The GUI driven by scripts (`lineloc gui --script FILE`) on the bundled sample, headless: one
// test per defect found by hand under Xvfb (issue 12), each able to fail on the old GUI.
#include "lineloc/app/gui/gui_script.h"

#include "lineloc/core/tracking/matcher.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace lineloc::app::gui {
namespace {

// Runs the script on the sample (1600x900 unless the script resizes), headless.
lineloc::testing::CommandRun RunScript(const std::string& name, const std::string& script,
                                       const std::string& extra = "") {
  const auto dir = lineloc::testing::TempDir("gui_script_" + name);
  const auto path = lineloc::testing::WriteFile(dir, "script.txt", script);
  return lineloc::testing::RunLineloc("gui --backend osmesa --script " + path.string() + " " +
                                      extra);
}

// The fields of each `dump` in a run's output, in order ("name = value" lines; a dump starts at
// its first field, `caption`... in alphabetical order, so a new map starts at a repeated name).
std::vector<std::map<std::string, std::string>> Dumps(const std::string& output) {
  std::vector<std::map<std::string, std::string>> dumps;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    const size_t eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    const std::string name = line.substr(0, eq);
    if (dumps.empty() || dumps.back().count(name)) dumps.emplace_back();
    dumps.back()[name] = line.substr(eq + 3);
  }
  return dumps;
}

double Field(const std::map<std::string, std::string>& dump, const std::string& name) {
  const auto it = dump.find(name);
  return it == dump.end() ? -1e300 : std::stod(it->second);
}

TEST(GuiScript, ParseErrorsNameTheLineAndExitTwo) {
  GuiScriptFile script;
  core::Status status = ParseGuiScriptText("frames 2\nclick widget\n", "s.txt", &script);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("s.txt:2: expected a target"), std::string::npos)
      << status.message();
  status = ParseGuiScriptText("jump 3\n", "s.txt", &script);
  EXPECT_NE(status.message().find("s.txt:1: unknown action 'jump'"), std::string::npos);
  status =
      ParseGuiScriptText("# ok\nassert frame >= 2\ndrag map 1 2 map 3 4 right\n", "s", &script);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(script.actions.size(), 2u);
  EXPECT_TRUE(script.actions[1].right);
  const auto run = RunScript("bad", "seek -1\n");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("script.txt:1: expected seek K"), std::string::npos) << run.output;
}

TEST(GuiScript, FailedAssertIsExitOneWithTheLine) {
  const auto run = RunScript("assert", "frames 1\nassert frame == 7\n");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("script.txt:2: assert failed: '0' == '7'"), std::string::npos)
      << run.output;
}

// Was: one click on the slider aborted (ImGui ID clash with the "frame" header), and the
// header could not be collapsed.
TEST(GuiScript, FrameSliderClickSeeksAndTheFrameHeaderCollapses) {
  const auto run = RunScript("slider",
                             "click widget frame_slider 0.5 0.5\n"
                             "assert frame >= 40\n"
                             "assert frame <= 60\n"
                             "click widget frame_header\n"
                             "assert section.frame == 0\n"
                             "click widget frame_header\n"
                             "assert section.frame == 1\n");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// Was: a left drag in the map view moved the whole ImGui window and left an unpainted area.
TEST(GuiScript, MapDragRotatesTheViewAndNotTheWindow) {
  const auto run = RunScript("map_drag",
                             "assert layout_matches == 1\n"
                             "assert map_yaw == -60\n"
                             "drag map 200 150 map 340 190\n"
                             "assert map_yaw < -80\n"
                             "assert layout_matches == 1\n"
                             "assert coverage >= 0.9999\n"
                             "assert layout_inside == 1\n"
                             "drag map 200 150 map 260 150 right\n"
                             "assert layout_matches == 1\n");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// Was: clicking a line in the map view or a blue map line in the image showed nothing.
TEST(GuiScript, ClickingAMapLineSelectsItInBothViews) {
  const auto run = RunScript("pick",
                             "seek 5\n"
                             "layer lines2d off\n"
                             "click mapline 25\n"
                             "assert selected_map_id == 25\n"
                             "assert section.selection == 1\n"
                             "click image 10 10\n"
                             "assert selected_map_id == -1\n"
                             "click mapview 6\n"
                             "assert selected_map_id == 6\n"
                             "click mapline 6\n"
                             "assert selected_map_id == 6\n");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// Was: Left/Right/Space did nothing in a window (ImGui 1.86 needs GetKeyIndex).
TEST(GuiScript, ArrowKeysStepAndSpacePlays) {
  const std::string keys =
      "key right\nkey right\nassert frame == 2\nkey left\nassert frame == 1\n"
      "key space\nassert playing == 1\nframes 5\nassert frame >= 5\nkey space\n"
      "assert playing == 0\nkey f1\nassert help == 1\nkey ?\nassert help == 0\n";
  const auto run = RunScript("keys", keys);
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// The same keys through the GLFW platform in a real window (its key map is GLFW's codes).
TEST(GuiScript, ArrowKeysInAWindowUnderXvfb) {
  const bool have_display = std::getenv("DISPLAY") && *std::getenv("DISPLAY");
  const bool have_xvfb = std::system("command -v xvfb-run > /dev/null 2>&1") == 0;
  if (!have_display && !have_xvfb) GTEST_SKIP() << "no display and no xvfb-run";
  const auto dir = lineloc::testing::TempDir("gui_script_window");
  const auto path =
      lineloc::testing::WriteFile(dir, "script.txt",
                                  "key right\nkey right\nassert frame == 2\nkey space\nframes 3\n"
                                  "key space\nassert frame >= 4\nsize 1000 650\nframes 5\n"
                                  "assert layout_inside == 1\nassert coverage >= 0.9999\n"
                                  "key [\nassert scrub_step >= 0\nsize 1920 1080\nframes 5\n"
                                  "assert layout_inside == 1\nassert coverage >= 0.9999\n"
                                  "assert display_w == 1920\n");
  const std::string args = "gui --backend glfw --size 1200x750 --script " + path.string();
  const auto run = have_display ? lineloc::testing::RunLineloc(args)
                                : lineloc::testing::RunLineloc("__xvfb__ " + args);
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// Was: windows placed once; a resize left panels off-screen or white strips; at 1600x900 the
// inspector showed 1.5 rows and the frame text was cut off.
TEST(GuiScript, LayoutAdaptsToEverySize) {
  std::string script;
  for (const char* size : {"1600 900", "1000 650", "1920 1080", "1280 720"}) {
    script += std::string("size ") + size +
              "\nassert layout_inside == 1\nassert layout_matches == 1\nassert coverage >= 0.9999\n"
              "assert coverage <= 1.0001\nassert overflow_px <= 1\nassert inspector_rows >= 8\n";
  }
  const auto run = RunScript("layout", script);
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// Was: the caption was baked into the image texture and lost strokes when the view scaled it.
TEST(GuiScript, CaptionIsUiTextOfTheShownFrame) {
  const auto run = RunScript("caption", "seek 38\nassert caption contains frame 38/99\n");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// Was: ~45 % of a core busy with nothing changing. Idle, the loop now sleeps in WaitEvents.
TEST(GuiScript, IdleSleepsAndPlayDoesNot) {
  const auto run = RunScript("idle",
                             "frames 8\nassert idle_wait > 0\nkey space\nassert idle_wait == 0\n"
                             "key space\nframes 8\nassert idle_wait > 0\n");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// P5: a frame composites only what changed: still, nothing; a map zoom, less than the whole
// GUI; and the kept pixels are a full draw's: after a seek, a map drag, a layer, a selection and
// a zoom (which changes only the map view's texture), the screenshot equals the one taken after
// a resize round trip, which draws everything again.
TEST(GuiScript, CompositingOnlyWhatChangedKeepsTheFullDrawsPixels) {
  const auto dir = lineloc::testing::TempDir("gui_script_damage");
  const std::string a = (dir / "a.png").string(), b = (dir / "b.png").string();
  const auto run = RunScript("damage",
                             "frames 3\nassert redrawn_px == 0\ndump\nwheel map 200 150 1\ndump\n"
                             "seek 5\ndrag map 200 150 map 340 190\nlayer lines2d off\n"
                             "click mapline 25\nassert selected_map_id == 25\nframes 2\n"
                             "wheel map 200 150 -2\nframes 2\nassert redrawn_px == 0\n"
                             "screenshot " +
                                 a +
                                 "\nsize 1000 650\nframes 2\nsize 1600 900\n"
                                 "frames 3\nscreenshot " +
                                 b + "\n");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto dumps = Dumps(run.output);
  ASSERT_EQ(dumps.size(), 2u) << run.output;
  const double zoom_px = Field(dumps[1], "redrawn_total_px") - Field(dumps[0], "redrawn_total_px");
  EXPECT_GT(zoom_px, 0);
  EXPECT_LT(zoom_px, 1600.0 * 900.0);
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  const std::string pa((std::istreambuf_iterator<char>(fa)), {});
  const std::string pb((std::istreambuf_iterator<char>(fb)), {});
  ASSERT_GT(pa.size(), 1000u);
  EXPECT_TRUE(pa == pb) << "the damage-tracked GUI differs from a full draw: " << a << " " << b;
}

// Was: during play the side panel showed the previous frame's numbers.
TEST(GuiScript, PlayShowsOneFrameInPanelAndViews) {
  const auto run = RunScript("stale",
                             "key space\nframes 12\nkey space\nassert stale_frames == 0\n"
                             "step 3\nassert stale_frames == 0\n");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// Image view: the wheel zooms to the cursor (the pixel under it stays), a right drag pans.
TEST(GuiScript, ImageZoomKeepsThePixelUnderTheCursor) {
  const auto run = RunScript("zoom",
                             "wheel image 300 200 3\n"
                             "assert image_zoom > 1.9\n"
                             "assert hover_x >= 299\nassert hover_x <= 301.5\n"
                             "assert hover_y >= 199\nassert hover_y <= 201.5\n"
                             "drag image 300 200 image 320 200 right\n"
                             "assert image_centre_x < 376\n"
                             "click widget reset_layout\n"
                             "assert image_zoom == 1\n",
                             "");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// Item 6: the iteration scrubber steps through every solver iterate of the frame ([ and ], the
// slider); the image view draws the map lines at the scrubbed pose, so they move between the
// round's start (the prediction) and its last iterate, and a new frame starts at the result.
TEST(GuiScript, IterationScrubberDrawsTheMapAtEachIterate) {
  const auto run = RunScript("scrub",
                             "seek 5\n"
                             "assert scrub_step == -1\n"
                             "assert scrub_steps >= 3\n"
                             "dump\n"
                             "key [\n"
                             "assert scrub_step >= 2\n"
                             "assert caption contains iteration\n"
                             "click widget scrub_slider 0.01 0.5\n"
                             "assert scrub_step == 0\n"
                             "assert scrub_round == 0\n"
                             "assert scrub_iterate == 0\n"
                             "dump\n"
                             "key ]\n"
                             "assert scrub_step == 1\n"
                             "step 1\n"
                             "assert scrub_step == -1\n");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto dumps = Dumps(run.output);
  ASSERT_EQ(dumps.size(), 2u) << run.output;
  const auto& result = dumps[0];
  const auto& start = dumps[1];
  // The start of round 0 is the prediction: a higher cost, and the map drawn elsewhere.
  EXPECT_GT(Field(start, "scrub_cost"), Field(result, "scrub_cost"));
  const double dx = Field(start, "map_overlay_mean_x") - Field(result, "map_overlay_mean_x");
  const double dy = Field(start, "map_overlay_mean_y") - Field(result, "map_overlay_mean_y");
  EXPECT_GT(std::hypot(dx, dy), 0.2) << run.output;
}

// Item 4: every layer has an opacity (the rendered pixel of a 2D line blends with the image at
// 0.3), the layers added (prediction, Huber weights) draw, and the colour modes of the map and
// the trajectory change what the map view draws.
TEST(GuiScript, LayersHaveOpacityAndColourModes) {
  const auto run = RunScript("layers",
                             "seek 6\n"
                             "dump\n"
                             "layer lines2d 0.3\n"
                             "assert layer.lines2d == 1\n"
                             "assert layer.lines2d.opacity == 0.3\n"
                             "dump\n"
                             "layer lines2d off\n"
                             "assert layer.lines2d == 0\n"
                             "assert map_colors == state\n"
                             "assert map_distinct_colors >= 3\n"
                             "colors map height\n"
                             "assert map_distinct_colors >= 8\n"
                             "colors map never_matched\n"
                             "assert map_distinct_colors == 2\n"
                             "colors map match_count\n"
                             "assert map_distinct_colors >= 3\n"
                             "assert tracked_error_scalars == 0\n"
                             "colors trajectory error\n"
                             "assert tracked_error_scalars == 7\n"
                             "assert weights_inliers == 0\n"
                             "layer weights on\n"
                             "assert weights_inliers >= 8\n"
                             "layer map off\n"
                             "assert map_distinct_colors == 0\n"
                             "assert map_frustums == 2\n"
                             "layer prediction 0.5\n"
                             "assert layer.prediction == 1\n"
                             "assert map_frustums == 3\n"
                             "colors map rainbow\n");
  EXPECT_EQ(run.exit_code, 1) << run.output;  // only the last line fails: an unknown mode
  EXPECT_NE(run.output.find("script.txt:29: colors failed: unknown map colour mode 'rainbow'"),
            std::string::npos)
      << run.output;
  EXPECT_EQ(run.output.find("assert failed"), std::string::npos) << run.output;
  const auto dumps = Dumps(run.output);
  ASSERT_EQ(dumps.size(), 2u) << run.output;
  // Opaque, the line's pixel is exactly a 2D-line colour (the view at zoom 1 scales the image,
  // so allow the filtering's few units); at 0.3 what lies below shows through.
  auto rgb = [](const std::string& text) {
    std::istringstream in(text);
    double r = -1e3, g = -1e3, b = -1e3;
    in >> r >> g >> b;
    return std::array<double, 3>{r, g, b};
  };
  auto distance = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  };
  const auto opaque = rgb(dumps[0].at("line2d0_rgb")), faded = rgb(dumps[1].at("line2d0_rgb"));
  const double to_line = std::min(distance(opaque, {80, 230, 80}), distance(opaque, {240, 70, 60}));
  EXPECT_LT(to_line, 40) << dumps[0].at("line2d0_rgb");
  EXPECT_GT(distance(faded, opaque), 40) << dumps[1].at("line2d0_rgb");
}

// Item 9: a session saved from the status bar reopens inputs, options, frame, views, layers
// and layout exactly (the two dumps agree on every field that is not the mouse or the clock).
TEST(GuiScript, SavedSessionReopensTheSameState) {
  const auto dir = lineloc::testing::TempDir("gui_session_files");
  const std::string file = (dir / "session.json").string();
  const auto first = RunScript("session_save",
                               "seek 7\n"
                               "set matcher.max_distance_px 21\n"
                               "layer lines2d 0.4\n"
                               "layer prediction on\n"
                               "colors map height\n"
                               "wheel image 300 200 2\n"
                               "drag map 200 150 map 260 170\n"
                               "drag widget vertical_splitter screen 500 400\n"
                               "key [\n"
                               "click mapview 6\n"
                               "click widget save_session\n"
                               "assert message contains saved session\n"
                               "dump\n",
                               "--save-session " + file);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const auto second = RunScript("session_open", "dump\n", "--session " + file);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  const auto a = Dumps(first.output), b = Dumps(second.output);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  int compared = 0;
  for (const auto& [name, value] : a[0]) {
    if (name == "message" || name == "overflow_window" || name == "hover_x" || name == "hover_y" ||
        name == "mouse_x" || name == "mouse_y" || name == "idle_wait" || name == "stale_frames" ||
        name.rfind("window.help", 0) == 0 ||
        name.rfind("redrawn", 0) == 0) {  // the compositor's work differs, not the state
      continue;
    }
    ASSERT_TRUE(b[0].count(name)) << name;
    EXPECT_EQ(b[0].at(name), value) << name;
    ++compared;
  }
  EXPECT_GT(compared, 100);
  EXPECT_NE(a[0].at("edited_options_hash"), "0");
  EXPECT_EQ(a[0].at("frame"), "7");
  EXPECT_EQ(a[0].at("map_colors"), "height");
}

// A session file that is not JSON (or has a bad value) is reported with its line or key; the
// GUI opens anyway (the sample) and shows the message.
TEST(GuiScript, BadSessionFileIsReportedAndTheGuiRuns) {
  const auto dir = lineloc::testing::TempDir("gui_bad_session_files");
  const auto bad = lineloc::testing::WriteFile(dir, "bad.json", "{\n  \"frame\": 3,\n  oops\n}\n");
  auto run = RunScript("bad_session", "assert message contains bad.json:3\nassert frame == 0\n",
                       "--session " + bad.string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  const auto value = lineloc::testing::WriteFile(
      dir, "value.json", "{\"lineloc_gui_session\": 1, \"layers\": {\"map\": {\"opacity\": 3}}}");
  run = RunScript("bad_value", "assert message contains layers.map.opacity: expected a number\n",
                  "--session " + value.string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// Found by real clicks under Xvfb (xdotool, docs/gui.md "Real input"): an opacity slider takes a
// click at a point of its track and a drag along it; the layer's opacity follows.
TEST(GuiScript, OpacitySlidersFollowAClickAndADrag) {
  const auto run = RunScript("opacity",
                             "click widget frame_header\n"
                             "click widget opacity_lines2d 0.3 0.5\n"
                             "assert layer.lines2d.opacity >= 0.25\n"
                             "assert layer.lines2d.opacity <= 0.35\n"
                             "drag widget opacity_map 0.9 0.5 widget opacity_map 0.2 0.5\n"
                             "assert layer.map.opacity >= 0.15\n"
                             "assert layer.map.opacity <= 0.25\n"
                             "assert layer.map == 1\n"
                             "assert layer.matches.opacity == 1\n");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// Issue 11 in the GUI: the caption and the frame panel say the frame's confidence (a solved frame
// the evidence contradicts was shown as "tracked"), and the robust tracker's knobs are sliders a
// click moves: the motion prior to 0 (off), recovery off, each re-running the frame.
TEST(GuiScript, CaptionSaysTheConfidenceAndTheRobustKnobsAreClickable) {
  const auto run = RunScript("confidence",
                             "seek 3\n"
                             "assert confidence == tracked\n"
                             "assert caption contains tracked\n"
                             "assert recovery == none\n"
                             "assert recent_weak == 0\n"
                             "click widget frame_header\n"
                             "click widget selection_header\n"
                             "click widget layers_header\n"
                             "click widget options_header\n"
                             "wheel widget options_header -6\n"  // the knobs are below the fold
                             "assert option.vio.acceleration_m_s2 == 0.7\n"
                             "click widget motion_prior 0.0 0.5\n"
                             "assert option.vio.acceleration_m_s2 < 0.05\n"
                             "assert option.recovery.enabled == 1\n"
                             "click widget recovery\n"
                             "assert option.recovery.enabled == 0\n"
                             "click widget recovery_jump_sigma 0.0 0.5\n"
                             "assert option.recovery.max_jump_sigma < 0.1\n"
                             "click widget jump_sigma 0.0 0.5\n"
                             "assert option.tracker.max_jump_sigma < 0.1\n"
                             "size 1000 650\n"
                             "assert layout_matches == 1\n"
                             "assert confidence == tracked\n"
                             // No pair fits within 0.01 px: the solved frame is lost.
                             "set confidence.inlier_px 0.01\n"
                             "assert confidence == lost\n"
                             "assert caption contains LOST\n"
                             "assert recent_weak >= 1\n"
                             "size 1920 1080\n"
                             "assert layout_matches == 1\n");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// A recovery attempt in the frame panel: with recovery after one weak frame and no pair fitting
// within 0.01 px, re-running the frame registers it and refuses the result (it fits nothing); the
// panel's plausibility line has its numbers: the distance from the tracker's pose and from the
// VIO dead reckoning (the last tracked frame is the one before), the limits (3 sigma of 5 cm /
// 0.33 deg grown by the VIO drift over one frame), the same from the solid anchor's dead
// reckoning, how many registrations ran, and the position search (run once the limit exceeds its
// 0.3 m; the options panel's `position search (m)` slider turns it off and on).
TEST(GuiScript, ARefusedRecoverySaysHowFarTheRegistrationMoved) {
  const auto run = RunScript("recovery_plausibility",
                             "seek 3\n"
                             "assert recovery == none\n"
                             "set recovery.after_weak_frames 1\n"
                             "set confidence.inlier_px 0.01\n"
                             "assert confidence == lost\n"
                             "assert recovery == refused\n"
                             "assert recovery_jump_m >= 0\n"
                             "assert recovery_dead_reckoning_m >= 0\n"
                             "assert recovery_max_jump_m > 0.15\n"
                             "assert recovery_max_jump_m < 0.2\n"
                             "assert recovery_max_jump_deg > 0.9\n"
                             "assert recovery_max_jump_deg < 1.1\n"
                             // The solid anchor is the start (three frames make no run of 11):
                             // its dead reckoning is measured, its limits grown over 3 frames.
                             "assert recovery_solid_anchor_m >= 0\n"
                             "assert recovery_solid_anchor_max_m > 0.15\n"
                             // The dead reckonings are within the floors of the tracker's pose:
                             // one registration; with floors near zero, a second from the dead
                             // reckoning and a third from the solid anchor's; without the solid
                             // anchor, two.
                             "assert recovery_starts == 1\n"
                             "assert recovery_field_ms > 0\n"
                             "set tracker.jump_floor_m 0.000001\n"
                             "set tracker.jump_floor_deg 0.000001\n"
                             "assert recovery == refused\n"
                             "assert recovery_starts == 3\n"
                             "set recovery.solid_anchor_run 0\n"
                             "assert recovery_starts == 2\n"
                             "assert recovery_solid_anchor_m == -1\n"
                             // The position search: not with limits below 0.3 m (here 0.07);
                             // with a VIO of 2 m/sqrt(s) the limit is 1.34 m, the search runs
                             // within its 1 m and registers from its best positions but the
                             // centre (the dead reckoning itself), none verifying.
                             "assert recovery_position_search_m == 0\n"
                             "set vio.translation_m_sqrt_s 2\n"
                             "assert recovery_max_jump_m > 1.3\n"
                             "assert recovery_position_search_m == 1\n"
                             "assert recovery_starts == 4\n"
                             "assert recovery_from_position_search == 0\n"
                             "assert recovery == refused\n"
                             // Its slider at the left end (the options panel, the other
                             // sections collapsed, scrolled down to the recovery's controls):
                             // off, two registrations again.
                             "click widget frame_header\n"
                             "click widget selection_header\n"
                             "click widget layers_header\n"
                             "click widget options_header\n"
                             "click widget sequence_header\n"
                             "assert option.recovery.position_search_radius_m == 1\n"
                             "wheel screen 200 330 -10\n"
                             "click widget position_search 0.0 0.5\n"
                             "assert option.recovery.position_search_radius_m == 0\n"
                             "assert recovery_position_search_m == 0\n"
                             "assert recovery_starts == 2\n"
                             "click widget position_search 0.5 0.5\n"
                             "assert option.recovery.position_search_radius_m > 0.9\n"
                             "assert recovery_position_search_m > 0.9\n"
                             "assert recovery_starts >= 3\n"
                             "size 1000 650\n"
                             "assert layout_matches == 1\n");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// Window hypotheses in the frame panel: a recovery attempt after one weak frame (no frame is
// tracked when its matched directions must spread 0.99) whose registration is refused tries the
// window moved along the camera's axes and onto the registered pose; on the sample's
// well-tracked frame none fits clearly more pairs than the unmoved window, so nothing is
// accepted and the panel says so. The "window hypotheses", "lateral hypotheses" and "diagonal
// hypotheses" sliders (clicked at their left ends: 0) leave the registered pose; the "window
// hypothesis at the registered pose" checkbox then turns that off too and the frame re-runs without
// any.
TEST(GuiScript, WindowHypothesesShowTheirBestShiftAndCanBeTurnedOff) {
  const auto run = RunScript("window_hypotheses",
                             "seek 3\n"
                             "set recovery.after_weak_frames 1\n"
                             "set confidence.min_direction_spread 0.99\n"
                             "assert confidence == weak\n"
                             "assert recovery == refused\n"
                             "assert recovery_window_accepted == 0\n"
                             "assert recovery_window_base_score > 20\n"
                             "assert recovery_window_score > 20\n"
                             "assert recovery_window_tried == 1\n"
                             "click widget frame_header\n"
                             "click widget selection_header\n"
                             "click widget layers_header\n"
                             "click widget options_header\n"
                             "wheel widget options_header -10\n"
                             "assert option.recovery.window_hypotheses == 4\n"
                             "click widget window_hypotheses 0.0 0.5\n"
                             "assert option.recovery.window_hypotheses == 0\n"
                             "assert option.recovery.window_lateral_hypotheses == 2\n"
                             "click widget lateral_hypotheses 0.0 0.5\n"
                             "assert option.recovery.window_lateral_hypotheses == 0\n"
                             "assert option.recovery.window_diagonal_hypotheses == 2\n"
                             "click widget diagonal_hypotheses 0.0 0.5\n"
                             "assert option.recovery.window_diagonal_hypotheses == 0\n"
                             "assert recovery == refused\n"
                             "assert recovery_window_shift_m == 0\n"
                             "assert recovery_window_tried == 1\n"
                             "assert recovery_window_registered == 1\n"
                             "assert option.recovery.window_registration == 1\n"
                             "click widget window_registration\n"
                             "assert option.recovery.window_registration == 0\n"
                             "assert recovery == refused\n"
                             "assert recovery_window_tried == 0\n"
                             "click widget window_registration\n"
                             "assert option.recovery.window_registration == 1\n"
                             "assert option.recovery.window_registration_max_deg == 2.5\n"
                             "click widget registered_turn_limit 0.0 0.5\n"
                             "assert option.recovery.window_registration_max_deg == 0\n"
                             "assert recovery_window_tried == 1\n"
                             "assert recovery_window_registration_turn_deg >= 0\n"
                             // The sample's track has not yet earned a solid anchor here: the
                             // limit from the start holds (5), until its slider goes to 0 too.
                             "assert recovery_window_registration_limit_deg == 5\n"
                             "assert option.recovery.window_registration_start_max_deg == 5\n"
                             "click widget registered_start_turn_limit 0.0 0.5\n"
                             "assert option.recovery.window_registration_start_max_deg == 0\n"
                             "assert recovery_window_registration_limit_deg == 0\n"
                             "assert recovery_window_tried == 1\n"
                             // Held within a thousandth of a degree of the nearest anchor (and
                             // from the start, before a solid anchor): not tried, and the
                             // trace says why.
                             "set recovery.window_registration_max_deg 0.001\n"
                             "set recovery.window_registration_start_max_deg 0.001\n"
                             "assert recovery_window_tried == 0\n"
                             "assert recovery_window_registration_limit_deg == 0.001\n"
                             "assert recovery_window_registration_turn_deg > 0.001\n"
                             "set recovery.window_registration_max_deg 2.5\n"
                             "set recovery.window_registration_start_max_deg 5\n"
                             "assert recovery_window_tried == 1\n"
                             "assert option.tracker.dead_reckoning_sigma == 6\n"
                             "click widget dead_reckoning_sigma 0.0 0.5\n"
                             "assert option.tracker.dead_reckoning_sigma == 0\n"
                             "click widget dead_reckoning_sigma 0.3 0.5\n"
                             "assert option.tracker.dead_reckoning_sigma > 1\n"
                             // The guard's position sigma (seventeenth pass), just below it.
                             "assert option.tracker.dead_reckoning_position_sigma == 3\n"
                             "click widget dead_reckoning_position_sigma 0.0 0.5\n"
                             "assert option.tracker.dead_reckoning_position_sigma == 0\n"
                             "click widget dead_reckoning_position_sigma 0.5 0.5\n"
                             "assert option.tracker.dead_reckoning_position_sigma > 5\n"
                             "size 1000 650\n"
                             "assert layout_matches == 1\n");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// The ambiguity rules' sliders (fourteenth pass) set their options and re-run the frame: the
// sample's frame 0 has one 2D line rejected by the map-side rule; collinear 0 turns both rules
// off and it is matched again. The gate counts are script fields.
TEST(GuiScript, TheAmbiguitySlidersTurnTheRulesOff) {
  const auto run = RunScript("ambiguity",
                             "frames 2\n"
                             "click widget frame_header\n"
                             "click widget selection_header\n"
                             "click widget layers_header\n"
                             "click widget options_header\n"
                             "frames 2\n"
                             "assert inspector_gates contains close-second\n"
                             "assert gate.ambiguous == 1\n"
                             "assert gate.close-second == 0\n"
                             "assert pairs == 16\n"
                             "assert option.matcher.second_best_margin_px == 10\n"
                             "assert option.matcher.second_best_min_lines == 20\n"
                             "click widget sequence_header\n"
                             "click widget second_best_min_lines 0.0 0.5\n"
                             "assert option.matcher.second_best_min_lines == 0\n"
                             "assert pairs == 16\n"
                             "click widget second_best_margin 0.0 0.5\n"
                             "assert option.matcher.second_best_margin_px == 0\n"
                             "assert option.matcher.ambiguity_margin_px == 10\n"
                             "click widget ambiguity_margin 0.0 0.5\n"
                             "assert option.matcher.ambiguity_margin_px == 0\n"
                             "assert gate.ambiguous == 1\n"
                             "click widget collinear 0.0 0.5\n"
                             "assert option.matcher.collinear_px == 0\n"
                             "assert gate.ambiguous == 0\n"
                             "assert pairs == 17\n"
                             "click widget collinear 0.2 0.5\n"
                             "assert option.matcher.collinear_px > 1\n"
                             "assert gate.ambiguous == 1\n"
                             "size 1000 650\n"
                             "assert layout_matches == 1\n");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// The inspector's gate filter offers every gate the core names (a new gate shows up by itself).
TEST(GuiScript, GateFilterListsEveryCoreGate) {
  std::string script = "frames 1\n";
  for (int g = 0; g <= core::CandidateRecord::kCloseSecond; ++g) {
    script += std::string("assert inspector_gates contains ") +
              core::GateName(static_cast<core::CandidateRecord::Gate>(g)) + "\n";
  }
  const auto run = RunScript("gates", script + "assert inspector_gates contains all\n");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// Item 8: pin the options as A, allow fewer pairs (B): the frame is re-run with both, side by side;
// "keep A" puts A's options back and the frame shows A's result.
TEST(GuiScript, WhatIfComparesPinnedOptionsAndKeepsEither) {
  const auto run = RunScript("what_if",
                             "seek 5\n"
                             "click widget frame_header\n"
                             "click widget layers_header\n"
                             "click widget selection_header\n"
                             "click widget what-if_header\n"
                             "assert section.what-if == 1\n"
                             "assert ab_pinned == 0\n"
                             "click widget pin_a\n"
                             "assert ab_pinned == 1\n"
                             "set matcher.max_pairs 9\n"
                             "dump\n"
                             "click widget keep_a\n"
                             "assert ab_pinned == 0\n"
                             "dump\n");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto dumps = Dumps(run.output);
  ASSERT_EQ(dumps.size(), 2u) << run.output;
  const auto& compared = dumps[0];
  EXPECT_GT(Field(compared, "ab_a_pairs"), Field(compared, "ab_b_pairs")) << run.output;
  EXPECT_NE(Field(compared, "ab_a_cost"), Field(compared, "ab_b_cost"));
  EXPECT_GE(Field(compared, "ab_delta_m"), 0.0);
  // Kept A: the frame as shown is A's result again.
  EXPECT_EQ(Field(dumps[1], "pairs"), Field(compared, "ab_a_pairs"));
}

}  // namespace
}  // namespace lineloc::app::gui
