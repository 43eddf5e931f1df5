#pragma once

#include "lineloc/core/rigid3.h"

#include <optional>
#include <string>
#include <vector>

namespace lineloc::core {

// pose = target_from_source at time_s (seconds).
struct StampedPose {
  double time_s = 0.0;
  Rigid3d pose;
};

// A time-sorted sequence of poses target_from_source, e.g. map_from_body.
struct Trajectory {
  std::string target_frame = "map";
  std::string source_frame = "body";
  std::vector<StampedPose> poses;

  size_t size() const { return poses.size(); }
  bool empty() const { return poses.empty(); }
  double StartTime() const { return poses.empty() ? 0.0 : poses.front().time_s; }
  double EndTime() const { return poses.empty() ? 0.0 : poses.back().time_s; }
  double Duration() const { return EndTime() - StartTime(); }
  double PathLength() const;
  // The last pose at or before t (what the original code used), if it lies within max_gap_s.
  std::optional<Rigid3d> AtOrBefore(double t, double max_gap_s = 0.1) const;
  // Interpolated pose at t; nullopt outside [start, end] or across a gap longer than max_gap_s.
  std::optional<Rigid3d> Interpolated(double t, double max_gap_s = 0.1) const;
  // Index of the pose closest in time to t, or -1 when none lies within tolerance_s.
  int NearestIndex(double t, double tolerance_s) const;
  // Every pose pre-multiplied by a_from_target, and post-multiplied by source_from_b.
  Trajectory Transformed(const Rigid3d& a_from_target, const Rigid3d& source_from_b,
                         const std::string& new_target, const std::string& new_source) const;
};

}  // namespace lineloc::core
