#include "lineloc/core/camera.h"

#include "lineloc/core/limits.h"

#include <Eigen/LU>

#include <cmath>

namespace lineloc::core {

const char* DistortionModelName(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone:
      return "none";
    case DistortionModel::kRadTan:
      return "radial-tangential";
    case DistortionModel::kEquidistant:
      return "equidistant";
  }
  return "unknown";
}

bool Camera::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (width <= 0 || height <= 0) return fail("image size must be positive");
  if (width > limits::kMaxImageSide || height > limits::kMaxImageSide) {
    return fail("image size must be at most 16384 x 16384 pixels");
  }
  if (!(fx > 0) || !(fy > 0)) return fail("focal lengths fx, fy must be positive");
  if (!std::isfinite(cx) || !std::isfinite(cy)) return fail("principal point must be finite");
  for (double c : coeffs) {
    if (!std::isfinite(c)) return fail("distortion coefficients must be finite");
  }
  return true;
}

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

Eigen::Vector2d Camera::Distort(const Eigen::Vector2d& n) const {
  const double x = n.x(), y = n.y();
  switch (distortion) {
    case DistortionModel::kNone:
      return n;
    case DistortionModel::kRadTan: {
      const double k1 = coeffs[0], k2 = coeffs[1], p1 = coeffs[2], p2 = coeffs[3];
      const double r2 = x * x + y * y;
      const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
      return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
              y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
    }
    case DistortionModel::kEquidistant: {
      const double r = std::sqrt(x * x + y * y);
      if (r < 1e-12) return n;
      const double theta = std::atan(r);
      const double t2 = theta * theta;
      const double theta_d =
          theta * (1.0 + t2 * (coeffs[0] + t2 * (coeffs[1] + t2 * (coeffs[2] + t2 * coeffs[3]))));
      return n * (theta_d / r);
    }
  }
  return n;
}

// Gauss-Newton on Distort(n) = d with a numeric 2x2 Jacobian; converges in a few steps for the
// moderate distortion of real lenses (EuRoC: |k1| = 0.28).
Eigen::Vector2d Camera::Undistort(const Eigen::Vector2d& d) const {
  if (distortion == DistortionModel::kNone) return d;
  Eigen::Vector2d n = d;
  constexpr double kStep = 1e-7;
  for (int iter = 0; iter < 30; ++iter) {
    const Eigen::Vector2d r = Distort(n) - d;
    if (r.squaredNorm() < 1e-24) break;
    Eigen::Matrix2d j;
    j.col(0) = (Distort(n + Eigen::Vector2d(kStep, 0)) - Distort(n)) / kStep;
    j.col(1) = (Distort(n + Eigen::Vector2d(0, kStep)) - Distort(n)) / kStep;
    n -= j.inverse() * r;
  }
  return n;
}

Eigen::Vector2d Camera::PixelFromCam(const Eigen::Vector3d& p_in_cam) const {
  const Eigen::Vector2d d = Distort(p_in_cam.head<2>() / p_in_cam.z());
  return {fx * d.x() + cx, fy * d.y() + cy};
}

Eigen::Vector2d Camera::UndistortPixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d n = Undistort({(pixel.x() - cx) / fx, (pixel.y() - cy) / fy});
  return {fx * n.x() + cx, fy * n.y() + cy};
}

Eigen::Vector2d Camera::DistortPixel(const Eigen::Vector2d& undistorted_pixel) const {
  const Eigen::Vector2d d =
      Distort({(undistorted_pixel.x() - cx) / fx, (undistorted_pixel.y() - cy) / fy});
  return {fx * d.x() + cx, fy * d.y() + cy};
}

Eigen::Vector3d Camera::CamRayFromPixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d n = Undistort({(pixel.x() - cx) / fx, (pixel.y() - cy) / fy});
  return {n.x(), n.y(), 1.0};
}

}  // namespace lineloc::core
