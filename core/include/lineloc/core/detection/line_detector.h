#pragma once

// 2D line segments from a grey image: a classical detector (EDLines, LSD, FLD or ximgproc's
// EdgeDrawing) followed by the post-processing that makes them fit for matching against a LiDAR
// line map: endpoints undistorted with the camera model, collinear fragments merged, short
// segments dropped, optional suppression of near-duplicate parallel segments.
//
// OpenCV stays inside core/src/detection/; this header only sees plain pixel buffers.

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/options.h"
#include "lineloc/core/status.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace lineloc::core {

class FieldVisitor;

// A non-owning view of an 8-bit single-channel image; row r starts at data + r * stride.
struct GrayImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  int stride = 0;  // bytes per row, >= width
};

// An owning 8-bit grey image.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, stride = width

  GrayImageView View() const { return {pixels.data(), width, height, width}; }
  bool empty() const { return pixels.empty(); }
};

// Reads any image OpenCV decodes (PNG, JPEG, ...) and converts it to grey. Missing, unreadable
// or empty files are errors naming the file.
Status ReadGrayImage(const std::filesystem::path& path, GrayImage* image);

enum class DetectorKind {
  kEdLines,      // OpenCV contrib line_descriptor BinaryDescriptor (EDLines), one octave
  kLsd,          // cv::createLineSegmentDetector, LSD_REFINE_STD
  kFld,          // cv::ximgproc::createFastLineDetector
  kEdgeDrawing,  // cv::ximgproc::createEdgeDrawing (EDLines again, ximgproc's implementation)
};
inline constexpr EnumName<DetectorKind> kDetectorKindNames[] = {
    {DetectorKind::kEdLines, "edlines"},
    {DetectorKind::kLsd, "lsd"},
    {DetectorKind::kFld, "fld"},
    {DetectorKind::kEdgeDrawing, "edgedrawing"}};
inline const char* DetectorName(DetectorKind kind) { return NameOf(kDetectorKindNames, kind); }
// "edlines", "lsd", "fld", "edgedrawing"; an error listing them for anything else.
Status ParseDetectorKind(const std::string& name, DetectorKind* kind);
std::vector<DetectorKind> AllDetectorKinds();

// Where lens distortion is removed.
enum class UndistortionMode {
  kEndpoints,  // detect on the raw image, undistort each segment's endpoints (default)
  kImage,      // remap the whole image to the pinhole model first, then detect
  kNone,       // lines stay in raw pixels (distortion-free cameras, debugging)
};
inline constexpr EnumName<UndistortionMode> kUndistortionModeNames[] = {
    {UndistortionMode::kEndpoints, "endpoints"},
    {UndistortionMode::kImage, "image"},
    {UndistortionMode::kNone, "none"}};
inline const char* UndistortionModeName(UndistortionMode mode) {
  return NameOf(kUndistortionModeNames, mode);
}
// "endpoints", "image", "none"; an error listing them for anything else.
Status ParseUndistortionMode(const std::string& name, UndistortionMode* mode);

// Post-processing thresholds. Lengths, gaps and offsets are in undistorted pixels.
struct LinePostprocessOptions {
  bool merge_fragments = true;
  double merge_max_angle_deg = 3.0;  // fragments' directions differ by at most this
  double merge_max_gap_px = 12.0;    // gap along the line between the fragments
  double merge_max_offset_px = 2.0;  // lateral offset of either fragment's endpoints
  // Endpoint undistortion maps the raw image's periphery beyond the pinhole frame, where the
  // distortion model extrapolates and straight raw fits of curved edges are poor: segments are
  // clipped to the undistorted image grown by this margin (px); negative keeps everything.
  double clip_margin_px = 0.0;
  double min_length_px = 25.0;     // segments shorter than this are dropped (after merging)
  bool suppress_parallel = false;  // non-maximum suppression of near-duplicate parallels
  double nms_max_angle_deg = 3.0;
  double nms_max_distance_px = 4.0;  // lateral distance of the shorter one's endpoints
  double nms_min_overlap = 0.5;      // overlap along the line, fraction of the shorter one

  void VisitFields(FieldVisitor* v);
  bool IsValid(std::string* error) const;
};

