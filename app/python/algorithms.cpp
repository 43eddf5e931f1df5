// Single-frame algorithms for Python: detect, register, solve_pnp, simulate.
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/registration/registration.h"
#include "lineloc/core/simulation/simulation.h"

#include "convert.h"
#include <pybind11/stl.h>

#include <memory>

namespace lineloc::python {
namespace {

using ImageArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

// 2D lines of a grey uint8 image (H, W); with a calibration the endpoints are
// undistorted.
Array Detect(const ImageArray& image, const std::string& detector,
             const std::optional<core::CameraCalibration>& calibration) {
  if (image.ndim() != 2) throw py::value_error("image: expected a grey uint8 array (H, W)");
  core::LineDetectorOptions options;
  ThrowIfError(core::ParseDetectorKind(detector, &options.detector));
  if (!calibration) options.undistortion = core::UndistortionMode::kNone;
  std::string error;
  if (!options.IsValid(&error)) throw py::value_error(error);
  std::unique_ptr<core::LineDetector> line_detector;
  ThrowIfError(core::LineDetector::Create(options, calibration ? &calibration->camera : nullptr,
                                          &line_detector));
  const core::GrayImageView view{image.data(), static_cast<int>(image.shape(1)),
                                 static_cast<int>(image.shape(0)),
                                 static_cast<int>(image.strides(0))};
  std::vector<core::Segment2d> lines;
  ThrowIfError(line_detector->Detect(view, &lines));
  return SegmentsToArray(lines);
}

// Wide-basin registration of one frame from a rough cam_from_map.
py::tuple Register(const py::handle& map, const core::CameraCalibration& calibration,
                   const py::handle& lines, const py::handle& cam_from_map) {
  const core::LineMap line_map = ArrayToMap(map, "map");
  core::Rigid3d pose = ToRigid(cam_from_map, "cam_from_map");
  core::RegistrationSummary summary;
  ThrowIfError(core::RegisterFrame(line_map, calibration.camera, ArrayToSegments(lines, "lines"),
                                   core::RegistrationOptions(), &pose, &summary));
  return py::make_tuple(ToArray(pose), summary.BriefReport());
}

// EPnP + refinement on 2D-3D point pairs: points (N, 3) map frame, pixels (N,
// 2) raw pixels.
py::dict SolvePnp(const py::handle& points, const py::handle& pixels,
                  const core::CameraCalibration& calibration) {
  const Array p = CheckRows(points, 3, "points");
  const Array u = CheckRows(pixels, 2, "pixels");
  if (p.shape(0) != u.shape(0)) throw py::value_error("points and pixels: different row counts");
  core::PointPairSet pairs;
  auto pv = p.unchecked<2>();
  auto uv = u.unchecked<2>();
  for (py::ssize_t i = 0; i < p.shape(0); ++i) {
    core::PointPair pair;
    pair.point_in_map = Eigen::Vector3d(pv(i, 0), pv(i, 1), pv(i, 2));
    pair.pixel = Eigen::Vector2d(uv(i, 0), uv(i, 1));
    pairs.pairs.push_back(pair);
  }
  core::Rigid3d cam_from_map;
  core::PnpSummary summary;
  ThrowIfError(
      core::SolvePnp(pairs, calibration.camera, core::PnpOptions(), &cam_from_map, &summary));
  py::dict d;
  d["cam_from_map"] = ToArray(cam_from_map);
  d["rms_px"] = summary.rms_px_refined;
  d["rms_px_start"] = summary.rms_px_start;
  d["inliers"] = summary.num_inliers;
  d["errors_px"] = summary.errors_px;
  d["report"] = summary.BriefReport();
  return d;
}

// `lineloc simulate` in memory: keyframes, 2D observations, VIO prior.
py::dict Simulate(const py::handle& gt_t, const py::handle& gt_poses, const py::handle& map,
                  const core::CameraCalibration& calibration, int seed,
                  const py::object& map_from_gt_world) {
  core::SimulationOptions options;
  options.seed = seed;
  const core::Rigid3d map_from_world = map_from_gt_world.is_none()
                                           ? core::Rigid3d()
                                           : ToRigid(map_from_gt_world, "map_from_gt_world");
  core::Simulation simulation;
  ThrowIfError(core::Simulate(ArrayToMap(map, "map"), calibration,
                              ArraysToTrajectory(gt_t, gt_poses, "world", "body"), map_from_world,
                              options, &simulation));
  py::list frames;
  for (const core::SimulatedFrame& frame : simulation.frames) {
    std::vector<core::Segment2d> lines;
    std::vector<int> map_ids;
    std::vector<std::string> kinds;
    for (const core::SimulatedObservation& o : frame.observations) {
      lines.push_back(o.segment);
      map_ids.push_back(o.map_id);
      kinds.push_back(core::ObservationKindName(o.kind));
    }
    py::dict f;
    f["timestamp_ns"] = frame.timestamp_ns;
    f["lines"] = SegmentsToArray(lines);
    f["map_ids"] = map_ids;
    f["kinds"] = kinds;
    frames.append(f);
  }
  py::dict d;
  d["frames"] = frames;
  d["groundtruth"] = TrajectoryToArrays(simulation.groundtruth);
  d["prior"] = TrajectoryToArrays(simulation.prior);
  return d;
}

}  // namespace

void DefineAlgorithms(py::module_& m) {
  m.def("detect", &Detect, py::arg("image"), py::arg("detector") = "fld",
        py::arg("calibration") = py::none(),
        "2D line segments (N, 4) of a grey uint8 image; undistorted pixels "
        "with a calibration");
  m.def("register", &Register, py::arg("map"), py::arg("calibration"), py::arg("lines"),
        py::arg("cam_from_map"),
        "Registers a frame's lines (N, 4) from a rough 4x4 cam_from_map -> "
        "(pose, report)");
  m.def("solve_pnp", &SolvePnp, py::arg("points"), py::arg("pixels"), py::arg("calibration"),
        "EPnP + refinement -> dict cam_from_map, rms_px, rms_px_epnp, "
        "errors_px, report");
  m.def("simulate", &Simulate, py::arg("gt_t"), py::arg("gt_poses"), py::arg("map"),
        py::arg("calibration"), py::arg("seed") = 1, py::arg("map_from_gt_world") = py::none(),
        "Simulated keyframes: dict frames [{timestamp_ns, lines, map_ids, "
        "kinds}], "
        "groundtruth and prior (t, poses), body in map");
}

}  // namespace lineloc::python
