// Direction-binned distance fields of detected 2D lines (the only registration file with OpenCV).
#include "lineloc/core/registration/registration.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace lineloc::core {
namespace {

// Undirected angle in [0, 180) degrees.
double WrapAngleDeg(double angle_deg) {
  double a = std::fmod(angle_deg, 180.0);
  if (a < 0.0) a += 180.0;
  return a >= 180.0 ? 0.0 : a;
}

}  // namespace

struct LineDistanceField::Impl {
  double scale = 0.5;
  double margin_px = 150.0;
  double bin_width_deg = 22.5;
  std::vector<cv::Mat> distance;  // per bin, CV_32F, field px
  cv::Mat footprint;              // CV_8U, 1 where the field pixel maps inside the raw image
  std::vector<Segment2d> lines;

  int Bin(double direction_deg) const {
    const int bins = static_cast<int>(distance.size());
    return std::min(bins - 1, static_cast<int>(WrapAngleDeg(direction_deg) / bin_width_deg));
  }
  // Bilinear field value at field coordinates (x, y); false outside.
  bool Sample(const cv::Mat& d, double x, double y, double* value) const {
    if (x < 0.0 || y < 0.0 || x > d.cols - 1.001 || y > d.rows - 1.001) return false;
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const double fx = x - x0, fy = y - y0;
    const float* r0 = d.ptr<float>(y0);
    const float* r1 = d.ptr<float>(y0 + 1);
    *value = (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
             fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
    return true;
  }
};

LineDistanceField::LineDistanceField(const Camera& camera, const std::vector<Segment2d>& lines,
                                     const ChamferAlignmentOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const int bins = std::max(1, options.orientation_bins);
  impl_->scale = options.field_scale;
  impl_->margin_px = options.field_margin_px;
  impl_->bin_width_deg = 180.0 / bins;
  impl_->lines = lines;
  const int cols =
      static_cast<int>(std::ceil((camera.width + 2 * impl_->margin_px) * impl_->scale));
  const int rows =
      static_cast<int>(std::ceil((camera.height + 2 * impl_->margin_px) * impl_->scale));
  impl_->distance.resize(bins);
  std::vector<cv::Mat> masks(bins);
  for (cv::Mat& m : masks) m = cv::Mat(rows, cols, CV_8UC1, cv::Scalar(255));
  constexpr int kShift = 3;
  auto field_point = [&](const Eigen::Vector2d& p) {
    return cv::Point(cvRound((p.x() + impl_->margin_px) * impl_->scale * (1 << kShift)),
                     cvRound((p.y() + impl_->margin_px) * impl_->scale * (1 << kShift)));
  };
  for (const Segment2d& line : lines) {
    if (line.Length() <= 0.0) continue;
    const Eigen::Vector2d d = line.Direction();
    const double angle = WrapAngleDeg(std::atan2(d.y(), d.x()) * kRadToDeg);
    const int bin = impl_->Bin(angle);
    // The neighbour bin on the side of the nearer boundary also holds the line.
    const double within = angle / impl_->bin_width_deg - bin;
    const int neighbour = (within < 0.5 ? bin - 1 + bins : bin + 1) % bins;
    for (int b : {bin, neighbour}) {
      cv::line(masks[b], field_point(line.p1), field_point(line.p2), cv::Scalar(0), 1, cv::LINE_8,
               kShift);
    }
  }
  impl_->footprint = cv::Mat(rows, cols, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Eigen::Vector2d u(c / impl_->scale - impl_->margin_px,
                              r / impl_->scale - impl_->margin_px);
      impl_->footprint.at<std::uint8_t>(r, c) = camera.InImage(camera.DistortPixel(u), -1.0);
    }
  }
  for (int b = 0; b < bins; ++b) {
    cv::distanceTransform(masks[b], impl_->distance[b], cv::DIST_L2, cv::DIST_MASK_PRECISE);
  }
}

LineDistanceField::~LineDistanceField() = default;

bool LineDistanceField::InFootprint(const Eigen::Vector2d& pixel) const {
  const int c = cvRound((pixel.x() + impl_->margin_px) * impl_->scale);
  const int r = cvRound((pixel.y() + impl_->margin_px) * impl_->scale);
  if (c < 0 || r < 0 || c >= impl_->footprint.cols || r >= impl_->footprint.rows) return false;
  return impl_->footprint.at<std::uint8_t>(r, c) != 0;
}

const std::vector<Segment2d>& LineDistanceField::lines() const { return impl_->lines; }

int LineDistanceField::bins() const { return static_cast<int>(impl_->distance.size()); }

bool LineDistanceField::Distance(const Eigen::Vector2d& pixel, double direction_deg,
                                 double* distance, Eigen::Vector2d* gradient) const {
  const cv::Mat& d = impl_->distance[impl_->Bin(direction_deg)];
  const double x = (pixel.x() + impl_->margin_px) * impl_->scale;
  const double y = (pixel.y() + impl_->margin_px) * impl_->scale;
  double value = 0.0;
  if (!impl_->Sample(d, x, y, &value)) return false;
  *distance = value / impl_->scale;
  if (gradient) {
    // Central differences over one field pixel; the field is in field px, the gradient in
    // (image px) / (image px), so the scales cancel.
    double xm, xp, ym, yp;
    if (!impl_->Sample(d, x - 1, y, &xm) || !impl_->Sample(d, x + 1, y, &xp) ||
        !impl_->Sample(d, x, y - 1, &ym) || !impl_->Sample(d, x, y + 1, &yp)) {
      return false;
    }
    *gradient = Eigen::Vector2d(0.5 * (xp - xm), 0.5 * (yp - ym));
  }
  return true;
}

}  // namespace lineloc::core
