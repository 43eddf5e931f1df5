#include "lineloc/core/tracking/synthetic_scene.h"

#include "lineloc/core/tracking/visibility.h"

#include <cmath>
#include <random>

namespace lineloc::core {
namespace {

constexpr double kHalfWidth = 3.0;
constexpr double kHeight = 3.0;

// A point on wall `wall` (0: x = +3, 1: y = +3, 2: x = -3, 3: y = -3) at horizontal coordinate
// s in [-3, 3] along the wall and height h.
Eigen::Vector3d WallPoint(int wall, double s, double h) {
  switch (wall) {
    case 0:
      return {kHalfWidth, s, h};
    case 1:
      return {-s, kHalfWidth, h};
    case 2:
      return {-kHalfWidth, -s, h};
    default:
      return {s, -kHalfWidth, h};
  }
}

}  // namespace

LineMap MakeSyntheticRoomMap(std::uint32_t seed, int rectangles_per_wall) {
  LineMap map;
  const double w = kHalfWidth;
  const Eigen::Vector3d corners[4] = {{w, -w, 0}, {w, w, 0}, {-w, w, 0}, {-w, -w, 0}};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& a = corners[i];
    const Eigen::Vector3d& b = corners[(i + 1) % 4];
    map.segments.push_back({a, b});
    map.segments.push_back(
        {a + Eigen::Vector3d(0, 0, kHeight), b + Eigen::Vector3d(0, 0, kHeight)});
    map.segments.push_back({a, a + Eigen::Vector3d(0, 0, kHeight)});
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> along(-2.6, 2.0), height(0.2, 2.0), size(0.3, 0.9);
  for (int wall = 0; wall < 4; ++wall) {
    for (int r = 0; r < rectangles_per_wall; ++r) {
      const double s0 = along(rng), h0 = height(rng);
      const double s1 = s0 + size(rng), h1 = std::min(kHeight - 0.05, h0 + size(rng));
      const Eigen::Vector3d p00 = WallPoint(wall, s0, h0), p10 = WallPoint(wall, s1, h0);
      const Eigen::Vector3d p01 = WallPoint(wall, s0, h1), p11 = WallPoint(wall, s1, h1);
      map.segments.push_back({p00, p10});
      map.segments.push_back({p01, p11});
      map.segments.push_back({p00, p01});
      map.segments.push_back({p10, p11});
      if (r % 3 == 0) map.segments.push_back({p00, p11});  // a diagonal stroke
    }
  }
  return map;
}

Camera MakeSyntheticCamera() {
  Camera camera;
  camera.width = 752;
  camera.height = 480;
  camera.fx = 458.654;
  camera.fy = 457.296;
  camera.cx = 367.215;
  camera.cy = 248.375;
  return camera;
}

Rigid3d MakeSyntheticBodyFromCam() {
  Eigen::Matrix3d body_from_cam_rotation;
  body_from_cam_rotation << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return Rigid3d(body_from_cam_rotation, Eigen::Vector3d(0.02, -0.06, 0.01));
}

Trajectory MakeSyntheticTrajectory(int frames, const Eigen::Vector3d& center, double radius_m,
                                   double start_time_s) {
  Trajectory trajectory;
  trajectory.target_frame = "map";
  trajectory.source_frame = "body";
  for (int i = 0; i < frames; ++i) {
    const double t = start_time_s + 0.05 * i;
    const double phase = 0.25 * (t - start_time_s);  // rad/s around the circle
    const Eigen::Vector3d position =
        center + Eigen::Vector3d(radius_m * std::cos(phase), radius_m * std::sin(phase),
                                 0.1 * std::sin(2.0 * phase));
    const double yaw = 0.4 * (t - start_time_s) + 0.3 * std::sin(phase);
    const Eigen::Quaterniond rotation =
        QuaternionFromAxisAngle(Eigen::Vector3d(0, 0, yaw)) *
        QuaternionFromAxisAngle(Eigen::Vector3d(0.03 * std::sin(3 * phase), 0.05, 0));
    trajectory.poses.push_back({t, Rigid3d(rotation, position)});
  }
  return trajectory;
}

std::vector<Segment2d> ObserveMapLines(const LineMap& map, const Camera& camera,
                                       const Rigid3d& cam_from_map, double min_length_px,
                                       double noise_px, std::uint32_t seed) {
  VisibilityOptions options;
  options.min_projected_length_px = min_length_px;
  std::vector<VisibleLine> visible;
  ComputeVisibleLines(map, camera, cam_from_map, options, &visible);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Segment2d> lines;
  for (const VisibleLine& line : visible) {
    if (line.state == VisibleLine::kCulled) continue;
    Segment2d observed = line.projected;
    if (noise_px > 0) {
      observed.p1 += noise_px * Eigen::Vector2d(noise(rng), noise(rng));
      observed.p2 += noise_px * Eigen::Vector2d(noise(rng), noise(rng));
    }
    lines.push_back(observed);
  }
  return lines;
}

std::vector<FrameInput> MakeSyntheticFrames(const LineMap& map, const Camera& camera,
                                            const Rigid3d& body_from_cam,
                                            const Trajectory& map_from_body,
                                            const SyntheticSequenceOptions& options) {
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Rigid3d cam_from_body = body_from_cam.Inverse();
  Rigid3d vio_from_map;  // the drift, accumulated
  std::vector<FrameInput> frames;
  for (size_t k = 0; k < map_from_body.size(); ++k) {
    const StampedPose& pose = map_from_body.poses[k];
    FrameInput frame;
    frame.time_s = pose.time_s;
    frame.lines =
        ObserveMapLines(map, camera, cam_from_body * pose.pose.Inverse(), options.min_length_px,
                        options.noise_px, options.seed * 7919u + static_cast<std::uint32_t>(k));
    if (k > 0) {
      const Eigen::Vector3d step(normal(rng), normal(rng), 0.3 * normal(rng));
      vio_from_map =
          Rigid3d(QuaternionFromAxisAngle({0, 0, options.drift_yaw_rad}), options.drift_m * step) *
          vio_from_map;
    }
    if (options.with_prior) frame.prior_map_from_body = vio_from_map * pose.pose;
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace lineloc::core
