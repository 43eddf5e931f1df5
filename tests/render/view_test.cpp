// The OpenCV-camera -> GL clip mapping and the view cameras, pinned numerically.
#include "lineloc/render/view.h"

#include <gtest/gtest.h>

namespace lineloc::render {
namespace {

Eigen::Vector3d Ndc(const Eigen::Matrix4d& clip_from_cam, const Eigen::Vector3d& p_in_cam) {
  const Eigen::Vector4d clip = clip_from_cam * p_in_cam.homogeneous();
  return clip.head<3>() / clip.w();
}

TEST(GlClipFromCvCam, PutsAPointWhereThePinholeModelDoes) {
  Intrinsics k;
  k.fx = 458.654;
  k.fy = 457.296;
  k.cx = 367.215;
  k.cy = 248.375;
  k.width = 752;
  k.height = 480;
  const Eigen::Matrix4d clip_from_cam = GlClipFromCvCam(k, 0.1, 100.0);
  const Eigen::Vector3d p_in_cam(0.3, -0.2, 2.5);
  const double u = k.fx * p_in_cam.x() / p_in_cam.z() + k.cx;
  const double v = k.fy * p_in_cam.y() / p_in_cam.z() + k.cy;
  const Eigen::Vector3d ndc = Ndc(clip_from_cam, p_in_cam);
  EXPECT_NEAR(ndc.x(), 2.0 * (u + 0.5) / k.width - 1.0, 1e-12);
  EXPECT_NEAR(ndc.y(), 1.0 - 2.0 * (v + 0.5) / k.height, 1e-12);
  // The viewport transform gives window x = u + 0.5 (pixel centre), window y from the bottom.
  EXPECT_NEAR((ndc.x() + 1.0) * 0.5 * k.width, u + 0.5, 1e-9);
  EXPECT_NEAR((1.0 - ndc.y()) * 0.5 * k.height, v + 0.5, 1e-9);
  EXPECT_NEAR(Ndc(clip_from_cam, {0, 0, 0.1}).z(), -1.0, 1e-9);
  EXPECT_NEAR(Ndc(clip_from_cam, {0, 0, 100.0}).z(), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ((clip_from_cam * p_in_cam.homogeneous()).w(), p_in_cam.z());
  // x right and y down in the camera: right of and above the principal point in NDC.
  EXPECT_GT(Ndc(clip_from_cam, {1, 0, 1}).x(), Ndc(clip_from_cam, {0, 0, 1}).x());
  EXPECT_LT(Ndc(clip_from_cam, {0, 1, 1}).y(), Ndc(clip_from_cam, {0, 0, 1}).y());
}

TEST(LookAt, ForwardIsZDownIsMinusWorldUp) {
  const Eigen::Isometry3d cam_from_world =
      CvCamFromWorldLookAt({0, 0, 0}, {1, 0, 0}, Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(cam_from_world.linear().isUnitary(1e-12));
  EXPECT_NEAR(cam_from_world.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE((cam_from_world * Eigen::Vector3d(2, 0, 0)).isApprox(Eigen::Vector3d(0, 0, 2)));
  EXPECT_TRUE((cam_from_world * Eigen::Vector3d(0, 0, 1)).isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_TRUE((cam_from_world * Eigen::Vector3d(0, -1, 0)).isApprox(Eigen::Vector3d(1, 0, 0)));
}

TEST(OrbitCamera, TargetProjectsToTheCentreAndControlsMoveTheEye) {
  OrbitCamera orbit;
  orbit.target = {1, 2, 0.5};
  orbit.distance_m = 4.0;
  const ViewCamera view = orbit.View(640, 480);
  const Eigen::Vector4f clip = view.ClipFromWorld() * orbit.target.cast<float>().homogeneous();
  EXPECT_NEAR(clip.x() / clip.w(), 0.0, 1e-5);
  EXPECT_NEAR(clip.y() / clip.w(), 0.0, 1e-5);
  EXPECT_NEAR((orbit.Eye() - orbit.target).norm(), 4.0, 1e-9);
  orbit.Zoom(1.0);
  EXPECT_NEAR(orbit.distance_m, 3.6, 1e-9);
  const double pitch = orbit.pitch_deg;
  orbit.Rotate(10, 1000);
  EXPECT_LE(orbit.pitch_deg, 89.9);
  EXPECT_GT(orbit.pitch_deg, pitch);
  const Eigen::Vector3d before = orbit.target;
  orbit.Pan(100, 0, 480);
  EXPECT_GT((orbit.target - before).norm(), 0.1);
  EXPECT_NEAR(orbit.target.z(), before.z(), 1.0);
  orbit.SetTopDown();
  const ViewCamera top = orbit.View(640, 480);
  const Eigen::Vector3d forward_in_world = top.cam_from_world.linear().row(2).transpose();
  EXPECT_LT(forward_in_world.z(), -0.999);
  orbit.Frame({-5, -5, 0}, {5, 5, 3});
  EXPECT_GT(orbit.distance_m, 7.0);
}

TEST(FollowView, LooksAtTheFollowedCameraFromBehind) {
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  world_from_cam.linear() =
      CvCamFromWorldLookAt({0, 0, 1}, {1, 0, 1}, Eigen::Vector3d::UnitZ()).linear().transpose();
  world_from_cam.translation() = Eigen::Vector3d(0, 0, 1);
  const ViewCamera view = FollowView(world_from_cam, 2.0, 1.0, 320, 240);
  const Eigen::Vector3d eye = view.cam_from_world.inverse().translation();
  EXPECT_TRUE(eye.isApprox(Eigen::Vector3d(-2, 0, 2), 1e-9));
  const Eigen::Vector3d followed_in_view = view.cam_from_world * Eigen::Vector3d(0, 0, 1);
  EXPECT_GT(followed_in_view.z(), 1.0);
}

}  // namespace
}  // namespace lineloc::render
