#pragma once

// The initial pose from hand-labelled 2D-3D pairs: point pairs (a map point and its pixel) and
// line pairs (a map line and a segment drawn along its image), solved jointly.
//
//   point pair i:  r_i = pi(K (R X_i + t)) - u_i                       (2 residuals, px)
//   line pair j:   r_jk = l_j . pi(K (R P_jk + t)), k = both map ends  (2 residuals, px)
//
// with pi the pinhole of undistorted pixels, u_i the undistorted pixel and l_j = (a, b, c),
// a^2 + b^2 = 1, the undistorted image line through the drawn segment: the tracker's
// point-to-line residual (PoseResiduals), so a start needs no endpoint to be clicked exactly.

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/options.h"
#include "lineloc/core/rigid3.h"
#include "lineloc/core/status.h"

#include <filesystem>
#include <string>
#include <vector>

namespace lineloc::core {

// Where a point pair's 3D point was picked: on a map line (an end, or a point along it), or a
// point of the point cloud the map was made from (anywhere in the map's box, on no line).
enum class PairSource { kMapLine, kCloud };
inline constexpr EnumName<PairSource> kPairSourceNames[] = {{PairSource::kMapLine, "map_line"},
                                                            {PairSource::kCloud, "cloud"}};

// One hand-labelled 2D-3D point pair for the initial pose.
struct PointPair {
  Eigen::Vector3d point_in_map = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // raw (distorted) image pixel
  int map_line_id = -1;  // the map line the point was picked on, -1 when unknown (and cloud)
  PairSource source = PairSource::kMapLine;
};

// One hand-labelled line pair: a map line and a segment drawn along its image. The segment's
// ends need not be the images of the map line's ends.
struct LinePair {
  Segment3d line_in_map;
  Segment2d segment;  // raw (distorted) image pixels of the drawn segment's ends
  int map_line_id = -1;
};

// A set of pairs as labelled on one frame of one map. Pair numbers (messages, per-pair errors,
// inlier flags) run over the point pairs first, then the line pairs.
struct PointPairSet {
  std::vector<PointPair> pairs;
  std::vector<LinePair> line_pairs;
  std::string map_name;         // path (or file name) of the line map the pairs were made on
  std::string map_fingerprint;  // MapFingerprint() of that map; empty when unknown
  double frame_time_s = -1.0;   // image time, -1 when unknown

  int size() const { return static_cast<int>(pairs.size() + line_pairs.size()); }
  bool empty() const { return pairs.empty() && line_pairs.empty(); }
};

struct PnpOptions {
  // Fewest pairs (points + lines) accepted. Points alone need 4 (EPnP); 3 line pairs, or lines
  // and points together giving 6 residuals, are enough for the multi-start solver.
  int min_pairs = 3;
  bool refine = true;                // joint Levenberg-Marquardt refinement after the start
  double max_rms_px = 8.0;           // a solution reprojecting worse than this is an error
  double max_map_distance_m = 0.10;  // a point farther than this from every map line is an error
  // A cloud point (PairSource::kCloud) lies on no map line; it must lie within the map's bounding
  // box grown by this much (the cloud covers surfaces beyond the outermost extracted lines).
  double max_cloud_outside_m = 1.0;
  int ransac_min_pairs = 6;          // from this many pairs on, RANSAC flags outliers
  double inlier_threshold_px = 6.0;  // a pair whose error exceeds this is an outlier
  int multi_start_rotations = 600;   // rotation samples of the multi-start solver (line pairs)
  // Verification against the frame's detected lines (VerifyPoseWithLines).
  double verify_sample_spacing_px = 8.0;  // samples along each projected map line
  double verify_max_distance_px = 5.0;    // a sample this near a detected line supports it
  double verify_max_angle_deg = 6.0;      // ... of about the same direction
  double verify_min_line_px = 30.0;       // shorter projected map lines are not counted
  // The map has lines the image cannot show (occluded, too faint), so the ratio is low even at
  // the true pose (EuRoC V1_01 frame 0: 16 of 59 lines at the ground truth, 6 at 2 degrees off).
  double verify_min_supported_ratio = 0.15;  // of the visible map lines, to verify the pose
  int verify_min_supported_lines = 10;
  // Polish (PolishPoseWithLines): the labelled pose refined against all of the frame's detected
  // lines, the labelled pairs kept in the cost; accepted only when the result is supported.
  bool polish = true;
  // First registration's coarse stage (directional chamfer alignment to the detected lines, no
  // rotation search): it needs no correspondences, so a start a degree or two off is drawn into
  // the image's basin before lines are matched.
  bool polish_chamfer = true;
  int polish_rounds = 3;                   // then rounds of (visibility, matching, joint solve)
  double polish_max_distance_px = 25.0;    // first round's distance gate (d_s + d_e), px
  double polish_max_angle_deg = 10.0;      // first round's angle gate, degrees
  double polish_gate_shrink = 0.8;         // both gates multiplied by this after every round
  int polish_min_matches = 10;             // fewer matched lines: no polish
  int polish_max_matches = 40;             // matched lines kept per round, largest overlap first
  double polish_huber_px = 3.0;            // Huber width of every residual, px
  double polish_max_rotation_deg = 3.0;    // a polish that turns the pose farther is refused
  double polish_max_translation_m = 0.25;  // ... or moves the camera farther

