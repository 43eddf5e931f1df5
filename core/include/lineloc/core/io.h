#pragma once

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/status.h"
#include "lineloc/core/trajectory.h"

#include <filesystem>
#include <functional>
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

// EuRoC csv written the way evo's `evo_traj euroc` reads it: a `# <source> in <target>` line, the
// EuRoC column header `#timestamp [ns],p_RS_R_x [m],...,q_RS_z []`, then
// `timestamp_ns,px,py,pz,qw,qx,qy,qz` per pose. Read back by ReadEurocGroundTruth (frames kept).
Status WriteEurocTrajectory(const std::filesystem::path& path, const Trajectory& trajectory);

// KITTI odometry poses: 12 numbers per line, the row-major 3x4 matrix [R | t] of
// target_from_source, no timestamps and no header (what evo's `evo_traj kitti` reads). Reading
// stamps pose i with time i seconds (KITTI keeps times in a separate file); R must be a rotation
// (|R^T R - I| < 1e-4).
Status ReadKittiTrajectory(const std::filesystem::path& path, Trajectory* trajectory);
Status WriteKittiTrajectory(const std::filesystem::path& path, const Trajectory& trajectory);

// Trajectory file formats, by name: "tum", "euroc", "kitti".
enum class TrajectoryFormat { kTum, kEuroc, kKitti };
const char* TrajectoryFormatName(TrajectoryFormat format);
bool ParseTrajectoryFormat(const std::string& name, TrajectoryFormat* format);
Status WriteTrajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                       TrajectoryFormat format);

// Any of the above, chosen by content: commas and nanosecond stamps mean EuRoC csv, 12 numbers
// per line KITTI, else TUM.
Status ReadTrajectory(const std::filesystem::path& path, Trajectory* trajectory);

// Atomic write (core/src/atomic_io.cpp): a fresh `path.tmp.<pid>.<n>`, fsync, rename over
// `path`; on failure the temp file is removed and the old `path` kept. Errors: Status::IoError.
Status WriteFileAtomic(const std::filesystem::path& path, const std::string& content);
// A multi-file output into a new or empty `dir`: ReplaceFolder (output.h) with no marker, so an
// existing folder with anything in it is refused, never deleted.
Status WriteFolderAtomic(const std::filesystem::path& dir,
                         const std::function<Status(const std::filesystem::path& tmp)>& write);
Status ReadFileToString(const std::filesystem::path& path, std::string* content);

}  // namespace lineloc::core
