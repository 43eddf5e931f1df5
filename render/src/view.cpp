#include "lineloc/render/view.h"

#include <algorithm>
#include <cmath>

namespace lineloc::render {
namespace {
constexpr double kDegToRad = 0.017453292519943295;
}  // namespace

// Rows act on p_in_cam = (x, y, z, 1):
//   x_clip = (2 fx / W) x + (2 (cx + 0.5) / W - 1) z          -> x_ndc = 2 (u + 0.5) / W - 1
//   y_clip = -(2 fy / H) y + (1 - 2 (cy + 0.5) / H) z         -> y_ndc = 1 - 2 (v + 0.5) / H
//   z_clip = (f + n) / (f - n) z - 2 f n / (f - n)            -> z_ndc = -1 at n, +1 at f
//   w_clip = z
Eigen::Matrix4d GlClipFromCvCam(const Intrinsics& k, double near_m, double far_m) {
  const double w = k.width;
  const double h = k.height;
  Eigen::Matrix4d clip_from_cam = Eigen::Matrix4d::Zero();
  clip_from_cam(0, 0) = 2.0 * k.fx / w;
  clip_from_cam(0, 2) = 2.0 * (k.cx + 0.5) / w - 1.0;
  clip_from_cam(1, 1) = -2.0 * k.fy / h;
  clip_from_cam(1, 2) = 1.0 - 2.0 * (k.cy + 0.5) / h;
  clip_from_cam(2, 2) = (far_m + near_m) / (far_m - near_m);
  clip_from_cam(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  clip_from_cam(3, 2) = 1.0;
  return clip_from_cam;
}

Intrinsics IntrinsicsFromFov(double vertical_fov_deg, int width, int height) {
  Intrinsics k;
  k.width = std::max(width, 1);
  k.height = std::max(height, 1);
  k.fy = 0.5 * k.height / std::tan(0.5 * vertical_fov_deg * kDegToRad);
  k.fx = k.fy;
  k.cx = 0.5 * k.width - 0.5;
  k.cy = 0.5 * k.height - 0.5;
  return k;
}

// Rows of cam_from_world's rotation: right = forward x up, down = forward x right, forward.
Eigen::Isometry3d CvCamFromWorldLookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                       const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  Eigen::Vector3d right = forward.cross(up);
  if (right.norm() < 1e-9) right = forward.unitOrthogonal();
  right.normalize();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d cam_from_world_rotation;
  cam_from_world_rotation.row(0) = right;
  cam_from_world_rotation.row(1) = down;
  cam_from_world_rotation.row(2) = forward;
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();
  cam_from_world.linear() = cam_from_world_rotation;
  cam_from_world.translation() = -cam_from_world_rotation * eye;
  return cam_from_world;
}

Eigen::Matrix4f ViewCamera::ClipFromWorld() const {
  return (GlClipFromCvCam(intrinsics, near_m, far_m) * cam_from_world.matrix()).cast<float>();
}

ViewCamera ThroughTheLensView(const Intrinsics& intrinsics,
                              const Eigen::Isometry3d& cam_from_world) {
  ViewCamera view;
  view.intrinsics = intrinsics;
  view.cam_from_world = cam_from_world;
  view.near_m = 0.05;
  view.far_m = 200.0;
  return view;
}

void OrbitCamera::Rotate(double dx_px, double dy_px) {
  yaw_deg -= 0.3 * dx_px;
  pitch_deg = std::clamp(pitch_deg + 0.3 * dy_px, -89.9, 89.9);
}

void OrbitCamera::Pan(double dx_px, double dy_px, int viewport_height_px) {
  const ViewCamera view = View(viewport_height_px, std::max(viewport_height_px, 1));
  const double metres_per_px = distance_m / view.intrinsics.fy;
  const Eigen::Matrix3d world_from_cam_rotation = view.cam_from_world.linear().transpose();
  target -= world_from_cam_rotation * Eigen::Vector3d(dx_px, dy_px, 0.0) * metres_per_px;
}

void OrbitCamera::Zoom(double wheel_steps) {
  distance_m = std::clamp(distance_m * std::pow(0.9, wheel_steps), 0.05, 1e5);
}

void OrbitCamera::SetTopDown() {
  pitch_deg = 89.9;
  yaw_deg = -90.0;
}

void OrbitCamera::Frame(const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max) {
  target = 0.5 * (box_min + box_max);
  const double radius = std::max(0.5 * (box_max - box_min).norm(), 0.1);
  distance_m = radius / std::sin(0.5 * vertical_fov_deg * kDegToRad);
}

Eigen::Vector3d OrbitCamera::Eye() const {
  const double yaw = yaw_deg * kDegToRad;
  const double pitch = pitch_deg * kDegToRad;
  return target + distance_m * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw),
                                               std::cos(pitch) * std::sin(yaw), std::sin(pitch));
}

ViewCamera OrbitCamera::View(int width, int height) const {
  ViewCamera view;
  view.intrinsics = IntrinsicsFromFov(vertical_fov_deg, width, height);
  // Near the poles the world's y axis serves as "up" so top-down views stay defined.
  const Eigen::Vector3d up = std::abs(pitch_deg) > 89.0
                                 ? Eigen::Vector3d(std::cos(yaw_deg * kDegToRad + M_PI),
                                                   std::sin(yaw_deg * kDegToRad + M_PI), 0.0)
                                 : Eigen::Vector3d::UnitZ();
  view.cam_from_world = CvCamFromWorldLookAt(Eye(), target, up);
  view.near_m = std::max(distance_m * 1e-3, 1e-3);
  view.far_m = distance_m * 100.0 + 100.0;
  return view;
}

ViewCamera FollowView(const Eigen::Isometry3d& world_from_cam, double back_m, double up_m,
                      int width, int height, double vertical_fov_deg) {
  const Eigen::Vector3d centre = world_from_cam.translation();
  const Eigen::Vector3d forward = world_from_cam.linear().col(2);
  Eigen::Vector3d flat_forward(forward.x(), forward.y(), 0.0);
  if (flat_forward.norm() < 1e-6) flat_forward = Eigen::Vector3d::UnitX();
  flat_forward.normalize();
  const Eigen::Vector3d eye = centre - back_m * flat_forward + up_m * Eigen::Vector3d::UnitZ();
  ViewCamera view;
  view.intrinsics = IntrinsicsFromFov(vertical_fov_deg, width, height);
  view.cam_from_world = CvCamFromWorldLookAt(eye, centre + forward, Eigen::Vector3d::UnitZ());
  view.near_m = 0.02;
  view.far_m = 500.0;
  return view;
}

}  // namespace lineloc::render
