// Overlay PNGs of detected lines on the raw image.
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/io.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lineloc::core {
namespace {

// A bright colour per line index (golden-ratio hue steps), BGR.
cv::Scalar LineColour(size_t index) {
  const double hue = std::fmod(static_cast<double>(index) * 0.618033988749895, 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 255, 255));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

cv::Point2f ToCv(const Eigen::Vector2d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y())};
}

}  // namespace

Status WriteLineOverlayPng(const std::filesystem::path& path, const GrayImageView& raw_image,
                           const std::vector<Segment2d>& lines, const Camera* camera) {
  if (raw_image.data == nullptr || raw_image.width <= 0 || raw_image.height <= 0) {
    return Status::InvalidArgument(path.string() + ": no image to draw the lines on");
  }
  const cv::Mat grey(raw_image.height, raw_image.width, CV_8UC1,
                     const_cast<std::uint8_t*>(raw_image.data),
                     static_cast<size_t>(raw_image.stride));
  cv::Mat canvas;
  cv::cvtColor(grey, canvas, cv::COLOR_GRAY2BGR);
  constexpr int kShift = 4;  // sub-pixel drawing: coordinates in 1/16 px
  auto fixed = [](const Eigen::Vector2d& p) {
    return cv::Point(cvRound(p.x() * (1 << kShift)), cvRound(p.y() * (1 << kShift)));
  };
  for (size_t i = 0; i < lines.size(); ++i) {
    const cv::Scalar colour = LineColour(i);
    std::vector<Eigen::Vector2d> curve =
        camera ? DistortedPolyline(*camera, lines[i])
               : std::vector<Eigen::Vector2d>{lines[i].p1, lines[i].p2};
    std::vector<cv::Point> points;
    for (const Eigen::Vector2d& p : curve) points.push_back(fixed(p));
    cv::polylines(canvas, points, false, colour, 1, cv::LINE_AA, kShift);
    cv::circle(canvas, ToCv(curve.front()), 2, colour, cv::FILLED, cv::LINE_AA);
    cv::circle(canvas, ToCv(curve.back()), 2, colour, cv::FILLED, cv::LINE_AA);
  }
  std::vector<unsigned char> png;
  try {
    if (!cv::imencode(".png", canvas, png)) {
      return Status::Internal(path.string() + ": cannot encode the overlay PNG");
    }
  } catch (const cv::Exception& e) {
    return Status::Internal(path.string() + ": cannot encode the overlay PNG: " + e.what());
  }
  return WriteFileAtomic(path, std::string(png.begin(), png.end()));
}

}  // namespace lineloc::core
