#include "lineloc/core/rigid3.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>

namespace lineloc::core {

Rigid3d Rigid3d::FromMatrix(const Eigen::Matrix<double, 3, 4>& m) {
  return Rigid3d(OrthonormalizeRotation(m.leftCols<3>()), Eigen::Vector3d(m.col(3)));
}

Eigen::Matrix<double, 3, 4> Rigid3d::Matrix3x4() const {
  Eigen::Matrix<double, 3, 4> m;
  m.leftCols<3>() = RotationMatrix();
  m.col(3) = translation;
  return m;
}

Eigen::Matrix4d Rigid3d::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topRows<3>() = Matrix3x4();
  return m;
}

Eigen::Matrix3d OrthonormalizeRotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

double RotationDistanceDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double w = std::abs((a.conjugate() * b).normalized().w());
  return 2.0 * std::acos(std::min(1.0, w)) * kRadToDeg;
}

double TranslationDistance(const Rigid3d& a, const Rigid3d& b) {
  return (a.translation - b.translation).norm();
}

double RotationDistanceDeg(const Rigid3d& a, const Rigid3d& b) {
  return RotationDistanceDeg(a.rotation, b.rotation);
}

Eigen::Quaterniond QuaternionFromAxisAngle(const Eigen::Vector3d& axis_angle) {
  const double angle = axis_angle.norm();
  if (angle < 1e-12) {
    return Eigen::Quaterniond(1.0, 0.5 * axis_angle.x(), 0.5 * axis_angle.y(), 0.5 * axis_angle.z())
        .normalized();
  }
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis_angle / angle));
}

Eigen::Vector3d AxisAngleFromQuaternion(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  return 2.0 * std::atan2(s, q.w()) * q.vec() / s;
}

Rigid3d Interpolate(const Rigid3d& a, const Rigid3d& b, double t) {
  return Rigid3d(a.rotation.slerp(t, b.rotation), (1.0 - t) * a.translation + t * b.translation);
}

}  // namespace lineloc::core
