#pragma once

// Single-frame registration of a camera against the line map from a rough pose: the tracker's
// first frame and its recovery after a loss. Two stages:
//
//  1. Coarse: directional chamfer alignment. The detected 2D lines are rasterised into
//     orientation bins and a distance field is computed per bin; points sampled along the visible
//     map lines are projected, and the pose minimises the truncated squared distances to detected
//     lines of similar direction (Gauss-Newton on the field, truncation shrinking coarse to fine).
//     No explicit correspondences, so no early commitment to the nearest wrong line: this is what
//     widens the capture basin.
//  2. Fine: the paper's point-to-line scheme (nearest line within gates, Huber, gates shrinking by
//     0.8), which gives the accurate optimum.

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/rigid3.h"
#include "lineloc/core/status.h"
#include "lineloc/core/tracking/matcher.h"
#include "lineloc/core/tracking/pose_optimizer.h"
#include "lineloc/core/tracking/visibility.h"

#include <memory>
#include <string>
#include <vector>

namespace lineloc::core {

class FieldVisitor;

// How the translation hypotheses are compared (ChamferAlignmentOptions).
enum class HypothesisSelection {
  kLineSupport,  // the highest line support (ScoreLineSupport), the default
  kChamferCost,  // the lowest truncated chamfer cost (the first scheme: barely discriminates)
};
inline constexpr EnumName<HypothesisSelection> kHypothesisSelectionNames[] = {
    {HypothesisSelection::kLineSupport, "line_support"},
    {HypothesisSelection::kChamferCost, "chamfer_cost"}};

struct ChamferAlignmentOptions {
  bool enabled = true;
  // Rotation search first: a grid of camera rotations about the start (+-range, step), then
  // finer grids around the best; each scored by sum(max(0, 1 - d / truncation)) over sparse
  // samples. Pixel motion under a rotation does not depend on depth, so this absorbs most of a
  // start error of a few degrees and decimetres before the local alignment.
  bool rotation_search = true;
  double search_range_deg = 6.0;
  double search_step_deg = 1.5;
  int search_refine_levels = 2;  // each: step / 3 over +-2 steps around the best
  double search_truncation_px = 10.0;
  double search_sample_spacing_px = 15.0;
  // Translation hypotheses after the search (only with rotation_search): the search absorbs a
  // start translation error into a compensating rotation and the alignment then tends to stay in
  // that rotation-translation valley. Camera shifts on a grid of hypothesis_steps *
  // hypothesis_shift_m (lateral; also along the optical axis with hypothesis_depth), each with
  // the rotation cancelling its first-order image motion, are aligned on the sparse search
  // samples; the unshifted pose competes. hypothesis_shift_m 0 skips this (the earlier scheme).
  double hypothesis_shift_m = 0.15;
  int hypothesis_steps = 1;
  bool hypothesis_depth = false;
  // Coarse to fine: each further level a grid about the best so far, the step halved.
  int hypothesis_levels = 2;
  // The winner is the hypothesis with the highest line support (ScoreLineSupport below) at these
  // tolerances; the truncated chamfer cost barely tells a compensating rotation from the truth.
  HypothesisSelection hypothesis_selection = HypothesisSelection::kLineSupport;
  double support_distance_px = 3.0;
  double support_angle_deg = 3.0;
  // Then Levenberg-Marquardt on the truncated squared distances, truncation shrinking.
  bool local_alignment = true;
  int orientation_bins = 8;        // of 180 / bins degrees; lines also fill the nearest neighbour
  double field_scale = 0.5;        // distance field resolution, field px per image px
  double field_margin_px = 150.0;  // field extends this far beyond the image (undistorted px)
  double sample_spacing_px = 6.0;  // spacing of map line samples at the start pose, px
  double start_truncation_px = 16.0;  // distances above this are outliers in the first stage
  double end_truncation_px = 4.0;     // ... and in the last one
  double truncation_shrink = 0.7;     // factor between stages
  int iterations_per_stage = 8;
  double near_plane_m = 0.2;  // samples closer than this to the camera are skipped

