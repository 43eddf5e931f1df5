#pragma once

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/status.h"
#include "lineloc/core/trajectory.h"

#include <filesystem>
#include <string>
#include <vector>

namespace lineloc::core {

// All readers report bad input as "file:line: what was expected" and never abort.
// All writers write to a temporary file beside the target and rename it (atomic replace).

// The paper's line_3d.txt: one segment per line, `x1 y1 z1 x2 y2 z2` in metres.
Status ReadLineMap(const std::filesystem::path& path, LineMap* map);
Status WriteLineMap(const std::filesystem::path& path, const LineMap& map);

// 2D lines of one frame: `x1 y1 x2 y2` per line, undistorted pixels (the AFM output layout).
// An empty file is a frame with no lines (not an error).
Status ReadLines2d(const std::filesystem::path& path, std::vector<Segment2d>* lines);
Status WriteLines2d(const std::filesystem::path& path, const std::vector<Segment2d>& lines);

// TUM: `t tx ty tz qx qy qz qw` (seconds), '#' comments. The header written is
// `# <source> in <target>: timestamp(s) tx ty tz qx qy qz qw`; reading recovers the frames from it.
Status ReadTumTrajectory(const std::filesystem::path& path, Trajectory* trajectory);
Status WriteTumTrajectory(const std::filesystem::path& path, const Trajectory& trajectory);

// EuRoC state_groundtruth_estimate0/data.csv and the OpenVINS (vicon2gt) layout:
// `timestamp[ns], px, py, pz, qw, qx, qy, qz, ...` (>= 8 columns). Result: body in world.
Status ReadEurocGroundTruth(const std::filesystem::path& path, Trajectory* trajectory);

// Either of the above, chosen by content: commas and nanosecond stamps mean EuRoC csv.
Status ReadTrajectory(const std::filesystem::path& path, Trajectory* trajectory);

// Atomic text write: `path.tmp` then rename.
Status WriteFileAtomic(const std::filesystem::path& path, const std::string& content);
Status ReadFileToString(const std::filesystem::path& path, std::string* content);

}  // namespace lineloc::core
