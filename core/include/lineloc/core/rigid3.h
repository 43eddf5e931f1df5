#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lineloc::core {

// A rigid transform target_from_source: p_in_target = rotation * p_in_source + translation.
// Variables name both frames: cam_from_map, map_from_body, body_from_cam.
struct Rigid3d {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3d() = default;
  Rigid3d(const Eigen::Quaterniond& r, const Eigen::Vector3d& t)
      : rotation(r.normalized()), translation(t) {}
  Rigid3d(const Eigen::Matrix3d& r, const Eigen::Vector3d& t)
      : rotation(Eigen::Quaterniond(r).normalized()), translation(t) {}

  static Rigid3d Identity() { return Rigid3d(); }
  // From a 4x4 or 3x4 matrix [R | t]; R is orthonormalised (SVD) first.
  static Rigid3d FromMatrix(const Eigen::Matrix<double, 3, 4>& m);

  Eigen::Vector3d operator*(const Eigen::Vector3d& p_in_source) const {
    return rotation * p_in_source + translation;
  }
  // (a_from_b * b_from_c) = a_from_c.
  Rigid3d operator*(const Rigid3d& b_from_c) const {
    return Rigid3d(rotation * b_from_c.rotation, rotation * b_from_c.translation + translation);
  }
  Rigid3d Inverse() const {
    const Eigen::Quaterniond inv = rotation.conjugate();
    return Rigid3d(inv, -(inv * translation));
  }
  Eigen::Matrix3d RotationMatrix() const { return rotation.toRotationMatrix(); }
  Eigen::Matrix<double, 3, 4> Matrix3x4() const;
  Eigen::Matrix4d Matrix() const;
};

// Nearest rotation matrix (Frobenius), for hand-typed matrices such as initialRotation.
Eigen::Matrix3d OrthonormalizeRotation(const Eigen::Matrix3d& m);

// Angle of the relative rotation, degrees, in [0, 180].
double RotationDistanceDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);
// Translation distance, metres, and rotation distance, degrees, between two poses of one frame.
double TranslationDistance(const Rigid3d& a, const Rigid3d& b);
double RotationDistanceDeg(const Rigid3d& a, const Rigid3d& b);

// exp/log of SO(3) with the axis-angle vector in radians.
Eigen::Quaterniond QuaternionFromAxisAngle(const Eigen::Vector3d& axis_angle);
Eigen::Vector3d AxisAngleFromQuaternion(const Eigen::Quaterniond& q);

// Linear interpolation of translation, slerp of rotation; t in [0, 1].
Rigid3d Interpolate(const Rigid3d& a, const Rigid3d& b, double t);

constexpr double kDegToRad = 0.017453292519943295;
constexpr double kRadToDeg = 57.29577951308232;

}  // namespace lineloc::core
