#pragma once

#include <Eigen/Core>

#include <array>
#include <string>

namespace lineloc::core {

enum class DistortionModel {
  kNone,
  kRadTan,       // OpenCV / Kalibr radial-tangential: k1 k2 p1 p2
  kEquidistant,  // Kalibr equidistant (Kannala-Brandt): k1 k2 k3 k4
};
const char* DistortionModelName(DistortionModel model);

// A pinhole camera with optional lens distortion, OpenCV convention: x right, y down, z forward.
//
// Pixel spaces: "distorted" pixels are what the sensor records; "undistorted" pixels are the
// ideal pinhole image with the same K. The tracker works in undistorted pixels throughout.
struct Camera {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  DistortionModel distortion = DistortionModel::kNone;
  std::array<double, 4> coeffs = {0, 0, 0, 0};

  bool IsValid(std::string* error) const;
  Eigen::Matrix3d K() const;

  // Undistorted pixel of a point in the camera frame; z must be positive.
  Eigen::Vector2d UndistortedPixelFromCam(const Eigen::Vector3d& p_in_cam) const {
    return {fx * p_in_cam.x() / p_in_cam.z() + cx, fy * p_in_cam.y() / p_in_cam.z() + cy};
  }
  // Distorted (raw image) pixel of a point in the camera frame; z must be positive.
  Eigen::Vector2d PixelFromCam(const Eigen::Vector3d& p_in_cam) const;

  // Normalised coordinates (x/z, y/z) <-> distorted normalised coordinates.
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalized) const;
  Eigen::Vector2d Undistort(const Eigen::Vector2d& distorted_normalized) const;

  // Raw pixel -> undistorted pixel (same K), by iterative inversion of the distortion.
  Eigen::Vector2d UndistortPixel(const Eigen::Vector2d& pixel) const;
  // Undistorted pixel -> raw pixel.
  Eigen::Vector2d DistortPixel(const Eigen::Vector2d& undistorted_pixel) const;
  // Raw pixel -> ray in the camera frame with z = 1.
  Eigen::Vector3d CamRayFromPixel(const Eigen::Vector2d& pixel) const;
  // Undistorted pixel -> ray in the camera frame with z = 1.
  Eigen::Vector3d CamRayFromUndistortedPixel(const Eigen::Vector2d& pixel) const {
    return {(pixel.x() - cx) / fx, (pixel.y() - cy) / fy, 1.0};
  }
  bool InImage(const Eigen::Vector2d& pixel, double margin = 0.0) const {
    return pixel.x() >= -margin && pixel.y() >= -margin && pixel.x() <= width + margin &&
           pixel.y() <= height + margin;
  }
};

}  // namespace lineloc::core
