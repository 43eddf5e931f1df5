// The fine registration stage: the paper's point-to-line scheme on one frame, built from the
// tracker's visibility, matcher and pose optimiser.
#include "lineloc/core/options.h"
#include "lineloc/core/registration/registration.h"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace lineloc::core {

void RefineWithLineMatches(const LineMap& map, const Camera& camera,
                           const std::vector<Segment2d>& lines,
                           const LineRefinementOptions& options, Rigid3d* cam_from_map,
                           RegistrationSummary* summary) {
  PoseProblem problem;
  problem.SetIntrinsics(camera);
  // The "body" of the problem is the camera itself.
  problem.cam_from_current_body.assign(1, Rigid3d::Identity());
  MatcherOptions gates = options.matcher;
  std::vector<VisibleLine> visible;
  std::vector<LineMatch> matches;
  // The pairs of the last solved round, (2D line, map line), to tell a fixed point.
  std::vector<std::pair<int, int>> solved_pairs;
  const auto pairs_of = [](const std::vector<LineMatch>& m) {
    std::vector<std::pair<int, int>> p;
    for (const LineMatch& x : m) p.emplace_back(x.line2d_index, x.map_id);
    std::sort(p.begin(), p.end());
    return p;
  };
  const int total_rounds = options.rounds + options.settle_rounds;
  for (int round = 0; round < total_rounds; ++round) {
    // After the shrinking rounds, settle rounds keep the last gates: match at the result and
    // solve again until the pairs no longer change (the result is then a fixed point of match
    // and solve, whatever start led there).
    const bool settling = round >= options.rounds;
    if (round > 0 && !settling) gates = gates.Shrunk(options.gate_shrink);
    LineRefinementRound report;
    report.max_distance_px = gates.max_distance_px;
    ComputeVisibleLines(map, camera, *cam_from_map, options.visibility, &visible);
    MatchLines(lines, visible, camera, *cam_from_map, gates, &matches);
    report.pairs = static_cast<int>(matches.size());
    if (settling && pairs_of(matches) == solved_pairs) break;
    if (report.pairs < options.min_pairs) {
      summary->refinement.push_back(report);
      break;
    }
    problem.observations.clear();
    for (const LineMatch& m : matches) {
      problem.observations.push_back(
          {0, m.observed.Coefficients(), m.map_segment.p1, m.map_segment.p2});
    }
    Rigid3d map_from_cam = cam_from_map->Inverse();
    const PoseOptimizerSummary solve = OptimizePose(problem, options.optimizer, &map_from_cam);
    report.solved = solve.IsSolutionUsable();
    report.final_cost = solve.final_cost;
    if (report.solved) {
      *cam_from_map = map_from_cam.Inverse();
      summary->final_pairs = report.pairs;
      solved_pairs = pairs_of(matches);
    }
    summary->refinement.push_back(report);
  }
}

void LineRefinementOptions::VisitFields(FieldVisitor* v) {
  v->Field("refine", &enabled, "point-to-line refinement after the coarse alignment");
  v->Field("refine_rounds", &rounds, "refinement rounds (match, solve)");
  v->Field("refine_gate_shrink", &gate_shrink, "gates multiplied by this after every round");
  v->Field("refine_settle_rounds", &settle_rounds,
           "after the rounds, at most this many more at the last gates, until the pairs repeat");
  v->Field("refine_min_pairs", &min_pairs, "fewer pairs stop the refinement");
  v->Field("refine_max_angle_deg", &matcher.max_angle_deg, "first round's angle gate, deg");
  v->Field("refine_max_distance_px", &matcher.max_distance_px,
           "first round's distance gate d0, px");
  v->Field("refine_max_pairs", &matcher.max_pairs, "pairs kept per round (M0)");
  v->Field("refine_huber_px", &optimizer.huber_px, "Huber width, px");
}

bool LineRefinementOptions::IsValid(std::string* error) const {
  if (rounds < 1 || rounds > 100 || settle_rounds < 0 || settle_rounds > 100 ||
      !(gate_shrink > 0 && gate_shrink <= 1) || min_pairs < 3) {
    if (error)
      *error =
          "registration: refine_rounds in [1, 100], refine_settle_rounds in [0, 100], "
          "refine_gate_shrink in (0, 1], refine_min_pairs >= 3";
    return false;
  }
  return visibility.IsValid(error) && matcher.IsValid(error) && optimizer.IsValid(error);
}

}  // namespace lineloc::core