  void VisitFields(FieldVisitor* v);
  bool IsValid(std::string* error) const;
};

struct ChamferStageReport {
  double truncation_px = 0.0;
  int samples = 0;      // samples projected into the image
  int inliers = 0;      // of them, closer than the truncation to a detected line
  double rms_px = 0.0;  // RMS distance of the inliers
};

// One translation hypothesis after its sparse alignment (for analysis).
struct HypothesisReport {
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();  // camera-frame point shift, m
  Rigid3d cam_from_map;                             // after the alignment
  double cost = 0.0;                                // truncated cost at search_truncation_px
  double support = 0.0;                             // line support fraction (the selection)
  int level = 0;                                    // of the coarse-to-fine grids
};

struct ChamferAlignmentSummary {
  ChamferStageReport start;         // the start pose scored at the last stage's truncation
  double search_start_score = 0.0;  // rotation search score of the start and the best rotation
  double search_best_score = 0.0;
  double search_rotation_deg = 0.0;  // angle of the rotation the search applied
  double search_ms = 0.0;
  int hypotheses = 0;               // translation hypotheses tried (0: none)
  int hypothesis_chosen = 0;        // index into hypothesis_reports, 0 = unshifted
  double hypothesis_shift_m = 0.0;  // the winner's camera centre from the start, m
  double hypothesis_ms = 0.0;
  std::vector<HypothesisReport> hypothesis_reports;
  std::vector<ChamferStageReport> stages;
  int iterations = 0;
  double field_ms = 0.0;
  double align_ms = 0.0;
  std::string BriefReport() const;
};

// The direction-binned distance field of a frame's detected lines (undistorted px). Built once
// per frame; the alignment reads it from any pose.
class LineDistanceField {
 public:
  LineDistanceField(const Camera& camera, const std::vector<Segment2d>& lines,
                    const ChamferAlignmentOptions& options);
  ~LineDistanceField();
  LineDistanceField(const LineDistanceField&) = delete;
  LineDistanceField& operator=(const LineDistanceField&) = delete;

