#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lineloc::render {

// Pinhole intrinsics in the OpenCV pixel convention: pixel (0, 0) is the centre of the top-left
// pixel, u right, v down; width x height pixels.
struct Intrinsics {
  double fx = 1, fy = 1, cx = 0, cy = 0;
  int width = 1, height = 1;
};

// THE mapping from the OpenCV camera frame (x right, y down, z forward, metres) to GL clip
// space. A point p_in_cam lands, after the perspective divide and the viewport transform of a
// viewport of any size, where the pinhole model puts it:
//   u = fx x / z + cx,  v = fy y / z + cy,
//   x_ndc = 2 (u + 0.5) / width - 1,  y_ndc = 1 - 2 (v + 0.5) / height,
//   z_ndc = -1 at z = near_m, +1 at z = far_m,  w_clip = z.
Eigen::Matrix4d GlClipFromCvCam(const Intrinsics& intrinsics, double near_m, double far_m);

// Intrinsics of a virtual camera with a vertical field of view over a viewport.
Intrinsics IntrinsicsFromFov(double vertical_fov_deg, int width, int height);

// cam_from_world (OpenCV axes) of a camera at `eye` looking at `target`, `up` pointing up.
Eigen::Isometry3d CvCamFromWorldLookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                       const Eigen::Vector3d& up);

// Everything a frame needs to place the 3D world on screen.
struct ViewCamera {
  Intrinsics intrinsics;
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();  // OpenCV axes
  double near_m = 0.05;
  double far_m = 1000.0;

  Eigen::Matrix4f ClipFromWorld() const;
};

// The view through a real camera: its own intrinsics and pose, so the 3D view overlays the
// (undistorted) image exactly, whatever the viewport size (keep the image's aspect ratio).
ViewCamera ThroughTheLensView(const Intrinsics& intrinsics,
                              const Eigen::Isometry3d& cam_from_world);

// Orbit / pan / zoom around a target in a z-up world (the EuRoC map convention).
class OrbitCamera {
 public:
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double distance_m = 10.0;
  double yaw_deg = -60.0;   // azimuth of the eye around +z, from +x
  double pitch_deg = 35.0;  // elevation of the eye above the target's horizontal plane
  double vertical_fov_deg = 50.0;

  // Mouse drags in pixels: rotate (0.3 deg/px), pan (the target moves with the cursor in the
  // target's plane), zoom (one wheel step = 10 % of the distance).
  void Rotate(double dx_px, double dy_px);
  void Pan(double dx_px, double dy_px, int viewport_height_px);
  void Zoom(double wheel_steps);
  // Looks straight down (+z up on screen is the world's +y).
  void SetTopDown();
  // Centres on an axis-aligned box and sets the distance so it fills the view.
  void Frame(const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max);

  Eigen::Vector3d Eye() const;
  ViewCamera View(int width, int height) const;
};

// Follows a camera: the eye sits `back_m` behind and `up_m` above it (world z), looking at a
// point one metre in front of it.
ViewCamera FollowView(const Eigen::Isometry3d& world_from_cam, double back_m, double up_m,
                      int width, int height, double vertical_fov_deg = 60.0);

}  // namespace lineloc::render
