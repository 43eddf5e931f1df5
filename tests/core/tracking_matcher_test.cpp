// The matcher's gates, budget and bucketing, on hand-made segments with known answers.
#include "lineloc/core/tracking/matcher.h"
#include "lineloc/core/tracking/synthetic_scene.h"
#include "lineloc/core/tracking/visibility.h"

#include "hand_made_view.h"
#include <gtest/gtest.h>

#include <algorithm>

namespace lineloc::core {
namespace {

using testing::MapOf;
using testing::Visible;

// The matcher on one projected 3D line at (100, 200)-(300, 200) and hand-made 2D lines.
class MatcherGates : public ::testing::Test {
 protected:
  void SetUp() override {
    const Camera camera = MakeSyntheticCamera();
    const double z = 4.0;
    const auto lift = [&](double u, double v) {
      return Eigen::Vector3d((u - camera.cx) / camera.fx * z, (v - camera.cy) / camera.fy * z, z);
    };
    map_ = MapOf({{lift(100, 200), lift(300, 200)}});
    visible_ = Visible(map_);
  }
  CandidateRecord::Gate GateOf(const Segment2d& line,
                               const MatcherOptions& options = MatcherOptions()) {
    std::vector<LineMatch> matches;
    std::vector<CandidateRecord> candidates;
    MatchLines({line}, visible_, MakeSyntheticCamera(), Rigid3d(), options, &matches, &candidates);
    EXPECT_EQ(candidates.size(), 1u);
    EXPECT_EQ(matches.size(), candidates[0].gate == CandidateRecord::kAccepted ? 1u : 0u);
    return candidates.empty() ? CandidateRecord::kNotBest : candidates[0].gate;
  }
  LineMap map_;
  std::vector<VisibleLine> visible_;
};

TEST_F(MatcherGates, EachGateRejectsWhatItShould) {
  using G = CandidateRecord;
  EXPECT_EQ(GateOf({{120, 205}, {280, 205}}), G::kAccepted);  // d = 10 px < 25
  EXPECT_EQ(GateOf({{120, 214}, {280, 214}}), G::kDistance);  // d = 28 px
  // 15 degrees through the middle: the angle gate (theta0 = 10 degrees).
  EXPECT_EQ(GateOf({{200 - 77.3, 200 - 20.7}, {200 + 77.3, 200 + 20.7}}), G::kAngle);
  EXPECT_EQ(GateOf({{-200, 201}, {600, 201}}), G::kLength);   // 200 px < 0.5 x 800 px
  EXPECT_EQ(GateOf({{190, 201}, {390, 201}}), G::kAccepted);  // overlap 110 px >= 0.5 x 200
  EXPECT_EQ(GateOf({{290, 201}, {490, 201}}), G::kOverlap);   // overlap 10 px < 0.5 x 200
}

// The angle gate (10 degrees) probed just inside and just outside, both ways round and with the
// segment's ends swapped: a halved gate, a lost abs() or a direction-sensitive angle fails here.
TEST_F(MatcherGates, AngleGateJustInsideAndOutsideBothWays) {
  using G = CandidateRecord;
  // d0 (projected 3D ends to the infinite 2D line, 2 x 100 px x sin(angle)) widened so that the
  // angle gate alone decides.
  MatcherOptions wide;
  wide.max_distance_px = 100.0;
  const auto through_middle = [](double degrees, bool reversed) {
    const double a = degrees * kDegToRad, half = 80.0;
    const Eigen::Vector2d d(half * std::cos(a), half * std::sin(a)), c(200, 200);
    return reversed ? Segment2d(c + d, c - d) : Segment2d(c - d, c + d);
  };
  for (const bool reversed : {false, true}) {
    for (const double sign : {1.0, -1.0}) {
      const auto gate = [&](double degrees) {
        return GateOf(through_middle(sign * degrees, reversed), wide);
      };
      EXPECT_EQ(gate(9.5), G::kAccepted) << sign << reversed;
      EXPECT_EQ(gate(10.5), G::kAngle) << sign << reversed;
      EXPECT_EQ(gate(5.5), G::kAccepted) << sign << reversed;
      // Nearly anti-parallel is nearly parallel: 180 - 9.5 degrees is 9.5 degrees off.
      EXPECT_EQ(gate(170.5), G::kAccepted) << sign << reversed;
      EXPECT_EQ(gate(169.5), G::kAngle) << sign << reversed;
    }
  }
  // With the default d0 the 9.5 degree line is the distance gate's (33 px > 25).
  EXPECT_EQ(GateOf(through_middle(9.5, false)), G::kDistance);
}

// The map-side rule: 2D lines matched to one map line must be collinear with the closest one.
TEST_F(MatcherGates, NearParallelCopiesOfOneMapLineAreAmbiguous) {
  using G = CandidateRecord;
  MatcherOptions options;
  options.collinear_px = 2.0;
  options.ambiguity_margin_px = 8.0;
  const auto gates = [&](const std::vector<Segment2d>& lines, const MatcherOptions& o) {
    std::vector<LineMatch> matches;
    std::vector<CandidateRecord> candidates;
    MatchLines(lines, visible_, MakeSyntheticCamera(), Rigid3d(), o, &matches, &candidates);
    std::vector<G::Gate> out;
    for (const CandidateRecord& c : candidates) out.push_back(c.gate);
    EXPECT_EQ(matches.size(), std::count(out.begin(), out.end(), G::kAccepted));
    return out;
  };
  // The edge (d = 2 px), a collinear fragment (0.5 px off its line) and a copy 9 px off (d = 20):
  // the copy is rejected; it is 18 px worse than the edge (> margin), so the edge stays.
  const std::vector<Segment2d> lines = {
      {{120, 201}, {280, 201}}, {{150, 201.5}, {200, 201.5}}, {{120, 210}, {280, 210}}};
  EXPECT_EQ(gates(lines, options),
            (std::vector<G::Gate>{G::kAccepted, G::kAccepted, G::kAmbiguous}));
  // A copy 5 px off (d = 8, within the margin of the edge's 2): nobody can tell, all rejected.
  EXPECT_EQ(gates({{{120, 201}, {280, 201}}, {{120, 196}, {280, 196}}}, options),
            (std::vector<G::Gate>{G::kAmbiguous, G::kAmbiguous}));
  // A piece 3 px off (d = 6): rejected, but as a noisy fragment (< 2 collinear_px) it does not
  // make the group ambiguous.
  EXPECT_EQ(gates({{{120, 201}, {280, 201}}, {{150, 204}, {200, 204}}}, options),
            (std::vector<G::Gate>{G::kAccepted, G::kAmbiguous}));
  // Off (the paper's matcher): every line keeps its match.
  options.collinear_px = 0.0;
  EXPECT_EQ(gates(lines, options),
            (std::vector<G::Gate>{G::kAccepted, G::kAccepted, G::kAccepted}));
}

// The image-side rule: a 2D line between two map lines that project clearly apart, nearly as
// close to both, is left unmatched; a duplicate of the same edge is not a second line.
TEST(Matcher, A2dLineNearlyAsCloseToTwoSeparateMapLinesIsLeftUnmatched) {
  using G = CandidateRecord;
  const Camera camera = MakeSyntheticCamera();
  const auto lift = [&](double u, double v) {
    const double z = 4.0;
    return Eigen::Vector3d((u - camera.cx) / camera.fx * z, (v - camera.cy) / camera.fy * z, z);
  };
  const auto gates = [&](const LineMap& map, const Segment2d& line, const MatcherOptions& o,
                         int* matched_id) {
    std::vector<LineMatch> matches;
    std::vector<CandidateRecord> candidates;
    MatchLines({line}, Visible(map), camera, Rigid3d(), o, &matches, &candidates);
    *matched_id = matches.empty() ? -1 : matches[0].map_id;
    std::vector<G::Gate> out;
    for (const CandidateRecord& c : candidates) out.push_back(c.gate);
    return out;
  };
  // Map lines 0 and 1 project to v = 200 and v = 208 (8 px apart, > 2 collinear_px).
  const LineMap two = MapOf({{lift(100, 200), lift(300, 200)}, {lift(100, 208), lift(300, 208)}});
  MatcherOptions options;             // collinear_px 2, second_best_margin_px 10
  options.second_best_min_lines = 0;  // the rule in a frame of one line (see the end)
  int id = -2;
  // At v = 201: d = 2 and 14 px, 12 px apart (>= the margin): line 0.
  EXPECT_EQ(gates(two, {{120, 201}, {280, 201}}, options, &id),
            (std::vector<G::Gate>{G::kAccepted, G::kNotBest}));
  EXPECT_EQ(id, 0);
  // At v = 203: d = 6 and 10 px, 4 px apart: which edge it is cannot be told, no match.
  EXPECT_EQ(gates(two, {{120, 203}, {280, 203}}, options, &id),
            (std::vector<G::Gate>{G::kCloseSecond, G::kCloseSecond}));
  EXPECT_EQ(id, -1);
  // The rule off (margin 0, or collinear_px 0: the paper's matcher): the closer one, line 0.
  MatcherOptions off = options;
  off.second_best_margin_px = 0.0;
  EXPECT_EQ(gates(two, {{120, 203}, {280, 203}}, off, &id),
            (std::vector<G::Gate>{G::kAccepted, G::kNotBest}));
  EXPECT_EQ(id, 0);
  off = options;
  off.collinear_px = 0.0;
  gates(two, {{120, 203}, {280, 203}}, off, &id);
  EXPECT_EQ(id, 0);
  // Line 1 a duplicate of line 0's edge (1 px off, a shorter piece of it): not a second line.
  const LineMap duplicate =
      MapOf({{lift(100, 200), lift(300, 200)}, {lift(140, 201), lift(260, 201)}});
  EXPECT_EQ(gates(duplicate, {{120, 203}, {280, 203}}, options, &id),
            (std::vector<G::Gate>{G::kNotBest, G::kAccepted}));
  EXPECT_EQ(id, 1);
  // A frame where fewer than second_best_min_lines (20) 2D lines find a map line: the rule
  // stands down (a sparse view needs every line) and the ambiguous line takes the closer one.
  EXPECT_EQ(gates(two, {{120, 203}, {280, 203}}, MatcherOptions(), &id),
            (std::vector<G::Gate>{G::kAccepted, G::kNotBest}));
  EXPECT_EQ(id, 0);
  // The same line with 19 others that match uniquely (vertical, 16 px apart): 20 lines find a
  // map line, so the rule holds and the ambiguous one is left unmatched; with 18 it stands down.
  for (const int others : {19, 18}) {
    std::vector<Segment3d> segments = {{lift(100, 200), lift(300, 200)},
                                       {lift(100, 208), lift(300, 208)}};
    std::vector<Segment2d> lines = {{{120, 203}, {280, 203}}};
    for (int k = 0; k < others; ++k) {
      const double u = 400 + 16 * k;
      segments.push_back({lift(u, 250), lift(u, 400)});
      lines.push_back({{u, 260}, {u, 390}});
    }
    std::vector<LineMatch> matches;
    MatchLines(lines, Visible(MapOf(segments)), camera, Rigid3d(), MatcherOptions(), &matches,
               nullptr);
    const bool ambiguous_matched = !matches.empty() && matches[0].line2d_index == 0;
    EXPECT_EQ(static_cast<int>(matches.size()), others + (ambiguous_matched ? 1 : 0));
    EXPECT_EQ(ambiguous_matched, others == 18) << others << " other lines";
  }
}

TEST(Matcher, BestCandidateAndBudget) {
  const Camera camera = MakeSyntheticCamera();
  const LineMap map = MakeSyntheticRoomMap(5);
  const Rigid3d cam_from_map =
      MakeSyntheticBodyFromCam().Inverse() *
      Rigid3d(QuaternionFromAxisAngle({0, 0, 0.3}), Eigen::Vector3d(0, 0, 1.5)).Inverse();
  std::vector<VisibleLine> visible;
  ComputeVisibleLines(map, camera, cam_from_map, {}, &visible);
  const std::vector<Segment2d> lines = ObserveMapLines(map, camera, cam_from_map, 20, 0.0, 1);
  ASSERT_GT(lines.size(), 20u);
  MatcherOptions options;
  options.max_pairs = 10;
  std::vector<LineMatch> matches;
  std::vector<CandidateRecord> candidates;
  MatchLines(lines, visible, camera, cam_from_map, options, &matches, &candidates);
  ASSERT_EQ(matches.size(), 10u);
  for (size_t i = 1; i < matches.size(); ++i) {
    EXPECT_GE(matches[i - 1].overlap_px, matches[i].overlap_px);
  }
  for (const LineMatch& match : matches) EXPECT_NEAR(match.distance_px, 0.0, 1e-6);
  int accepted = 0, over_budget = 0;
  for (const CandidateRecord& c : candidates) {
    accepted += c.gate == CandidateRecord::kAccepted;
    over_budget += c.gate == CandidateRecord::kOverBudget;
  }
  EXPECT_EQ(accepted, 10);
  EXPECT_GT(over_budget, 0);
  // The brute-force (reference) matcher computes the same association.
  std::vector<LineMatch> brute;
  std::vector<CandidateRecord> brute_candidates;
  MatchLinesBruteForce(lines, visible, camera, cam_from_map, options, &brute, &brute_candidates);
  ASSERT_EQ(brute.size(), matches.size());
  for (size_t i = 0; i < brute.size(); ++i) {
    EXPECT_EQ(brute[i].line2d_index, matches[i].line2d_index);
    EXPECT_EQ(brute[i].map_id, matches[i].map_id);
  }
  // Without a trace the fast matcher visits only angle buckets: the same association.
  std::vector<LineMatch> bucketed;
  MatchLines(lines, visible, camera, cam_from_map, options, &bucketed);
  ASSERT_EQ(bucketed.size(), matches.size());
  for (size_t i = 0; i < bucketed.size(); ++i) {
    EXPECT_EQ(bucketed[i].line2d_index, matches[i].line2d_index);
    EXPECT_EQ(bucketed[i].map_id, matches[i].map_id);
  }
  ASSERT_EQ(brute_candidates.size(), candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i)
    EXPECT_EQ(brute_candidates[i].gate, candidates[i].gate);
}

TEST(Matcher, BucketedEqualsBruteForceOnNoisyClutteredFrames) {
  const Camera camera = MakeSyntheticCamera();
  const LineMap map = MakeSyntheticRoomMap(9, 20);
  const Trajectory trajectory = MakeSyntheticTrajectory(20, Eigen::Vector3d(0, 0, 1.5), 0.7);
  const Rigid3d cam_from_body = MakeSyntheticBodyFromCam().Inverse();
  for (size_t k = 0; k < trajectory.size(); ++k) {
    const Rigid3d truth = cam_from_body * trajectory.poses[k].pose.Inverse();
    // Observed with noise from the truth, matched from a pose 2 cm / 0.5 degree off.
    std::vector<Segment2d> lines = ObserveMapLines(map, camera, truth, 15, 2.0, k);
    const Rigid3d guess(QuaternionFromAxisAngle({0.005, -0.008, 0.004}) * truth.rotation,
                        truth.translation + Eigen::Vector3d(0.02, 0.01, -0.01));
    std::vector<VisibleLine> visible;
    ComputeVisibleLines(map, camera, guess, {}, &visible);
    std::vector<LineMatch> bucketed, brute;
    MatchLines(lines, visible, camera, guess, MatcherOptions(), &bucketed);
    MatchLinesBruteForce(lines, visible, camera, guess, MatcherOptions(), &brute);
    ASSERT_EQ(bucketed.size(), brute.size()) << k;
    ASSERT_GT(bucketed.size(), 8u);
    for (size_t i = 0; i < brute.size(); ++i) {
      EXPECT_EQ(bucketed[i].line2d_index, brute[i].line2d_index);
      EXPECT_EQ(bucketed[i].map_id, brute[i].map_id);
      EXPECT_EQ(bucketed[i].distance_px, brute[i].distance_px);
    }
  }
}

TEST(Matcher, NotBestWhenAnotherLineIsCloser) {
  const Camera camera = MakeSyntheticCamera();
  const auto lift = [&](double u, double v) {
    return Eigen::Vector3d((u - camera.cx) / camera.fx * 4, (v - camera.cy) / camera.fy * 4, 4);
  };
  const LineMap map = MapOf({{lift(100, 200), lift(300, 200)}, {lift(100, 208), lift(300, 208)}});
  const std::vector<VisibleLine> visible = Visible(map);
  std::vector<LineMatch> matches;
  std::vector<CandidateRecord> candidates;
  MatchLines({Segment2d({110, 207}, {290, 207})}, visible, camera, Rigid3d(), {}, &matches,
             &candidates);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].map_id, 1);
  ASSERT_EQ(candidates.size(), 2u);
  EXPECT_EQ(candidates[0].gate, CandidateRecord::kNotBest);
  EXPECT_EQ(candidates[1].gate, CandidateRecord::kAccepted);
}

}  // namespace
}  // namespace lineloc::core
