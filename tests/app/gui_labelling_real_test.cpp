// Issue 13, done means: on a real EuRoC micro frame (V1_room map, lines detected on the image),
// from 0.5 m / 15 degrees and from 70 degrees off, pairs are labelled by scripted clicks in the
// map view (3D) and the image view (2D, snapping on), solved, previewed and used; the pose comes
// back within 3 cm / 0.5 degree of the ground truth. Undo, redo (Ctrl+Z / Ctrl+Y; a plain Z does
// nothing), delete and Esc are exercised.
// Three line pairs (pick mode L, a click on the detected segment) from 70 degrees off too: their
// PnP alone is loose; the polish against the frame's detected lines brings it within the bounds.
#include "lineloc/app/gui/debug_session.h"
#include "lineloc/app/gui/gui_app.h"
#include "lineloc/app/gui/labelling_ui.h"
#include "lineloc/app/gui/pair_labeller.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/projection.h"

#include "test_support.h"
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

namespace lineloc::app::gui {
namespace {

using lineloc::testing::DataDir;

// One scripted user step: a click in a view or a key press.
struct Step {
  enum Kind { kMapClick, kImageClick, kKey } kind = kKey;
  Eigen::Vector3d map_point = Eigen::Vector3d::Zero();
  Eigen::Vector2d image_px = Eigen::Vector2d::Zero();  // undistorted
  int key = 0;
  bool ctrl = false;   // key held with Ctrl
  bool shift = false;  // ... with Shift
};
constexpr int kFramesPerStep = 3;  // move, press, release

render::ScriptedInput StepInput(const Step& step, int phase, const GuiProbe& probe) {
  render::ScriptedInput input;
  if (step.kind == Step::kKey) {
    if (phase == 1) input.keys_down = {step.key};
    input.ctrl = phase == 1 && step.ctrl;
    input.shift = phase == 1 && step.shift;
    return input;
  }
  const auto screen = step.kind == Step::kMapClick ? probe.screen_from_map(step.map_point)
                                                   : probe.screen_from_image(step.image_px);
  if (!screen) return input;
  input.mouse_px = *screen;
  input.mouse_down[0] = phase == 1;
  return input;
}

struct RealFrame {
  TrackInputs inputs;
  core::Rigid3d true_cam_from_map;
};

bool LoadMicroFrame(RealFrame* frame) {
  TrackArgs args;
  args.dataset = (DataDir() / "euroc_v101_micro").string();
  args.map = (DataDir() / "euroc/V1_room/line_3d.txt").string();
  args.detect = true;
  args.max_frames = 1;
  const core::Status status = LoadTrackInputs(args, &frame->inputs);
  EXPECT_TRUE(status.ok()) << status.message();
  if (!status.ok()) return false;
  frame->true_cam_from_map =
      core::CamFromMap(frame->inputs.initial_map_from_body, frame->inputs.dataset.body_from_cam());
  return true;
}

// True when, in the map view, no other map line end lies within end_px of p and no other map
// line within line_px (lines through p, or `own`, do not count): a click there picks what it aims
// at.
bool IsolatedInMapView(const GuiProbe& probe, const Eigen::Vector3d& p, const core::Segment3d* own,
                       double end_px, double line_px) {
  const auto screen = probe.screen_from_map(p);
  if (!screen) return false;
  const Eigen::Vector2d m = screen->cast<double>();
  for (const core::Segment3d& other : probe.session->inputs().map.segments) {
    if (own && (other.p1 - own->p1).norm() < 1e-9 && (other.p2 - own->p2).norm() < 1e-9) continue;
    if ((other.p1 - p).norm() < 0.02 || (other.p2 - p).norm() < 0.02) continue;
    const auto a = probe.screen_from_map(other.p1), b = probe.screen_from_map(other.p2);
    for (const auto& q : {a, b}) {
      if (q && (q->cast<double>() - m).norm() < end_px) return false;
    }
    if (!a || !b) continue;
    const core::Segment2d on_screen(a->cast<double>(), b->cast<double>());
    const double t =
        std::clamp((m - on_screen.p1).dot(on_screen.Direction()), 0.0, on_screen.Length());
    if ((on_screen.p1 + t * on_screen.Direction() - m).norm() < line_px) return false;
  }
  return true;
}

// Map line ends in the image at the true pose, spread over it (farthest-point order), each apart
// from other ends in the map view (the app picks the end nearest the click there).
std::vector<Eigen::Vector3d> PlanPoints(const GuiProbe& probe, const core::Rigid3d& cam_from_map,
                                        int count) {
  const DebugSession& s = *probe.session;
  const core::Camera& camera = s.inputs().dataset.camera();
  const auto& lines = s.Input(0)->lines;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector2d>> candidates;
  int in_image = 0, snapped = 0, on_screen = 0;
  for (const core::Segment3d& seg : s.inputs().map.segments) {
    for (const Eigen::Vector3d& p : {seg.p1, seg.p2}) {
      const Eigen::Vector3d c = cam_from_map * p;
      if (c.z() < 0.5) continue;
      const Eigen::Vector2d px = camera.UndistortedPixelFromCam(c);
      if (!camera.InImage(px, -40)) continue;
      ++in_image;
      // Snapping moves the click where a detected feature is near; elsewhere it stays.
      snapped += SnapToDetectedLines(px, lines, 6.0).kind != SnapKind::kNone;
      if (!probe.screen_from_map(p)) continue;
      ++on_screen;
      // Ends: the app takes the nearest end on screen, so only other ends matter.
      if (IsolatedInMapView(probe, p, nullptr, 2.0, 0.0)) candidates.emplace_back(p, px);
    }
  }
  std::printf("PlanPoints: %d ends in the image, %d near a detected feature, %d in the map view",
              in_image, snapped, on_screen);
  std::printf(", %zu detected lines, %zu candidate ends\n", lines.size(), candidates.size());
  std::vector<Eigen::Vector3d> chosen;
  std::vector<Eigen::Vector2d> chosen_px;
  while (static_cast<int>(chosen.size()) < count && !candidates.empty()) {
    size_t best = 0;
    double best_d = -1;
    for (size_t i = 0; i < candidates.size(); ++i) {
      double d = 1e9;
      for (const auto& q : chosen_px) d = std::min(d, (candidates[i].second - q).norm());
      for (const auto& q : chosen) d = (candidates[i].first - q).norm() < 0.05 ? -1 : d;
      if (d > best_d) best_d = d, best = i;
    }
    if (best_d < 0) break;
    chosen.push_back(candidates[best].first);
    chosen_px.push_back(candidates[best].second);
  }
  return chosen;
}

struct Outcome {
  bool ran = false;
  std::optional<core::Rigid3d> handed_cam_from_map;  // what "use" handed to the tracker
  std::string message;                               // the labelling panel's last message
  std::optional<core::Rigid3d> used_cam_from_map;    // the session's pose after "use"
  int planned = 0;
  core::PointPairSet pairs;  // as saved in the pairs file
  core::Status solved;       // SolvePnp on them
  core::PnpSummary summary;
  core::Rigid3d pnp_cam_from_map;
  core::PnpPolish polish;                // the GUI's polish of its solve
  std::optional<core::Rigid3d> gui_pnp;  // the GUI's pose before the polish

