// The Python module `lineloc` (pybind11, numpy arrays in and out): file
// formats, calibration, evaluation; tracking and the single-frame algorithms
// are in tracking.cpp and algorithms.cpp. Errors from lineloc (bad files, bad
// input) raise RuntimeError with lineloc's message.
#include "lineloc/core/evaluation/evaluation.h"
#include "lineloc/core/io.h"
#include "lineloc/core/sensor_yaml.h"

#include "convert.h"
#include <pybind11/stl.h>

namespace lineloc::python {
namespace {

py::tuple ReadTrajectory(const std::string& path) {
  core::Trajectory trajectory;
  ThrowIfError(core::ReadTrajectory(path, &trajectory));
  return TrajectoryToArrays(trajectory);
}

void WriteTrajectory(const std::string& path, const py::handle& times, const py::handle& poses,
                     const std::string& format, const std::string& target,
                     const std::string& source) {
  core::TrajectoryFormat parsed;
  if (!core::ParseTrajectoryFormat(format, &parsed)) {
    throw py::value_error("format '" + format + "': expected tum, euroc or kitti");
  }
  ThrowIfError(
      core::WriteTrajectory(path, ArraysToTrajectory(times, poses, target, source), parsed));
}

py::object ParseJson(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

// ATE / RPE with lineloc eval's definitions; the result's fields are those of
// `eval --json`.
py::object Evaluate(const py::handle& est_t, const py::handle& est_poses, const py::handle& ref_t,
                    const py::handle& ref_poses, const std::string& align,
                    const std::vector<double>& rpe_lengths_m, double max_time_diff_s) {
  core::EvaluationOptions options;
  if (!core::ParseAlignmentMode(align, &options.alignment)) {
    throw py::value_error("align '" + align + "': expected none, se3 or sim3");
  }
  options.rpe_lengths_m = rpe_lengths_m;
  options.max_time_diff_s = max_time_diff_s;
  const core::Trajectory estimate = ArraysToTrajectory(est_t, est_poses, "map", "body");
  const core::Trajectory reference = ArraysToTrajectory(ref_t, ref_poses, "map", "body");
  const auto result = core::EvaluateTrajectory(estimate, reference, options);
  ThrowIfError(result.status());
  return ParseJson(core::EvaluationJson(*result));
}

void DefineCalibration(py::module_& m) {
  py::class_<core::CameraCalibration>(m, "Calibration",
                                      "A pinhole camera with distortion and body_from_cam.")
      .def_static(
          "load",
          [](const std::string& path) {
            core::CameraCalibration calibration;
            ThrowIfError(core::ReadCameraCalibration(path, &calibration));
            return calibration;
          },
          py::arg("path"), "Reads a Kalibr or the paper's sensor.yaml.")
      .def_property_readonly("fx", [](const core::CameraCalibration& c) { return c.camera.fx; })
      .def_property_readonly("fy", [](const core::CameraCalibration& c) { return c.camera.fy; })
      .def_property_readonly("cx", [](const core::CameraCalibration& c) { return c.camera.cx; })
      .def_property_readonly("cy", [](const core::CameraCalibration& c) { return c.camera.cy; })
      .def_property_readonly("width",
                             [](const core::CameraCalibration& c) { return c.camera.width; })
      .def_property_readonly("height",
                             [](const core::CameraCalibration& c) { return c.camera.height; })
      .def_property_readonly("distortion",
                             [](const core::CameraCalibration& c) {
                               return std::string(core::DistortionModelName(c.camera.distortion));
                             })
      .def_property_readonly("body_from_cam", [](const core::CameraCalibration& c) {
        return ToArray(c.body_from_cam);
      });
}

}  // namespace

PYBIND11_MODULE(lineloc, m) {
  m.doc() = "lineloc: camera localisation in a LiDAR line map (numpy in, numpy out)";
  m.def("read_trajectory", &ReadTrajectory, py::arg("path"),
        "TUM, EuRoC csv or KITTI (by content) -> (t (N,), poses (N, 7) tx ty "
        "tz qx qy qz qw)");
  m.def("write_trajectory", &WriteTrajectory, py::arg("path"), py::arg("t"), py::arg("poses"),
        py::arg("format") = "tum", py::arg("target") = "map", py::arg("source") = "body",
        "Writes (t, poses) as tum, euroc or kitti.");
  m.def(
      "read_line_map",
      [](const std::string& path) {
        core::LineMap map;
        ThrowIfError(core::ReadLineMap(path, &map));
        return MapToArray(map);
      },
      py::arg("path"), "line_3d.txt -> (N, 6) x1 y1 z1 x2 y2 z2, metres");
  m.def(
      "write_line_map",
      [](const std::string& path, const py::handle& segments) {
        ThrowIfError(core::WriteLineMap(path, ArrayToMap(segments, "segments")));
      },
      py::arg("path"), py::arg("segments"));
  m.def(
      "read_lines2d",
      [](const std::string& path) {
        std::vector<core::Segment2d> lines;
        ThrowIfError(core::ReadLines2d(path, &lines));
        return SegmentsToArray(lines);
      },
      py::arg("path"), "2D lines file -> (N, 4) x1 y1 x2 y2, undistorted pixels");
  m.def(
      "write_lines2d",
      [](const std::string& path, const py::handle& lines) {
        ThrowIfError(core::WriteLines2d(path, ArrayToSegments(lines, "lines")));
      },
      py::arg("path"), py::arg("lines"));
  m.def("evaluate", &Evaluate, py::arg("est_t"), py::arg("est_poses"), py::arg("ref_t"),
        py::arg("ref_poses"), py::arg("align") = "none",
        py::arg("rpe_lengths_m") = std::vector<double>{7, 15, 22, 30, 37},
        py::arg("max_time_diff_s") = 0.01,
        "ATE / RPE (evo's definitions) -> dict with the fields of `lineloc "
        "eval --json`");
  DefineCalibration(m);
  DefineTracking(m);
  DefineAlgorithms(m);
}

}  // namespace lineloc::python
