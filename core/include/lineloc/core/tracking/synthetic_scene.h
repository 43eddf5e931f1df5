#pragma once

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/rigid3.h"
#include "lineloc/core/tracking/tracker.h"
#include "lineloc/core/trajectory.h"

#include <cstdint>
#include <vector>

namespace lineloc::core {

// Small synthetic tracking scenes with known answers, for tests and benchmarks (the full
// simulation protocol with clutter and VIO drift is `lineloc simulate`).

// A 6 x 6 x 3 m room centred on the origin (floor z = 0): its 12 edges plus seeded random
// rectangles (doors, posters) and diagonal strokes on the four walls.
LineMap MakeSyntheticRoomMap(std::uint32_t seed = 1, int rectangles_per_wall = 8);

// A 752 x 480 pinhole without distortion (EuRoC-like focal length).
Camera MakeSyntheticCamera();

// A camera looking along the body x axis (cam z = body x, cam x = -body y, cam y = -body z),
// offset by a few centimetres as an IMU-camera extrinsic would be.
Rigid3d MakeSyntheticBodyFromCam();

// map_from_body poses on a circle of `radius_m` around `center` at 20 Hz, the body yawing slowly
// so that the camera sweeps the walls.
Trajectory MakeSyntheticTrajectory(int frames, const Eigen::Vector3d& center, double radius_m,
                                   double start_time_s = 0.0);

// The projections (undistorted px) of every map line visible from cam_from_map (exact clipping)
// whose projection is at least min_length_px long, each endpoint moved by Gaussian noise of
// noise_px (seeded).
std::vector<Segment2d> ObserveMapLines(const LineMap& map, const Camera& camera,
                                       const Rigid3d& cam_from_map, double min_length_px,
                                       double noise_px, std::uint32_t seed);

// A tracking sequence: one frame per trajectory pose with the observed lines (ObserveMapLines,
// min 20 px) and a VIO prior whose relative motion drifts by a translation random walk of
// `drift_m` per frame (z at 0.3 of it) and a yaw of `drift_yaw_rad` per frame.
struct SyntheticSequenceOptions {
  double noise_px = 0.5;
  double min_length_px = 20.0;
  double drift_m = 0.0;
  double drift_yaw_rad = 0.0;
  bool with_prior = true;
  std::uint32_t seed = 5;
};
std::vector<FrameInput> MakeSyntheticFrames(const LineMap& map, const Camera& camera,
                                            const Rigid3d& body_from_cam,
                                            const Trajectory& map_from_body,
                                            const SyntheticSequenceOptions& options);

}  // namespace lineloc::core
