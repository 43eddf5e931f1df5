#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/rigid3.h"

#include "euroc_camera.h"
#include <gtest/gtest.h>

namespace lineloc::core {
namespace {

TEST(Rigid3d, ComposeAndInverse) {
  const Rigid3d a_from_b(QuaternionFromAxisAngle({0.1, -0.2, 0.3}), Eigen::Vector3d(1, 2, 3));
  const Rigid3d b_from_c(QuaternionFromAxisAngle({-0.4, 0.1, 0.05}), Eigen::Vector3d(-1, 0.5, 2));
  const Eigen::Vector3d p_in_c(0.3, -0.7, 1.1);
  EXPECT_TRUE(((a_from_b * b_from_c) * p_in_c).isApprox(a_from_b * (b_from_c * p_in_c), 1e-12));
  const Rigid3d identity = a_from_b * a_from_b.Inverse();
  EXPECT_LT(identity.translation.norm(), 1e-12);
  EXPECT_LT(RotationDistanceDeg(identity.rotation, Eigen::Quaterniond::Identity()), 1e-9);
}

TEST(Rigid3d, AxisAngleRoundTrip) {
  const Eigen::Vector3d w(0.3, -1.2, 0.7);
  EXPECT_TRUE(AxisAngleFromQuaternion(QuaternionFromAxisAngle(w)).isApprox(w, 1e-12));
  EXPECT_NEAR(
      RotationDistanceDeg(QuaternionFromAxisAngle({0, 0, 0.1}), Eigen::Quaterniond::Identity()),
      0.1 * kRadToDeg, 1e-9);
}

TEST(Rigid3d, OrthonormalizeTypedMatrix) {
  Eigen::Matrix3d a;  // initialRotation of V1_01 as typed (4 decimals)
  a << 0.9958, -0.0907, -0.0072, 0.0909, 0.9953, 0.0325, 0.0042, -0.0331, 0.9994;
  const Eigen::Matrix3d r = OrthonormalizeRotation(a);
  EXPECT_TRUE((r * r.transpose()).isIdentity(1e-12));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT((r - a).norm(), 1e-3);
}

TEST(Segment2d, CoefficientsAreNormalised) {
  const Segment2d s({10, 20}, {110, 70});
  const Eigen::Vector3d l = s.Coefficients();
  EXPECT_NEAR(l.head<2>().norm(), 1.0, 1e-12);
  EXPECT_NEAR(l.dot(Eigen::Vector3d(10, 20, 1)), 0.0, 1e-9);
  EXPECT_NEAR(l.dot(Eigen::Vector3d(110, 70, 1)), 0.0, 1e-9);
  // A point 5 px off the line along its normal.
  const Eigen::Vector2d p = s.Midpoint() + 5.0 * l.head<2>();
  EXPECT_NEAR(s.SignedDistanceToLine(p), 5.0, 1e-9);
  EXPECT_NEAR(s.AngleToDeg(Segment2d({0, 0}, {-100, -50})), 0.0, 1e-5);
  EXPECT_NEAR(Segment2d({0, 0}, {1, 0}).AngleToDeg(Segment2d({0, 0}, {0, 3})), 90.0, 1e-9);
  EXPECT_NEAR(Segment2d({0, 0}, {10, 0}).DistanceToSegment({15, 4}), std::hypot(5.0, 4.0), 1e-12);
}

TEST(Segment3d, BoundsAndDirection) {
  LineMap map;
  map.segments.push_back({{0, 0, 0}, {1, 0, 0}});
  map.segments.push_back({{-1, 2, 3}, {0, 5, -1}});
  const Eigen::AlignedBox3d box = map.Bounds();
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3d(-1, 0, -1)));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3d(1, 5, 3)));
  EXPECT_TRUE(map.segments[0].Direction().isApprox(Eigen::Vector3d::UnitX()));
}

TEST(Camera, RadTanUndistortInvertsDistort) {
  const Camera c = lineloc::testing::EurocCam0();
  for (double u : {5.0, 100.0, 367.0, 600.0, 747.0}) {
    for (double v : {5.0, 240.0, 475.0}) {
      const Eigen::Vector2d raw(u, v);
      const Eigen::Vector2d undist = c.UndistortPixel(raw);
      EXPECT_LT((c.DistortPixel(undist) - raw).norm(), 1e-6) << u << " " << v;
    }
  }
  const Eigen::Vector3d p(0.4, -0.3, 2.0);
  EXPECT_LT((c.UndistortPixel(c.PixelFromCam(p)) - c.UndistortedPixelFromCam(p)).norm(), 1e-6);
  EXPECT_TRUE(c.CamRayFromPixel(c.PixelFromCam(p)).isApprox(p / p.z(), 1e-8));
}

TEST(Camera, EquidistantRoundTrip) {
  Camera c;
  c.width = 640, c.height = 480, c.fx = 300, c.fy = 300, c.cx = 320, c.cy = 240;
  c.distortion = DistortionModel::kEquidistant;
  c.coeffs = {-0.01, 0.02, -0.005, 0.001};
  const Eigen::Vector3d p(1.0, -0.6, 1.5);
  EXPECT_TRUE(c.CamRayFromPixel(c.PixelFromCam(p)).isApprox(p / p.z(), 1e-8));
  std::string error;
  EXPECT_TRUE(c.IsValid(&error)) << error;
  c.fx = 0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("focal"), std::string::npos);
}

}  // namespace
}  // namespace lineloc::core
