// The one projection: near-plane clipping of map segments, point projection, the frame
// compositions and the one ground-truth-at-time rule.
#include "lineloc/core/projection.h"

#include "euroc_camera.h"
#include <gtest/gtest.h>

namespace lineloc::core {
namespace {

const Rigid3d kCamFromMap(QuaternionFromAxisAngle({0.2, -0.4, 0.1}), {0.3, -0.1, 0.8});

TEST(ProjectSegmentClipped, InFrontIsThePinholeProjectionOfBothEnds) {
  const Camera camera = lineloc::testing::EurocCam0();
  const Rigid3d map_from_cam = kCamFromMap.Inverse();
  const Segment3d s(map_from_cam * Eigen::Vector3d(-0.5, 0.2, 2.0),
                    map_from_cam * Eigen::Vector3d(0.6, -0.3, 3.5));
  const auto p = ProjectSegmentClipped(camera, kCamFromMap, s);
  ASSERT_TRUE(p.has_value());
  EXPECT_FALSE(p->clipped);
  EXPECT_TRUE(p->pixels.p1.isApprox(camera.UndistortedPixelFromCam({-0.5, 0.2, 2.0}), 1e-9));
  EXPECT_TRUE(p->pixels.p2.isApprox(camera.UndistortedPixelFromCam({0.6, -0.3, 3.5}), 1e-9));
}

TEST(ProjectSegmentClipped, CrossingTheNearPlaneKeepsThePartInFront) {
  const Camera camera = lineloc::testing::EurocCam0();
  const Rigid3d map_from_cam = kCamFromMap.Inverse();
  // From 1 m behind the camera to 3 m in front: the part in front starts at z = near.
  const Eigen::Vector3d a(0.4, 0.1, -1.0), b(-0.2, 0.3, 3.0);
  for (const bool swapped : {false, true}) {
    const Segment3d s = swapped ? Segment3d(map_from_cam * b, map_from_cam * a)
                                : Segment3d(map_from_cam * a, map_from_cam * b);
    const auto p = ProjectSegmentClipped(camera, kCamFromMap, s, 0.1);
    ASSERT_TRUE(p.has_value());
    EXPECT_TRUE(p->clipped);
    const double t = (0.1 - a.z()) / (b.z() - a.z());
    const Eigen::Vector2d on_plane = camera.UndistortedPixelFromCam(a + t * (b - a));
    const Eigen::Vector2d far = camera.UndistortedPixelFromCam(b);
    EXPECT_TRUE((swapped ? p->pixels.p2 : p->pixels.p1).isApprox(on_plane, 1e-9)) << swapped;
    EXPECT_TRUE((swapped ? p->pixels.p1 : p->pixels.p2).isApprox(far, 1e-9)) << swapped;
  }
}

TEST(ProjectSegmentClipped, BehindTheNearPlaneIsNothing) {
  const Camera camera = lineloc::testing::EurocCam0();
  const Rigid3d map_from_cam = kCamFromMap.Inverse();
  const Segment3d s(map_from_cam * Eigen::Vector3d(0, 0, 0.09),
                    map_from_cam * Eigen::Vector3d(1, 0, -2));
  EXPECT_FALSE(ProjectSegmentClipped(camera, kCamFromMap, s, 0.1).has_value());
  EXPECT_FALSE(ProjectPoint(camera, kCamFromMap, s.p1, 0.1).has_value());
  EXPECT_TRUE(ProjectPoint(camera, kCamFromMap, s.p1, 0.05).has_value());
}

TEST(FrameCompositions, CamFromMapAndMapFromBodyAreInverse) {
  const Rigid3d map_from_body(QuaternionFromAxisAngle({0.1, 0.5, -0.3}), {1, 2, 0.5});
  const Rigid3d body_from_cam(QuaternionFromAxisAngle({-1.5, 0, 0.02}), {0.05, -0.02, 0.01});
  const Rigid3d cam_from_map = CamFromMap(map_from_body, body_from_cam);
  const Eigen::Vector3d p_in_cam(0.3, 0.2, 2.0);
  EXPECT_TRUE((cam_from_map * (map_from_body * (body_from_cam * p_in_cam))).isApprox(p_in_cam));
  const Rigid3d back = MapFromBody(cam_from_map, body_from_cam);
  EXPECT_LT(TranslationDistance(back, map_from_body), 1e-12);
  EXPECT_LT(RotationDistanceDeg(back, map_from_body), 1e-9);
}

TEST(GroundTruthAt, InterpolatesElseTakesTheNearestWithin50ms) {
  Trajectory gt;
  gt.poses.push_back({10.0, Rigid3d(Eigen::Quaterniond::Identity(), {0, 0, 0})});
  gt.poses.push_back({10.2, Rigid3d(Eigen::Quaterniond::Identity(), {2, 0, 0})});
  EXPECT_NEAR(GroundTruthAt(gt, 10.05)->translation.x(), 0.5, 1e-9);
  // Before the first row: the nearest within 50 ms, nothing farther.
  EXPECT_NEAR(GroundTruthAt(gt, 9.97)->translation.x(), 0.0, 1e-12);
  EXPECT_FALSE(GroundTruthAt(gt, 9.9).has_value());
  // After the last row: the last one at or before within 50 ms.
  EXPECT_NEAR(GroundTruthAt(gt, 10.24)->translation.x(), 2.0, 1e-12);
  EXPECT_FALSE(GroundTruthAt(gt, 10.3).has_value());
}

}  // namespace
}  // namespace lineloc::core
