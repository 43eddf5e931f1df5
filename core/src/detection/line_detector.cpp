// LineDetector: OpenCV detectors behind one interface, image or endpoint undistortion, and the
// post-processing of line_postprocess.cpp. The only file of the detector that sees OpenCV.
#include "lineloc/core/detection/line_detector.h"

#include "lineloc/core/limits.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/line_descriptor.hpp>
#include <opencv2/ximgproc.hpp>

#include <chrono>

namespace lineloc::core {
namespace {

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// Raw segments in the pixels of the image given (distorted unless the image was remapped).
class RawDetector {
 public:
  virtual ~RawDetector() = default;
  virtual std::vector<Segment2d> Detect(const cv::Mat& grey) = 0;
};

std::vector<Segment2d> FromVec4f(const std::vector<cv::Vec4f>& lines) {
  std::vector<Segment2d> segments;
  segments.reserve(lines.size());
  for (const cv::Vec4f& l : lines)
    segments.emplace_back(Eigen::Vector2d(l[0], l[1]), Eigen::Vector2d(l[2], l[3]));
  return segments;
}

class EdLinesDetector final : public RawDetector {
 public:
  EdLinesDetector() : detector_(cv::line_descriptor::BinaryDescriptor::createBinaryDescriptor()) {
    detector_->setNumOfOctaves(1);
  }
  std::vector<Segment2d> Detect(const cv::Mat& grey) override {
    std::vector<cv::line_descriptor::KeyLine> keylines;
    detector_->detect(grey, keylines);
    std::vector<Segment2d> segments;
    segments.reserve(keylines.size());
    for (const auto& k : keylines) {
      segments.emplace_back(Eigen::Vector2d(k.startPointX, k.startPointY),
                            Eigen::Vector2d(k.endPointX, k.endPointY));
    }
    return segments;
  }

 private:
  cv::Ptr<cv::line_descriptor::BinaryDescriptor> detector_;
};

class LsdDetector final : public RawDetector {
 public:
  LsdDetector() : detector_(cv::createLineSegmentDetector(cv::LSD_REFINE_STD)) {}
  std::vector<Segment2d> Detect(const cv::Mat& grey) override {
    std::vector<cv::Vec4f> lines;
    detector_->detect(grey, lines);
    return FromVec4f(lines);
  }

 private:
  cv::Ptr<cv::LineSegmentDetector> detector_;
};

class FldDetector final : public RawDetector {
 public:
  explicit FldDetector(const LineDetectorOptions& o)
      : detector_(cv::ximgproc::createFastLineDetector(static_cast<int>(o.fld_length_threshold_px),
                                                       1.414f, o.fld_canny_low, o.fld_canny_high, 3,
                                                       /*do_merge=*/false)) {}
  std::vector<Segment2d> Detect(const cv::Mat& grey) override {
    std::vector<cv::Vec4f> lines;
    detector_->detect(grey, lines);
    return FromVec4f(lines);
  }

 private:
  cv::Ptr<cv::ximgproc::FastLineDetector> detector_;
};

class EdgeDrawingDetector final : public RawDetector {
 public:
  explicit EdgeDrawingDetector(const LineDetectorOptions& o)
      : detector_(cv::ximgproc::createEdgeDrawing()) {
    detector_->params.GradientThresholdValue = o.edgedrawing_gradient_threshold;
    detector_->params.AnchorThresholdValue = o.edgedrawing_anchor_threshold;
    detector_->params.MinLineLength = o.edgedrawing_min_line_length_px;
  }
  std::vector<Segment2d> Detect(const cv::Mat& grey) override {
    std::vector<cv::Vec4f> lines;
    detector_->detectEdges(grey);
    detector_->detectLines(lines);
    return FromVec4f(lines);
  }