  // Distance (undistorted px) from `pixel` to the nearest detected line whose direction falls
  // in the bin of `direction_deg` (undirected, any value); its gradient when asked. False when
  // the pixel lies outside the field.
  bool Distance(const Eigen::Vector2d& pixel, double direction_deg, double* distance,
                Eigen::Vector2d* gradient = nullptr) const;
  // True when the undistorted pixel maps inside the raw image, where detections can exist.
  bool InFootprint(const Eigen::Vector2d& pixel) const;
  int bins() const;
  const std::vector<Segment2d>& lines() const;  // the detected lines it was built from

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Aligns cam_from_map (in: start, out: result) to the field by directional chamfer matching.
// Only map points whose raw pixel falls inside the real image are used (detections exist only
// there). The pose is left unchanged when too few samples are in view.
ChamferAlignmentSummary AlignToLineField(const LineMap& map, const Camera& camera,
                                         const LineDistanceField& field,
                                         const ChamferAlignmentOptions& options,
                                         Rigid3d* cam_from_map);

// How much of a frame's detected line length the map explains at a pose: a detected segment is
// supported by a visible map line (projected at the pose) when their angle is below
// max_angle_deg and both its endpoints lie within tol_px of the map line's infinite line; its
// support is the length of its stretch that overlaps the projected map segment, weighted by
// 1 - e / tol_px (e the larger endpoint distance), from its best map line. Unlike a chamfer cost
// this is normalised by a pose-independent total (the detected length), so poses compare; a
// rotation that compensates a translation error fits the lines of one depth and loses the others
// at a few pixels' tolerance.
struct LineSupport {
  double supported_px = 0.0;
  double total_px = 0.0;  // total detected length
  int supported_lines = 0;
  double Fraction() const { return total_px > 0.0 ? supported_px / total_px : 0.0; }
};
LineSupport ScoreLineSupport(const LineMap& map, const Camera& camera,
                             const std::vector<Segment2d>& lines, const Rigid3d& cam_from_map,
                             double tol_px, double max_angle_deg);

// A coarse search over camera positions about a start, at the start's rotation: every point of
// a cubic grid (step_m) within radius_m of the start's camera centre is scored by
// sum(max(0, 1 - d / truncation_px)) over map samples taken at the start (the rotation search's
// score, chamfer.search_sample_spacing_px apart); returned are the `keep` best, each at least
// min_separation_m from the better ones, best first (the start itself competes). For a start
// farther off than RegisterFrame's basin (about 20 cm) but with a good rotation: a tracker lost
// in a sparse stretch comes out of it 0.5-1.5 m off, with the VIO's rotation within 1-2 degrees.
struct PositionSearchOptions {
  double radius_m = 1.0;
  double step_m = 0.1;
  double truncation_px = 12.0;
  int keep = 3;
  double min_separation_m = 0.3;
  double chance_step_px = 16.0;
  double chance_weight = 1.0;
  // Coarse to fine: the grid at twice the step and twice the truncation first, then the fine
  // grid around its best points only (about 5x fewer positions scored in a 1 m radius).
  bool coarse = false;
};
struct PositionCandidate {
  Rigid3d cam_from_map;
  double score = 0.0;
};
std::vector<PositionCandidate> SearchPositions(const LineMap& map, const Camera& camera,
                                               const LineDistanceField& field,
                                               const ChamferAlignmentOptions& chamfer,
                                               const PositionSearchOptions& options,
                                               const Rigid3d& cam_from_map);

// The fine stage: rounds of (visibility, the tracker's MatchLines, OptimizePose) at the current
// pose, gates multiplied by gate_shrink after every round (the paper's scheme on one frame).
struct LineRefinementOptions {
  bool enabled = true;
  int rounds = 2;  // the paper's 2-3; more rounds drift along the weak direction here
  double gate_shrink = 0.8;
  // Then up to this many rounds at the last gates, stopping once re-matching at the result
  // gives the same pairs (a fixed point of match and solve): two starts that end one pair apart
  // otherwise end a few centimetres apart (docs/detection.md); 0: the paper's rounds only.
  int settle_rounds = 3;
  int min_pairs = 8;  // fewer pairs: the round's pose is kept and refinement stops
  VisibilityOptions visibility;
  MatcherOptions matcher{.collinear_px = 0.0};  // registration keeps the paper's matcher
  PoseOptimizerOptions optimizer;

  void VisitFields(FieldVisitor* v);  // this struct's own fields
  bool IsValid(std::string* error) const;
};

struct LineRefinementRound {
  double max_distance_px = 0.0;
  int pairs = 0;
  double final_cost = 0.0;
  bool solved = false;
};

struct RegistrationOptions {
  ChamferAlignmentOptions chamfer;
  LineRefinementOptions refinement;

  void VisitFields(FieldVisitor* v);
  bool IsValid(std::string* error) const;
};

struct RegistrationSummary {
  ChamferAlignmentSummary chamfer;
  std::vector<LineRefinementRound> refinement;
  int final_pairs = 0;  // pairs of the last solved round
  double total_ms = 0.0;
  std::string BriefReport() const;
};

// The fine stage alone (cam_from_map in: start, out: result).
void RefineWithLineMatches(const LineMap& map, const Camera& camera,
                           const std::vector<Segment2d>& lines,
                           const LineRefinementOptions& options, Rigid3d* cam_from_map,
                           RegistrationSummary* summary);

// Registers one frame: `lines` are its detected 2D lines in undistorted pixels, cam_from_map the
// rough pose in, the registered pose out.
Status RegisterFrame(const LineMap& map, const Camera& camera, const std::vector<Segment2d>& lines,
                     const RegistrationOptions& options, Rigid3d* cam_from_map,
                     RegistrationSummary* summary = nullptr);

// The same with the frame's distance field already built (of its lines, with options.chamfer's
// field settings): one frame registered from several starts builds the field once (the
// tracker's recovery; the field's eight distance transforms are about a quarter of a
// registration). The refinement matches field.lines(); summary->chamfer.field_ms is 0.
Status RegisterFrame(const LineMap& map, const Camera& camera, const LineDistanceField& field,
                     const RegistrationOptions& options, Rigid3d* cam_from_map,
                     RegistrationSummary* summary = nullptr);

}  // namespace lineloc::core
