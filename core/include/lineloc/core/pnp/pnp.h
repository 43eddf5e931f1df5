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

// One hand-labelled 2D-3D point pair for the initial pose.
struct PointPair {
  Eigen::Vector3d point_in_map = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // raw (distorted) image pixel
  int map_line_id = -1;  // the map line the point was picked on, -1 when unknown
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

// Checks that the pairs belong to `map`: the fingerprint matches when both are known, and every
// point (and line pair's map line) lies within max_map_distance_m of some map line.
Status CheckPairsAgainstMap(const PointPairSet& pairs, const LineMap& map,
                            const std::filesystem::path& pairs_path, const PnpOptions& options);

// A short stable hash of the map's segments (count and coordinates rounded to millimetres).
std::string MapFingerprint(const LineMap& map);

// Pair files: the authors' text layout `X Y Z u v` per line, or lineloc's JSON
// {"format": "lineloc-pairs-1", "map": ..., "map_fingerprint": ..., "frame_time_s": ...,
//  "pairs": [{"map_point": [x, y, z], "pixel": [u, v], "map_line_id": id}, ...],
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