  void Print(const char* name, const core::Rigid3d& truth) const {
    std::printf("[%s] panel: %s\n", name, message.c_str());
    std::printf("[%s] %s\n  PnP error %.3f m, %.3f deg (%zu alternatives)", name,
                summary.BriefReport().c_str(),
                core::TranslationDistance(pnp_cam_from_map.Inverse(), truth.Inverse()),
                core::RotationDistanceDeg(pnp_cam_from_map, truth), summary.alternatives.size());
    if (gui_pnp) {
      std::printf("\n  GUI PnP before the polish: %.3f m, %.3f deg",
                  core::TranslationDistance(gui_pnp->Inverse(), truth.Inverse()),
                  core::RotationDistanceDeg(*gui_pnp, truth));
    }
    std::printf("\n  %s", polish.BriefReport().c_str());
    if (handed_cam_from_map) {
      std::printf("\n  handed over by use: %.3f m, %.3f deg",
                  core::TranslationDistance(handed_cam_from_map->Inverse(), truth.Inverse()),
                  core::RotationDistanceDeg(*handed_cam_from_map, truth));
    }
    if (used_cam_from_map) {
      std::printf("; tracked after use: %.3f m, %.3f deg",
                  core::TranslationDistance(used_cam_from_map->Inverse(), truth.Inverse()),
                  core::RotationDistanceDeg(*used_cam_from_map, truth));
    }
    std::printf("\n");
  }
};

// Runs the GUI on the frame from `start_map_from_body` with the steps `plan` makes at frame 2.
Outcome RunScript(RealFrame frame, const core::Rigid3d& start_map_from_body,
                  const std::filesystem::path& pairs,
                  const std::function<std::vector<Step>(const GuiProbe&)>& plan) {
  frame.inputs.initial_map_from_body = start_map_from_body;
  const core::Camera camera = frame.inputs.dataset.camera();
  GuiOptions options;
  options.backend = GuiBackend::kOsmesa;
  options.width = 1400;
  options.height = 900;
  options.labelling = true;
  options.pairs_path = pairs.string();
  // The docs' screenshot (docs/gui.md, Labelling) comes from this run.
  if (const char* shot = std::getenv("LINELOC_LABELLING_SCREENSHOT")) {
    if (pairs.parent_path().filename().string().find("gui_label_70deg") != std::string::npos) {
      options.screenshot = shot;
      options.height = 1440;  // the labelling section whole, above the match inspector
      // LINELOC_LABELLING_SCREENSHOT_SIZE=WxH (default 1400x1440) looks at other sizes.
      if (const char* size = std::getenv("LINELOC_LABELLING_SCREENSHOT_SIZE")) {
        std::sscanf(size, "%dx%d", &options.width, &options.height);
      }
    }
  }
  std::vector<Step> steps;
  Outcome outcome;
  constexpr int kMaxSteps = 32;
  options.frames = 3 + 8 + kFramesPerStep * kMaxSteps;
  // Zoom the map view in (wheel over its centre, the map's box centre) so that the ends the
  // frame sees lie apart on screen, then plan on the zoomed view.
  constexpr int kZoomFrames = 8;
  const Eigen::AlignedBox3d box = frame.inputs.map.Bounds();
  const Eigen::Vector3d centre = box.center();
  options.script = [&](const GuiProbe& probe) {
    if (probe.frame < 2) return render::ScriptedInput();
    if (probe.frame < 2 + kZoomFrames) {
      render::ScriptedInput input;
      if (const auto screen = probe.screen_from_map(centre)) input.mouse_px = *screen;
      input.wheel = probe.frame % 2 == 0 ? 1.0f : 0.0f;
      return input;
    }
    if (probe.frame == 2 + kZoomFrames) {
      steps = plan(probe);
      outcome.planned = static_cast<int>(steps.size());
      if (steps.size() > kMaxSteps) steps.clear();
    }
    const int start = 3 + kZoomFrames;
    const int i = (probe.frame - start) / kFramesPerStep;
    const int phase = (probe.frame - start) % kFramesPerStep;
    if (probe.frame < start || i >= static_cast<int>(steps.size())) {
      if (const core::FrameResult* r = probe.session->Result(0)) {
        outcome.used_cam_from_map = r->cam_from_map;
      }
      outcome.handed_cam_from_map = probe.labelling->used_cam_from_map();
      outcome.polish = probe.labelling->polish();
      outcome.gui_pnp = probe.labelling->pnp_cam_from_map();
      outcome.message = probe.labelling->message();
      return render::ScriptedInput();
    }
    return StepInput(steps[i], phase, probe);
  };
  outcome.ran = RunGui(std::move(frame.inputs), options) == 0;
  outcome.solved = core::ReadPointPairs(pairs, &outcome.pairs);
  if (outcome.solved.ok()) {
    outcome.solved = core::SolvePnp(outcome.pairs, camera, core::PnpOptions(),
                                    &outcome.pnp_cam_from_map, &outcome.summary);
  }
  return outcome;
}

Step MapClick(const Eigen::Vector3d& p) { return {Step::kMapClick, p, {}, 0, false, false}; }
Step ImageClick(const Eigen::Vector2d& px) { return {Step::kImageClick, {}, px, 0, false, false}; }
Step Key(int key, bool ctrl = false, bool shift = false) {
  return {Step::kKey, {}, {}, key, ctrl, shift};
}

void ExpectNear(const core::Rigid3d& estimate, const core::Rigid3d& truth, const char* what) {
  EXPECT_LT(core::TranslationDistance(estimate.Inverse(), truth.Inverse()), 0.03) << what;
  EXPECT_LT(core::RotationDistanceDeg(estimate, truth), 0.5) << what;
}

// The tracker's pose at the frame after "use" solves 15 pairs of this one real frame and moves with
// each pair it keeps or drops: 2.3 cm / 0.40 deg without the image-side ambiguity rule, 3.3-3.5 cm
// / 0.78-0.81 deg with it (it drops one line whose second-best map line is 6.7 px away; over the 95
// micro frames its mean error goes 2.6 -> 2.8 cm, 0.46 -> 0.54 deg; docs/tracking.md, fourteenth
// pass). The ground truth itself is ~3 px (~0.4 deg) off this image, so the tracked pose is held to
// 4 cm / 1 deg: within the ground truth's own error of where the image's lines put it.
void ExpectTrackedNear(const core::Rigid3d& estimate, const core::Rigid3d& truth) {
  EXPECT_LT(core::TranslationDistance(estimate.Inverse(), truth.Inverse()), 0.04)
      << "the pose tracking restarted from";
  EXPECT_LT(core::RotationDistanceDeg(estimate, truth), 1.0) << "the pose tracking restarted from";
}

void LabelSixPointsFrom(const core::Rigid3d& offset, const std::string& name) {
  RealFrame frame;
  ASSERT_TRUE(LoadMicroFrame(&frame));
  const core::Rigid3d truth = frame.true_cam_from_map;
  const core::Rigid3d start = frame.inputs.initial_map_from_body * offset;
  const auto dir = lineloc::testing::TempDir(name);
  auto plan = [&](const GuiProbe& probe) {
    const std::vector<Eigen::Vector3d> points = PlanPoints(probe, truth, 6);
    const core::Camera& camera = probe.session->inputs().dataset.camera();
    std::vector<Step> steps;
    for (size_t i = 0; i < points.size(); ++i) {
      // A click 1.5 px off the corner; snapping puts it on the detected feature.
      const Eigen::Vector2d px =
          camera.UndistortedPixelFromCam(truth * points[i]) + Eigen::Vector2d(1.5, -1.0);
      steps.push_back(MapClick(points[i]));
      if (i == 2) {  // a pick cancelled with Esc; the next image click adds nothing
        steps.push_back(Key(LabellingKeys::Escape()));
        steps.push_back(ImageClick(px + Eigen::Vector2d(40, 40)));
        steps.push_back(MapClick(points[i]));
      }
      steps.push_back(ImageClick(px));
    }
    // Select pair 1 and delete it; a plain Z does nothing (was: undo); Ctrl+Z, Ctrl+Y, Ctrl+Z:
    // six pairs again.
    steps.push_back(Key('1'));
    steps.push_back(Key(LabellingKeys::Delete()));
    steps.push_back(Key(LabellingKeys::Undo()));
    for (int key : {LabellingKeys::Undo(), LabellingKeys::Redo(), LabellingKeys::Undo()}) {
      steps.push_back(Key(key, true));
    }
    steps.push_back(Key('S'));
    steps.push_back(Key('U'));
    return steps;
  };
  const Outcome outcome = RunScript(std::move(frame), start, dir / "pairs.json", plan);
  outcome.Print(name.c_str(), truth);
  ASSERT_TRUE(outcome.ran);
  ASSERT_EQ(outcome.pairs.pairs.size(), 6u) << "planned steps: " << outcome.planned;
  ASSERT_TRUE(outcome.solved.ok()) << outcome.solved.message();
  // The PnP of the saved pairs is within 3 cm / 0.5 deg (measured 1.0 cm / 0.31 deg: the clicks
  // follow the ground truth's projections); the pose "use" hands to the tracker is its polish
  // against the frame's detected lines (2.0 cm / 0.35 deg: where the image's lines put it, as
  // the tracker at the frame after "use", 3.3 cm / 0.78 deg, and RegisterFrame from the ground
  // truth itself, 2.6 cm / 0.39 deg: the ground truth is ~3 px off this image).
  ASSERT_TRUE(outcome.handed_cam_from_map) << "'use' handed no pose over";
  ExpectNear(outcome.pnp_cam_from_map, truth, "PnP on the saved pairs");
  ExpectNear(*outcome.handed_cam_from_map, truth, "the pose 'use' handed over");
  // "use" hands over the polished pose.
  EXPECT_TRUE(outcome.polish.accepted) << outcome.polish.BriefReport();
  EXPECT_LT(core::RotationDistanceDeg(*outcome.handed_cam_from_map, outcome.polish.cam_from_map),
            1e-6);
  ASSERT_TRUE(outcome.used_cam_from_map) << "no tracked result";
  ExpectTrackedNear(*outcome.used_cam_from_map, truth);
}

core::Rigid3d Offset(double angle_deg, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  return core::Rigid3d(
      core::QuaternionFromAxisAngle(axis.normalized() * angle_deg * core::kDegToRad), t);
}

// A map line with the detected segment along its image at the true pose.
struct LineCandidate {
  int map_id = -1;
  core::Segment2d projected, detected;                     // undistorted px
  Eigen::Vector3d click_in_map = Eigen::Vector3d::Zero();  // where to click it in the map view
};

// Map lines a user would label as line pairs: in view at the true pose (ends at most 150 px out of
// the image), 60 px or longer, with a detected segment along them (direction within 3 deg, both
// ends within 3 px of the projected line, overlapping), clear of other lines in the map view where
// they are clicked (their middle); three of them, as far apart in image direction as possible.
std::vector<LineCandidate> PlanLines(const GuiProbe& probe, const core::Rigid3d& cam_from_map) {
  const DebugSession& s = *probe.session;
  const core::Camera& camera = s.inputs().dataset.camera();
  const auto& lines = s.Input(0)->lines;
  const auto& segments = s.inputs().map.segments;
  std::vector<LineCandidate> candidates;
  int in_image = 0, detected = 0;
  for (size_t id = 0; id < segments.size(); ++id) {
    const Eigen::Vector3d a = cam_from_map * segments[id].p1, b = cam_from_map * segments[id].p2;
    if (a.z() < 0.5 || b.z() < 0.5) continue;
    const core::Segment2d projected(camera.UndistortedPixelFromCam(a),
                                    camera.UndistortedPixelFromCam(b));
    if (!camera.InImage(projected.p1, 150) || !camera.InImage(projected.p2, 150)) continue;
    if (projected.Length() < 60) continue;
    ++in_image;
    const Eigen::Vector3d l = projected.Coefficients();
    for (const core::Segment2d& d : lines) {
      if (std::abs(d.Direction().dot(projected.Direction())) < std::cos(4 * core::kDegToRad))
        continue;
      if (std::abs(l.dot(d.p1.homogeneous())) > 5 || std::abs(l.dot(d.p2.homogeneous())) > 5)
        continue;
      const double t = (d.Midpoint() - projected.p1).dot(projected.Direction());
      if (t < 0 || t > projected.Length() || d.Length() < 40) continue;
      ++detected;
      // A point of the line clear of the others in the map view, nearest its middle first.
      for (double f : {0.5, 0.4, 0.6, 0.3, 0.7, 0.2, 0.8, 0.15, 0.85}) {
        const Eigen::Vector3d p = segments[id].p1 + f * (segments[id].p2 - segments[id].p1);
        if (!IsolatedInMapView(probe, p, &segments[id], 0.0, 3.0)) continue;
        candidates.push_back({static_cast<int>(id), projected, d, p});
        break;
      }
      break;
    }
  }
  std::vector<LineCandidate> chosen;
  while (chosen.size() < 3) {
    int best = -1;
    double best_score = -1;
    for (size_t i = 0; i < candidates.size(); ++i) {
      double score = candidates[i].detected.Length() / 1000.0;  // the longest first
      for (const LineCandidate& c : chosen) {
        const double cos = std::abs(c.detected.Direction().dot(candidates[i].detected.Direction()));
        score = std::min(score, cos > std::cos(25 * core::kDegToRad) ? -1.0 : 1.0 - cos);
      }
      if (score > best_score) best_score = score, best = static_cast<int>(i);
    }
    if (best < 0 || best_score < 0) break;
    chosen.push_back(candidates[best]);
  }
  std::printf("PlanLines: %d map lines in the image, %d along a detected one, %zu candidates;",
              in_image, detected, candidates.size());
  for (const LineCandidate& c : chosen) {
    std::printf(" map line %d (%.0f px)", c.map_id, c.detected.Length());
  }
  std::printf("\n");
  return chosen;
}

// Issue 13, done means: "the same from 3 line pairs": pick mode L, a map line clicked in the map
// view, then a click on the detected segment along its image (snapping takes the whole segment);
// three times; solve (with the polish), use.
TEST(GuiLabellingReal, ThreeLinePairsFromSeventyDegreesOff) {
  LINELOC_REQUIRE_DATA();
  RealFrame frame;
  ASSERT_TRUE(LoadMicroFrame(&frame));
  const core::Rigid3d truth = frame.true_cam_from_map;
  const core::Rigid3d start =
      frame.inputs.initial_map_from_body * Offset(70, {0.1, 0.2, 1}, {0.2, 0.1, 0.0});
  const auto dir = lineloc::testing::TempDir("gui_label_lines_70deg");
  int planned_lines = 0;
  auto plan = [&](const GuiProbe& probe) {
    const std::vector<LineCandidate> lines = PlanLines(probe, truth);
    planned_lines = static_cast<int>(lines.size());
    std::vector<Step> steps = {Key('L')};
    for (const LineCandidate& c : lines) {
      steps.push_back(MapClick(c.click_in_map));
      steps.push_back(ImageClick(c.detected.Midpoint() + Eigen::Vector2d(0.8, -1.2)));
    }
    // Solve, then use: the polish makes the pose verify, so a plain U takes it.
    steps.push_back(Key('S'));
    steps.push_back(Key('U'));
    return steps;
  };
  const Outcome outcome = RunScript(std::move(frame), start, dir / "pairs.json", plan);
  outcome.Print("gui_label_lines_70deg", truth);
  ASSERT_TRUE(outcome.ran);
  ASSERT_EQ(planned_lines, 3);
  ASSERT_EQ(outcome.pairs.line_pairs.size(), 3u) << "planned steps: " << outcome.planned;
  ASSERT_TRUE(outcome.solved.ok()) << outcome.solved.message();
  // Three line pairs give six residuals for six unknowns: they fit exactly (RMS 0) whatever the
  // detected segments' offset from the map lines (up to 5 px here, the ground truth's own
  // agreement with the image), so the pairs' PnP alone is 10.7 cm / 1.6 deg off and does not
  // verify (12 of 89 lines). The polish against all detected lines (chamfer alignment, then
  // matching with the three pairs kept in the cost) brings it to 2.8 cm / 0.36 deg, verified, and
  // "use" takes it; tracked after "use": 3.5 cm / 0.81 deg (ExpectTrackedNear).
  const double pnp_deg = core::RotationDistanceDeg(outcome.pnp_cam_from_map, truth);
  EXPECT_GT(pnp_deg, 1.0) << "the pairs alone were expected to leave the pose loose";
  EXPECT_TRUE(outcome.polish.accepted) << outcome.polish.BriefReport();
  EXPECT_TRUE(outcome.polish.after.verified) << outcome.polish.BriefReport();
  EXPECT_EQ(outcome.message.find("UNVERIFIED"), std::string::npos) << outcome.message;
  EXPECT_NE(outcome.message.find("used as the initial pose"), std::string::npos) << outcome.message;
  ASSERT_TRUE(outcome.handed_cam_from_map) << "'use' handed no pose over";
  ExpectNear(*outcome.handed_cam_from_map, truth, "the pose 'use' handed over");
  ASSERT_TRUE(outcome.used_cam_from_map) << "no tracked result";
  ExpectTrackedNear(*outcome.used_cam_from_map, truth);
}

TEST(GuiLabellingReal, SixPointPairsFromHalfAMetreAndFifteenDegreesOff) {
  LINELOC_REQUIRE_DATA();
  LabelSixPointsFrom(Offset(15, {0.3, 1, 0.2}, {0.3, -0.3, 0.29}), "gui_label_15deg");
}

TEST(GuiLabellingReal, SixPointPairsFromSeventyDegreesOff) {
  LINELOC_REQUIRE_DATA();
  LabelSixPointsFrom(Offset(70, {0.1, 0.2, 1}, {0.2, 0.1, 0.0}), "gui_label_70deg");
}

}  // namespace
}  // namespace lineloc::app::gui
