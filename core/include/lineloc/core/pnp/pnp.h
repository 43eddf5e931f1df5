#pragma once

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

// A set of pairs as labelled on one frame of one map.
struct PointPairSet {
  std::vector<PointPair> pairs;
  std::string map_name;         // file name of the line map the points were picked on
  std::string map_fingerprint;  // MapFingerprint() of that map; empty when unknown
  double frame_time_s = -1.0;   // image time, -1 when unknown
};

struct PnpOptions {
  int min_pairs = 4;                 // EPnP needs 4; 6 or more are recommended
  bool refine = true;                // Levenberg-Marquardt refinement after EPnP
  double max_rms_px = 8.0;           // a solution reprojecting worse than this is an error
  double max_map_distance_m = 0.10;  // a point farther than this from every map line is an error

  void VisitFields(FieldVisitor* v);
  bool IsValid(std::string* error) const;
};

struct PnpSummary {
  int num_pairs = 0;
  double rms_px_epnp = 0.0;
  double rms_px_refined = 0.0;
  std::vector<double> errors_px;  // per pair, after refinement
  Eigen::Vector3d camera_center_in_map = Eigen::Vector3d::Zero();
  std::string termination;  // why it stopped / failed

  std::string BriefReport() const;
};

// EPnP on the pairs, then (optionally) iterative refinement; the camera model's distortion is
// honoured. Fails with a message naming the worst pair when the reprojection error is too large.
Status SolvePnp(const PointPairSet& pairs, const Camera& camera, const PnpOptions& options,
                Rigid3d* cam_from_map, PnpSummary* summary);

// Checks that the pairs belong to `map`: the fingerprint matches when both are known, and every
// point lies within max_map_distance_m of some map line.
Status CheckPairsAgainstMap(const PointPairSet& pairs, const LineMap& map,
                            const std::filesystem::path& pairs_path, const PnpOptions& options);

// A short stable hash of the map's segments (count and rounded coordinates).
std::string MapFingerprint(const LineMap& map);

// Pair files: the authors' text layout `X Y Z u v` per line, or lineloc's JSON
// {"format": "lineloc-pairs-1", "map": ..., "map_fingerprint": ..., "frame_time_s": ...,
//  "pairs": [{"map_point": [x, y, z], "pixel": [u, v], "map_line_id": id}, ...]}.
// The layout is chosen by the extension (.json) or content.
Status ReadPointPairs(const std::filesystem::path& path, PointPairSet* pairs);
// Always JSON; written atomically (write, then rename).
Status WritePointPairs(const std::filesystem::path& path, const PointPairSet& pairs);

}  // namespace lineloc::core
