// The camera model on the real micro EuRoC frames: projected V1 map lines land on image edges,
// and our projection agrees with OpenCV's projectPoints.
#include "lineloc/core/dataset.h"
#include "lineloc/core/io.h"

#include "test_support.h"
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lineloc::core {
namespace {

using lineloc::testing::DataDir;

struct Scene {
  Dataset dataset;
  LineMap map;
  Rigid3d cam_from_map;
  cv::Mat image;
};

bool LoadScene(int frame, Scene* scene) {
  if (!LoadDataset(DataDir() / "euroc_v101_micro", &scene->dataset).ok()) return false;
  if (!ReadLineMap(DataDir() / "euroc/V1_room/line_3d.txt", &scene->map).ok()) return false;
  const DatasetFrame& f = scene->dataset.frames[frame];
  // data/README.md: V1_01 vicon2gt ground truth with the identity bias is body in map.
  const auto map_from_body = scene->dataset.groundtruth->AtOrBefore(f.time_s);
  if (!map_from_body) return false;
  scene->cam_from_map = (*map_from_body * scene->dataset.body_from_cam()).Inverse();
  scene->image = cv::imread(f.image_path, cv::IMREAD_GRAYSCALE);
  return !scene->image.empty();
}

TEST(ProjectionReal, AgreesWithOpenCvProjectPoints) {
  LINELOC_REQUIRE_DATA();
  Scene scene;
  ASSERT_TRUE(LoadScene(40, &scene));
  const Camera& cam = scene.dataset.camera();
  std::vector<cv::Point3d> points;
  for (const Segment3d& s : scene.map.segments) {
    for (const Eigen::Vector3d& p : {s.p1, s.p2}) {
      const Eigen::Vector3d p_in_cam = scene.cam_from_map * p;
      if (p_in_cam.z() > 0.5 && cam.InImage(cam.UndistortedPixelFromCam(p_in_cam), -20)) {
        points.emplace_back(p_in_cam.x(), p_in_cam.y(), p_in_cam.z());
      }
    }
  }
  ASSERT_GT(points.size(), 20u);
  const cv::Mat k = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  const cv::Mat dist =
      (cv::Mat_<double>(1, 4) << cam.coeffs[0], cam.coeffs[1], cam.coeffs[2], cam.coeffs[3]);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, dist, expected);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d ours = cam.PixelFromCam({points[i].x, points[i].y, points[i].z});
    EXPECT_NEAR(ours.x(), expected[i].x, 1e-6);
    EXPECT_NEAR(ours.y(), expected[i].y, 1e-6);
  }
}

// Fraction of samples along the visible projected map lines (raw pixels, shifted by `offset`
// along the line normal) that lie within 3 px of a strong image gradient.
double EdgeHitRate(const Scene& scene, double offset_px) {
  const Camera& cam = scene.dataset.camera();
  cv::Mat gx, gy, mag;
  cv::Sobel(scene.image, gx, CV_32F, 1, 0);
  cv::Sobel(scene.image, gy, CV_32F, 0, 1);
  cv::magnitude(gx, gy, mag);
  cv::dilate(mag, mag, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));
  int hits = 0, samples = 0;
  for (const Segment3d& s : scene.map.segments) {
    const Eigen::Vector3d a = scene.cam_from_map * s.p1, b = scene.cam_from_map * s.p2;
    if (a.z() < 0.5 || b.z() < 0.5) continue;
    const Eigen::Vector2d pa = cam.UndistortedPixelFromCam(a), pb = cam.UndistortedPixelFromCam(b);
    const Eigen::Vector2d dir = (pb - pa).normalized();
    const Eigen::Vector2d normal(-dir.y(), dir.x());
    for (double t = 0.05; t < 0.96; t += 0.05) {
      const Eigen::Vector3d p = a + t * (b - a);
      const Eigen::Vector2d px =
          cam.DistortPixel(cam.UndistortedPixelFromCam(p) + offset_px * normal);
      if (!cam.InImage(px, -4)) continue;
      ++samples;
      if (mag.at<float>(static_cast<int>(px.y()), static_cast<int>(px.x())) > 150.0f) ++hits;
    }
  }
  return samples > 0 ? static_cast<double>(hits) / samples : 0.0;
}

TEST(ProjectionReal, MapLinesLandOnImageEdges) {
  LINELOC_REQUIRE_DATA();
  Scene scene;
  ASSERT_TRUE(LoadScene(40, &scene));
  const double on = EdgeHitRate(scene, 0.0);
  const double off = 0.5 * (EdgeHitRate(scene, 15.0) + EdgeHitRate(scene, -15.0));
  RecordProperty("edge_hit_rate_on", std::to_string(on));
  RecordProperty("edge_hit_rate_off", std::to_string(off));
  EXPECT_GT(on, 0.2) << "on-line hit rate " << on;
  EXPECT_GT(on, 1.5 * off) << "on " << on << " vs 15 px off " << off;
}

}  // namespace
}  // namespace lineloc::core
