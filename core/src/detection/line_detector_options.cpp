// Options, names and reports of the line detector (no OpenCV here).
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/options.h"

#include <cstdio>

namespace lineloc::core {

std::vector<DetectorKind> AllDetectorKinds() {
  std::vector<DetectorKind> kinds;
  for (const EnumName<DetectorKind>& row : kDetectorKindNames) kinds.push_back(row.value);
  return kinds;
}

Status ParseDetectorKind(const std::string& name, DetectorKind* kind) {
  if (ParseEnum(kDetectorKindNames, name, kind)) return Status::Ok();
  return Status::InvalidArgument("unknown line detector '" + name + "': expected one of " +
                                 AllowedNames(kDetectorKindNames, ", "));
}

Status ParseUndistortionMode(const std::string& name, UndistortionMode* mode) {
  if (ParseEnum(kUndistortionModeNames, name, mode)) return Status::Ok();
  return Status::InvalidArgument("unknown undistortion mode '" + name + "': expected one of " +
                                 AllowedNames(kUndistortionModeNames, ", "));
}

void LinePostprocessOptions::VisitFields(FieldVisitor* v) {
  v->Field("merge_fragments", &merge_fragments, "merge collinear fragments");
  v->Field("merge_max_angle_deg", &merge_max_angle_deg, "merge: max direction difference, deg");
  v->Field("merge_max_gap_px", &merge_max_gap_px, "merge: max gap along the line, px");
  v->Field("merge_max_offset_px", &merge_max_offset_px,
           "merge: max lateral offset of the shorter fragment's endpoints, px");
  v->Field("clip_margin_px", &clip_margin_px,
           "endpoint mode: clip segments to the undistorted image grown by this, px (< 0: off)");
  v->Field("min_length_px", &min_length_px, "drop segments shorter than this (after merging), px");
  v->Field("suppress_parallel", &suppress_parallel, "drop near-duplicate parallel segments");
  v->Field("nms_max_angle_deg", &nms_max_angle_deg, "suppression: max direction difference, deg");
  v->Field("nms_max_distance_px", &nms_max_distance_px, "suppression: max lateral distance, px");
  v->Field("nms_min_overlap", &nms_min_overlap,
           "suppression: min overlap, fraction of the shorter segment");
}

bool LinePostprocessOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(merge_max_angle_deg >= 0 && merge_max_angle_deg < 90)) {
    return fail("detector.merge_max_angle_deg must lie in [0, 90)");
  }
  if (!(merge_max_gap_px >= 0)) return fail("detector.merge_max_gap_px must be >= 0");
  if (!(merge_max_offset_px >= 0)) return fail("detector.merge_max_offset_px must be >= 0");
  if (!(min_length_px >= 0)) return fail("detector.min_length_px must be >= 0");
  if (!(nms_max_angle_deg >= 0 && nms_max_angle_deg < 90)) {
    return fail("detector.nms_max_angle_deg must lie in [0, 90)");
  }
  if (!(nms_max_distance_px >= 0)) return fail("detector.nms_max_distance_px must be >= 0");
  if (!(nms_min_overlap >= 0 && nms_min_overlap <= 1)) {
    return fail("detector.nms_min_overlap must lie in [0, 1]");
  }
  return true;
}

void LineDetectorOptions::VisitFields(FieldVisitor* v) {
  v->Field("detector", &detector, kDetectorKindNames, "2D line detector");
  v->Field("undistortion", &undistortion, kUndistortionModeNames,
           "endpoints: undistort segment endpoints; image: remap the image first; none: raw px");
  v->Field("fld_length_threshold_px", &fld_length_threshold_px, "FLD: min raw length, px");
  v->Field("fld_canny_low", &fld_canny_low, "FLD: Canny low threshold");
  v->Field("fld_canny_high", &fld_canny_high, "FLD: Canny high threshold");
  v->Field("edgedrawing_gradient_threshold", &edgedrawing_gradient_threshold,
           "EdgeDrawing: gradient threshold, grey levels");
  v->Field("edgedrawing_anchor_threshold", &edgedrawing_anchor_threshold,
           "EdgeDrawing: anchor threshold, grey levels");
  v->Field("edgedrawing_min_line_length_px", &edgedrawing_min_line_length_px,
           "EdgeDrawing: min raw line length, px");
  postprocess.VisitFields(v);
}

bool LineDetectorOptions::IsValid(std::string* error) const {
  if (!(fld_length_threshold_px > 0) || !(fld_canny_low >= 0) || !(fld_canny_high >= 0)) {
    if (error) *error = "detector.fld_*: length must be > 0 and Canny thresholds >= 0";
    return false;
  }
  if (edgedrawing_gradient_threshold < 1 || edgedrawing_anchor_threshold < 0 ||
      edgedrawing_min_line_length_px < 2) {
    if (error) *error = "detector.edgedrawing_*: gradient >= 1, anchor >= 0, min length >= 2";
    return false;
  }
  return postprocess.IsValid(error);
}

std::string DetectionSummary::BriefReport() const {
  char text[256];
  std::snprintf(text, sizeof(text),
                "%d raw -> %d merged -> %d long enough -> %d lines; detect %.2f ms, "
                "post-processing %.2f ms",
                raw_segments, after_merge, after_length, final_segments, detect_ms, postprocess_ms);
  return text;
}

}  // namespace lineloc::core
