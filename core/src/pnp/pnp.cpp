#include "lineloc/core/pnp/pnp.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lineloc::core {

void PnpOptions::VisitFields(FieldVisitor* v) {
  v->Field("min_pairs", &min_pairs, "fewest 2D-3D point pairs accepted (EPnP needs 4)");
  v->Field("refine", &refine, "iterative (Levenberg-Marquardt) refinement after EPnP");
  v->Field("max_rms_px", &max_rms_px, "largest accepted RMS reprojection error, pixels");
  v->Field("max_map_distance_m", &max_map_distance_m,
           "a labelled 3D point farther than this from every map line is rejected, metres");
}

bool PnpOptions::IsValid(std::string* error) const {
  if (min_pairs < 4) return *error = "pnp.min_pairs must be >= 4", false;
  if (!(max_rms_px > 0)) return *error = "pnp.max_rms_px must be positive", false;
  if (!(max_map_distance_m > 0)) return *error = "pnp.max_map_distance_m must be positive", false;
  return true;
}

std::string PnpSummary::BriefReport() const {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "PnP: %d pairs, RMS %.2f px (EPnP) -> %.2f px (refined), camera at (%.3f, %.3f, "
                "%.3f): %s",
                num_pairs, rms_px_epnp, rms_px_refined, camera_center_in_map.x(),
                camera_center_in_map.y(), camera_center_in_map.z(), termination.c_str());
  return buffer;
}

namespace {

std::vector<double> ReprojectionErrors(const PointPairSet& pairs, const Camera& camera,
                                       const Rigid3d& cam_from_map) {
  std::vector<double> errors;
  for (const PointPair& p : pairs.pairs) {
    const Eigen::Vector3d p_in_cam = cam_from_map * p.point_in_map;
    errors.push_back(p_in_cam.z() > 1e-6 ? (camera.PixelFromCam(p_in_cam) - p.pixel).norm()
                                         : std::numeric_limits<double>::infinity());
  }
  return errors;
}

double Rms(const std::vector<double>& v) {
  double s = 0;
  for (double e : v) s += e * e;
  return v.empty() ? 0.0 : std::sqrt(s / v.size());
}

Rigid3d FromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  cv::cv2eigen(r, rotation);
  cv::cv2eigen(tvec, translation);
  return Rigid3d(rotation, translation);
}

}  // namespace

Status SolvePnp(const PointPairSet& pairs, const Camera& camera, const PnpOptions& options,
                Rigid3d* cam_from_map, PnpSummary* summary) {
  *summary = PnpSummary();
  summary->num_pairs = static_cast<int>(pairs.pairs.size());
  if (summary->num_pairs < options.min_pairs) {
    return Status::InvalidArgument("PnP needs at least " + std::to_string(options.min_pairs) +
                                   " point pairs, got " + std::to_string(summary->num_pairs));
  }
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const PointPair& p : pairs.pairs) {
    object.emplace_back(p.point_in_map.x(), p.point_in_map.y(), p.point_in_map.z());
    image.emplace_back(p.pixel.x(), p.pixel.y());
  }
  const cv::Mat k =
      (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat dist;
  if (camera.distortion == DistortionModel::kRadTan) {
    dist = (cv::Mat_<double>(1, 4) << camera.coeffs[0], camera.coeffs[1], camera.coeffs[2],
            camera.coeffs[3]);
  } else if (camera.distortion == DistortionModel::kEquidistant) {
    // OpenCV's solvePnP has no fisheye model: undistort the pixels with our model first.
    for (cv::Point2d& px : image) {
      const Eigen::Vector2d u = camera.UndistortPixel({px.x, px.y});
      px = {u.x(), u.y()};
    }
  }
  cv::Mat rvec, tvec;
  try {
    if (!cv::solvePnP(object, image, k, dist, rvec, tvec, false, cv::SOLVEPNP_EPNP)) {
      summary->termination = "EPnP found no solution (points collinear or coplanar-degenerate?)";
      return Status::InvalidArgument(summary->termination);
    }
    *cam_from_map = FromRvecTvec(rvec, tvec);
    summary->rms_px_epnp = Rms(ReprojectionErrors(pairs, camera, *cam_from_map));
    summary->rms_px_refined = summary->rms_px_epnp;
    if (options.refine) {
      cv::solvePnPRefineLM(object, image, k, dist, rvec, tvec);
      const Rigid3d refined = FromRvecTvec(rvec, tvec);
      const double rms = Rms(ReprojectionErrors(pairs, camera, refined));
      if (rms <= summary->rms_px_epnp) {
        *cam_from_map = refined;
        summary->rms_px_refined = rms;
      }
    }
  } catch (const cv::Exception& e) {
    summary->termination = std::string("OpenCV solvePnP failed: ") + e.what();
    return Status::Internal(summary->termination);
  }
  summary->errors_px = ReprojectionErrors(pairs, camera, *cam_from_map);
  summary->camera_center_in_map = cam_from_map->Inverse().translation;
  const auto worst = std::max_element(summary->errors_px.begin(), summary->errors_px.end());
  if (summary->rms_px_refined > options.max_rms_px) {
    char buffer[200];
    std::snprintf(buffer, sizeof(buffer),
                  "PnP reprojection RMS %.1f px exceeds %.1f px; worst is pair %d (%.1f px): "
                  "check that pair",
                  summary->rms_px_refined, options.max_rms_px,
                  static_cast<int>(worst - summary->errors_px.begin()) + 1, *worst);
    summary->termination = buffer;
    return Status::InvalidArgument(buffer);
  }
  summary->termination = "converged";
  return Status::Ok();
}

}  // namespace lineloc::core