  void VisitFields(FieldVisitor* v);
  bool IsValid(std::string* error) const;
};

enum class PnpStart {
  kEpnp,        // EPnP on all point pairs
  kRansac,      // the best EPnP of 4-point subsets by inlier count
  kMultiStart,  // Levenberg-Marquardt from sampled rotations (translation solved linearly)
};
const char* PnpStartName(PnpStart start);

enum class PnpDegeneracy {
  kNone,
  kCollinear,       // the labelled 3D points (and line ends) lie nearly on one line
  kPlanarFrontal,   // nearly on one plane seen nearly head-on: depth trades with rotation
  kIllConditioned,  // the pose Hessian is nearly singular (e.g. parallel line pairs only)
  kAmbiguous,       // several distinct poses fit the pairs about equally well
};
const char* PnpDegeneracyName(PnpDegeneracy degeneracy);

enum class PnpTermination { kConverged, kTooFewPairs, kNoSolution, kTooLargeError, kTooFewInliers };
const char* PnpTerminationName(PnpTermination termination);

struct PnpSummary {
  int num_pairs = 0;  // points + lines
  int num_point_pairs = 0;
  int num_line_pairs = 0;
  PnpStart start = PnpStart::kEpnp;
  double rms_px_start = 0.0;    // all pairs at the start pose
  double rms_px_refined = 0.0;  // inliers at the solution
  // Per pair (points, then lines) at the solution: the raw-pixel reprojection error of a point,
  // the RMS distance (undistorted px) of a line pair's two projected map ends to its line.
  std::vector<double> errors_px;
  std::vector<bool> inliers;  // error <= inlier_threshold_px (all true below ransac_min_pairs)
  int num_inliers = 0;
  PnpDegeneracy degeneracy = PnpDegeneracy::kNone;
  std::string degeneracy_detail;      // what was measured, for the user
  double hessian_condition = 0.0;     // of the scaled 6x6 Gauss-Newton matrix at the solution
  std::vector<Rigid3d> alternatives;  // other cam_from_map that fit (kAmbiguous), best first
  Eigen::Vector3d camera_center_in_map = Eigen::Vector3d::Zero();
  PnpTermination termination = PnpTermination::kNoSolution;
  std::string message;  // why it stopped / failed, for the user

  double InlierRatio() const { return num_pairs > 0 ? double(num_inliers) / num_pairs : 0.0; }
  std::string BriefReport() const;
};

// Solves cam_from_map from the pairs: a start (EPnP, RANSAC over 4-point subsets from
// ransac_min_pairs pairs on, or the multi-start solver when line pairs are present), then the
// joint refinement on the inliers; the camera model's distortion is honoured. Fails with a
// message naming the worst pair when the reprojection error is too large. Degeneracy is a
// warning in the summary, not an error.
Status SolvePnp(const PointPairSet& pairs, const Camera& camera, const PnpOptions& options,
                Rigid3d* cam_from_map, PnpSummary* summary);

// How well a pose explains a frame's detected lines (undistorted px): a visible map line (clipped
// to the image, at least verify_min_line_px long) is supported when half of its samples lie within
// verify_max_distance_px of a detected segment of about its direction.
struct PoseVerification {
  int visible_lines = 0;
  int supported_lines = 0;
  double supported_ratio = 0.0;  // supported / visible
  double rms_px = 0.0;           // RMS distance of the supporting samples
  bool verified = false;         // ratio and count reach the options' minimums