 private:
  cv::Ptr<cv::ximgproc::EdgeDrawing> detector_;
};

std::unique_ptr<RawDetector> MakeRawDetector(DetectorKind kind, const LineDetectorOptions& o) {
  switch (kind) {
    case DetectorKind::kEdLines:
      return std::make_unique<EdLinesDetector>();
    case DetectorKind::kLsd:
      return std::make_unique<LsdDetector>();
    case DetectorKind::kFld:
      return std::make_unique<FldDetector>(o);
    case DetectorKind::kEdgeDrawing:
      return std::make_unique<EdgeDrawingDetector>(o);
  }
  return nullptr;
}

// Remap tables from the undistorted pinhole image (same K) to the raw image.
void UndistortionMaps(const Camera& camera, cv::Mat* map1, cv::Mat* map2) {
  const cv::Mat k =
      (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  const cv::Mat coeffs = (cv::Mat_<double>(1, 4) << camera.coeffs[0], camera.coeffs[1],
                          camera.coeffs[2], camera.coeffs[3]);
  const cv::Size size(camera.width, camera.height);
  if (camera.distortion == DistortionModel::kEquidistant) {
    cv::fisheye::initUndistortRectifyMap(k, coeffs, cv::Mat::eye(3, 3, CV_64F), k, size, CV_16SC2,
                                         *map1, *map2);
  } else {
    const cv::Mat radtan =
        camera.distortion == DistortionModel::kRadTan ? coeffs : cv::Mat::zeros(1, 4, CV_64F);
    cv::initUndistortRectifyMap(k, radtan, cv::Mat(), k, size, CV_16SC2, *map1, *map2);
  }
}

}  // namespace

struct LineDetector::Impl {
  std::unique_ptr<RawDetector> raw;
  UndistortionMode mode = UndistortionMode::kEndpoints;
  bool has_camera = false;
  Camera camera;
  cv::Mat map1, map2;   // kImage only
  cv::Mat undistorted;  // kImage scratch image
};

LineDetector::LineDetector(LineDetectorOptions options, std::unique_ptr<Impl> impl)
    : options_(std::move(options)), impl_(std::move(impl)) {}
LineDetector::~LineDetector() = default;

Status LineDetector::Create(const LineDetectorOptions& options, const Camera* camera,
                            std::unique_ptr<LineDetector>* detector) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  auto impl = std::make_unique<Impl>();
  impl->mode = options.undistortion;
  if (camera != nullptr) {
    if (!camera->IsValid(&error)) return Status::InvalidArgument("camera: " + error);
    impl->has_camera = true;
    impl->camera = *camera;
  } else if (impl->mode != UndistortionMode::kNone) {
    return Status::InvalidArgument(
        std::string("line detector: undistortion '") + UndistortionModeName(impl->mode) +
        "' needs a camera (give a camera file, or set detector.undistortion: none)");
  }
  if (impl->mode == UndistortionMode::kImage) UndistortionMaps(*camera, &impl->map1, &impl->map2);
  try {
    impl->raw = MakeRawDetector(options.detector, options);
  } catch (const cv::Exception& e) {
    return Status::Internal(std::string("OpenCV could not create the line detector: ") + e.what());
  }
  detector->reset(new LineDetector(options, std::move(impl)));
  return Status::Ok();
}

Status LineDetector::Detect(const GrayImageView& image, std::vector<Segment2d>* lines,
                            DetectionSummary* summary) {
  if (image.data == nullptr || image.width <= 0 || image.height <= 0) {
    return Status::InvalidArgument("line detector: empty image");
  }
  if (image.stride < image.width) {
    return Status::InvalidArgument("line detector: image stride smaller than its width");
  }
  if (impl_->has_camera &&
      (image.width != impl_->camera.width || image.height != impl_->camera.height)) {
    return Status::InvalidArgument("line detector: image is " + std::to_string(image.width) + "x" +
                                   std::to_string(image.height) + " but the camera is " +
                                   std::to_string(impl_->camera.width) + "x" +
                                   std::to_string(impl_->camera.height));
  }
  DetectionSummary local;
  DetectionSummary& s = summary ? *summary : local;
  const auto start = std::chrono::steady_clock::now();
  const cv::Mat raw(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.data),
                    static_cast<size_t>(image.stride));
  std::vector<Segment2d> segments;
  try {
    if (impl_->mode == UndistortionMode::kImage) {
      cv::remap(raw, impl_->undistorted, impl_->map1, impl_->map2, cv::INTER_LINEAR);
      segments = impl_->raw->Detect(impl_->undistorted);
    } else {
      segments = impl_->raw->Detect(raw);
    }
  } catch (const cv::Exception& e) {
    return Status::Internal(std::string("line detection failed in OpenCV: ") + e.what());
  }
  s.detect_ms = MsSince(start);
  const auto post_start = std::chrono::steady_clock::now();
  s.raw_segments = static_cast<int>(segments.size());
  if (impl_->mode == UndistortionMode::kEndpoints) {
    for (Segment2d& seg : segments) {
      seg = Segment2d(impl_->camera.UndistortPixel(seg.p1), impl_->camera.UndistortPixel(seg.p2));
    }
  }
  const LinePostprocessOptions& post = options_.postprocess;
  if (impl_->mode == UndistortionMode::kEndpoints && post.clip_margin_px >= 0.0) {
    const double m = post.clip_margin_px;
    segments =
        ClipSegmentsToBox(segments, -m, -m, impl_->camera.width + m, impl_->camera.height + m);
  }
  if (post.merge_fragments) segments = MergeCollinearSegments(std::move(segments), post);
  s.after_merge = static_cast<int>(segments.size());
  segments = DropShortSegments(std::move(segments), post.min_length_px);
  s.after_length = static_cast<int>(segments.size());
  if (post.suppress_parallel) segments = SuppressParallelDuplicates(std::move(segments), post);
  s.final_segments = static_cast<int>(segments.size());
  s.postprocess_ms = MsSince(post_start);
  *lines = std::move(segments);
  return Status::Ok();
}

void SetOpenCvThreads(int threads) { cv::setNumThreads(threads); }

Status ReadGrayImage(const std::filesystem::path& path, GrayImage* image) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status::NotFound(path.string() + ": no such image file");
  }
  if (std::filesystem::file_size(path, ec) == 0) {
    return Status::InvalidArgument(path.string() + ": empty file, expected an image");
  }
  cv::Mat grey;
  try {
    grey = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    return Status::InvalidArgument(path.string() + ": cannot decode the image: " + e.what());
  }
  if (grey.empty() || grey.cols <= 0 || grey.rows <= 0) {
    return Status::InvalidArgument(path.string() +
                                   ": cannot decode the image (expected a PNG, JPEG, ... file)");
  }
  LINELOC_RETURN_IF_ERROR(
      limits::CheckImageSize(grey.cols, grey.rows, path.string() + ": the image"));
  image->width = grey.cols;
  image->height = grey.rows;
  image->pixels.resize(static_cast<size_t>(grey.cols) * grey.rows);
  for (int r = 0; r < grey.rows; ++r) {
    std::copy(grey.ptr<std::uint8_t>(r), grey.ptr<std::uint8_t>(r) + grey.cols,
              image->pixels.data() + static_cast<size_t>(r) * grey.cols);
  }
  return Status::Ok();
}

}  // namespace lineloc::core