struct LineDetectorOptions {
  // FLD with Canny 80/160 is the default: 7x faster than LSD here and the best registration
  // (docs/detection.md has the measurements).
  DetectorKind detector = DetectorKind::kFld;
  UndistortionMode undistortion = UndistortionMode::kEndpoints;
  // FLD: minimum raw segment length (px) and Canny thresholds (OpenCV's defaults: 10, 50, 50).
  double fld_length_threshold_px = 20.0;
  double fld_canny_low = 80.0;
  double fld_canny_high = 160.0;
  // EdgeDrawing: gradient and anchor thresholds (grey levels), minimum raw line length (px).
  int edgedrawing_gradient_threshold = 40;
  int edgedrawing_anchor_threshold = 8;
  int edgedrawing_min_line_length_px = 15;
  LinePostprocessOptions postprocess;

  void VisitFields(FieldVisitor* v);
  bool IsValid(std::string* error) const;
};

struct DetectionSummary {
  int raw_segments = 0;    // from the detector
  int after_merge = 0;     // after merging collinear fragments
  int after_length = 0;    // after dropping short segments
  int final_segments = 0;  // after parallel suppression
  double detect_ms = 0.0;  // detector (+ image undistortion in kImage mode)
  double postprocess_ms = 0.0;

  std::string BriefReport() const;
};

// A detector plus post-processing, created once per camera (it keeps the undistortion maps).
class LineDetector {
 public:
  // `camera` is needed unless undistortion is kNone; its size must match the images given.
  static Status Create(const LineDetectorOptions& options, const Camera* camera,
                       std::unique_ptr<LineDetector>* detector);
  ~LineDetector();

  // Lines in undistorted pixels (raw pixels when undistortion is kNone).
  Status Detect(const GrayImageView& image, std::vector<Segment2d>* lines,
                DetectionSummary* summary = nullptr);

  const LineDetectorOptions& options() const { return options_; }

 private:
  struct Impl;
  LineDetector(LineDetectorOptions options, std::unique_ptr<Impl> impl);
  LineDetectorOptions options_;
  std::unique_ptr<Impl> impl_;
};

// The post-processing steps, usable on their own (pure geometry, any pixel space).
// Greedy merging, longest first: a segment absorbs every other whose direction is within the
// angle threshold, whose endpoints lie within the offset of its line, and whose interval along
// the line overlaps or leaves a gap below the threshold; repeated until nothing merges.
std::vector<Segment2d> MergeCollinearSegments(std::vector<Segment2d> segments,
                                              const LinePostprocessOptions& options);
// Each segment clipped to [x_min, x_max] x [y_min, y_max] (Liang-Barsky); those outside vanish.
std::vector<Segment2d> ClipSegmentsToBox(const std::vector<Segment2d>& segments, double x_min,
                                         double y_min, double x_max, double y_max);
std::vector<Segment2d> DropShortSegments(std::vector<Segment2d> segments, double min_length_px);
// Keeps the longer of two near-parallel segments that lie within nms_max_distance_px of each
// other and overlap by nms_min_overlap of the shorter one.
std::vector<Segment2d> SuppressParallelDuplicates(std::vector<Segment2d> segments,
                                                  const LinePostprocessOptions& options);

// OpenCV's internal worker threads (cv::setNumThreads); benchmarks pin it to 1.
void SetOpenCvThreads(int threads);

// Points along a segment given in undistorted pixels, mapped to raw pixels: the curve the line
// makes on the distorted image (for overlays). `step_px` is the spacing before distortion.
std::vector<Eigen::Vector2d> DistortedPolyline(const Camera& camera, const Segment2d& undistorted,
                                               double step_px = 8.0);

// Writes a colour PNG of the raw image with the lines drawn, each in its own colour with dots at
// its endpoints. With a camera the lines are taken as undistorted pixels and drawn as the curves
// they make on the raw image (so they sit on its edges); without one they are drawn as given.
Status WriteLineOverlayPng(const std::filesystem::path& path, const GrayImageView& raw_image,
                           const std::vector<Segment2d>& lines, const Camera* camera);

}  // namespace lineloc::core