  std::string BriefReport() const;
};
PoseVerification VerifyPoseWithLines(const LineMap& map, const Camera& camera,
                                     const std::vector<Segment2d>& lines,
                                     const Rigid3d& cam_from_map, const PnpOptions& options);

// One detected line matched in the polish's last round, and its residual (RMS distance of the
// projected map ends to the detected line, undistorted px) before and after.
struct PolishedLine {
  int map_id = -1;
  int line2d_index = -1;
  double before_px = 0.0;
  double after_px = 0.0;
};

// What PolishPoseWithLines did. `cam_from_map` is the polished pose (the start when refused).
struct PnpPolish {
  bool attempted = false;  // options.polish, and detected lines were given
  bool accepted = false;
  Rigid3d cam_from_map;
  int rounds = 0;   // rounds run
  int matches = 0;  // matched detected lines of the last round
  double lines_rms_px_before = 0.0, lines_rms_px_after = 0.0;  // of those matches
  double pairs_rms_px_before = 0.0, pairs_rms_px_after = 0.0;  // of the labelled pairs
  std::vector<double> pair_errors_px;  // per labelled pair at the polished pose (as errors_px)
  std::vector<PolishedLine> lines;
  PoseVerification before, after;
  double rotation_deg = 0.0, translation_m = 0.0;  // the polish's move
  std::string message;                             // accepted, or why refused

  std::string BriefReport() const;
};

// Polishes a labelled pose `start` (SolvePnp's, with `summary` its inlier flags) against all of
// the frame's detected lines (undistorted px): the chamfer alignment (polish_chamfer), then
// rounds of the tracker's visibility and matcher at
// gates shrinking by polish_gate_shrink, each a joint robust Levenberg-Marquardt on the matched
// lines' point-to-line residuals and the inlier pairs' residuals (a few labelled pairs alone
// leave the pose loose: 3 line pairs give 6 residuals for 6 unknowns). Accepted only when the
// polished pose verifies (VerifyPoseWithLines) with no fewer supported map lines than the start,
// every inlier pair stays within inlier_threshold_px, and the move stays within
// polish_max_rotation_deg / polish_max_translation_m.
PnpPolish PolishPoseWithLines(const PointPairSet& pairs, const PnpSummary& summary,
                              const LineMap& map, const Camera& camera,
                              const std::vector<Segment2d>& lines, const Rigid3d& start,
                              const PnpOptions& options);

// Checks that the pairs belong to `map`: the fingerprint matches when both are known, every
// map-line point (and line pair's map line) lies within max_map_distance_m of some map line, and
// every cloud point is finite and within max_cloud_outside_m of the map's bounding box.
Status CheckPairsAgainstMap(const PointPairSet& pairs, const LineMap& map,
                            const std::filesystem::path& pairs_path, const PnpOptions& options);

// A short stable hash of the map's segments (count and coordinates rounded to millimetres).
std::string MapFingerprint(const LineMap& map);

// Pair files: the authors' text layout `X Y Z u v` per line, or lineloc's JSON
// {"format": "lineloc-pairs-1", "map": ..., "map_fingerprint": ..., "frame_time_s": ...,
//  "pairs": [{"map_point": [x, y, z], "pixel": [u, v], "map_line_id": id,
//             "source": "map_line" | "cloud"}, ...],   ("source" optional: map_line)
//  "line_pairs": [{"map_line": [[x, y, z], [x, y, z]], "segment": [[u, v], [u, v]],
//                  "map_line_id": id}, ...]}   (pixels raw; "line_pairs" optional).
// The layout is chosen by the extension (.json) or content.
Status ReadPointPairs(const std::filesystem::path& path, PointPairSet* pairs);
// Always JSON; written atomically (write, then rename).
Status WritePointPairs(const std::filesystem::path& path, const PointPairSet& pairs);
// The JSON text WritePointPairs writes, and its parser (`origin` names the source in errors).
std::string PointPairsToJson(const PointPairSet& pairs);
Status PointPairsFromJson(const std::string& text, const std::filesystem::path& origin,
                          PointPairSet* pairs);

}  // namespace lineloc::core
