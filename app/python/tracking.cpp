// lineloc.Tracker: the tracker step by step, each step's result with its trace
// as a dict.
#include "lineloc/core/config.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/tracking/tracker.h"

#include "convert.h"
#include <pybind11/stl.h>

#include <memory>

namespace lineloc::python {
namespace {

py::array_t<int> MatchIds(const std::vector<core::LineMatch>& matches) {
  py::array_t<int> out({static_cast<py::ssize_t>(matches.size()), py::ssize_t(2)});
  auto v = out.mutable_unchecked<2>();
  for (size_t i = 0; i < matches.size(); ++i) {
    v(i, 0) = matches[i].line2d_index;
    v(i, 1) = matches[i].map_id;
  }
  return out;
}

// (M, 3): angle_deg, distance_px (d_s + d_e), overlap_px of each final pair.
Array MatchGates(const std::vector<core::LineMatch>& matches) {
  Array out({static_cast<py::ssize_t>(matches.size()), py::ssize_t(3)});
  auto v = out.mutable_unchecked<2>();
  for (size_t i = 0; i < matches.size(); ++i) {
    v(i, 0) = matches[i].angle_deg;
    v(i, 1) = matches[i].distance_px;
    v(i, 2) = matches[i].overlap_px;
  }
  return out;
}

py::dict TraceToDict(const core::FrameTrace& trace) {
  py::list rounds;
  for (const core::RefinementRound& round : trace.rounds) {
    py::dict r;
    r["max_angle_deg"] = round.max_angle_deg;
    r["max_distance_px"] = round.max_distance_px;
    r["matches"] = MatchIds(round.matches);
    r["window_pairs"] = round.window_pairs;
    rounds.append(r);
  }
  py::dict d;
  d["time_s"] = trace.time_s;
  d["prediction_source"] = core::PredictionSourceName(trace.prediction_source);
  d["visible_lines"] = trace.visible_lines.size();
  d["rounds"] = rounds;
  d["final_matches"] = MatchIds(trace.final_matches);
  d["final_gates"] = MatchGates(trace.final_matches);
  d["pairs_before_refinement"] = trace.pairs_before_refinement;
  d["pairs_after_refinement"] = trace.pairs_after_refinement;
  d["window_frames"] = trace.window_frames;
  d["final_cost"] = trace.final_cost;
  d["min_hessian_eigenvalue"] = trace.degeneracy.min_eigenvalue;
  d["jump_m"] = trace.jump_m;
  d["jump_deg"] = trace.jump_deg;
  d["note"] = trace.note;
  return d;
}

std::optional<core::Rigid3d> OptionalPose(const py::object& pose, const char* name) {
  if (pose.is_none()) return std::nullopt;
  return ToRigid(pose, name);
}

class PyTracker {
 public:
  PyTracker(const py::handle& map, const core::CameraCalibration& calibration,
            const std::string& config)
      : map_(ArrayToMap(map, "map")), calibration_(calibration) {
    if (map_.empty()) throw py::value_error("map: no segments");
    core::LinelocConfig loaded;
    if (!config.empty()) ThrowIfError(loaded.Load(config));
    std::string error;
    if (!calibration_.camera.IsValid(&error)) throw py::value_error("calibration: " + error);
    tracker_ = std::make_unique<core::Tracker>(map_, calibration_.camera,
                                               calibration_.body_from_cam, loaded.tracker);
  }

  void Initialize(double time_s, const py::handle& map_from_body, const py::object& prior) {
    tracker_->Initialize(time_s, ToRigid(map_from_body, "map_from_body"),
                         OptionalPose(prior, "prior"));
  }

  py::dict Track(double time_s, const py::handle& lines, const py::object& prior) {
    if (!tracker_->initialized()) throw std::runtime_error("Tracker.track: call initialize first");
    core::FrameInput input;
    input.time_s = time_s;
    input.lines = ArrayToSegments(lines, "lines");
    input.prior_map_from_body = OptionalPose(prior, "prior");
    core::FrameResult result;
    {
      py::gil_scoped_release release;
      result = tracker_->Track(input);
    }
    py::dict d;
    d["map_from_body"] = ToArray(result.map_from_body);
    d["cam_from_map"] = ToArray(result.cam_from_map);
    d["fallback"] = result.is_fallback();
    d["fallback_kind"] = core::FallbackName(result.fallback);
    d["fallback_detail"] = result.fallback_detail;
    d["trace"] = TraceToDict(result.trace);
    return d;
  }

 private:
  core::LineMap map_;  // the tracker references it
  core::CameraCalibration calibration_;
  std::unique_ptr<core::Tracker> tracker_;
};

// A dataset folder (EuRoC or `lineloc simulate`): frames, files, calibration,
// trajectories.
py::dict LoadDataset(const std::string& path) {
  core::Dataset dataset;
  core::DatasetLoadOptions options;
  options.check_images_exist = false;
  ThrowIfError(core::LoadDataset(path, &dataset, options));
  std::vector<double> times;
  std::vector<std::int64_t> stamps;
  std::vector<std::string> lines, images;
  for (const core::DatasetFrame& frame : dataset.frames) {
    times.push_back(frame.time_s);
    stamps.push_back(frame.timestamp_ns);
    lines.push_back(frame.lines_path);
    images.push_back(frame.image_path);
  }
  py::dict d;
  d["times"] = py::array_t<double>(static_cast<py::ssize_t>(times.size()), times.data());
  d["timestamps_ns"] = stamps;
  d["lines_files"] = lines;
  d["image_files"] = images;
  d["calibration"] = dataset.calibration;
  d["groundtruth"] = dataset.groundtruth ? py::object(TrajectoryToArrays(*dataset.groundtruth))
                                         : py::object(py::none());
  d["prior"] =
      dataset.prior ? py::object(TrajectoryToArrays(*dataset.prior)) : py::object(py::none());
  return d;
}

}  // namespace

void DefineTracking(py::module_& m) {
  py::class_<PyTracker>(m, "Tracker",
                        "The line tracker, one keyframe at a time. map: (N, 6) segments; "
                        "config: a lineloc config file (sections tracker, matcher, ...) or ''.")
      .def(py::init<const py::handle&, const core::CameraCalibration&, const std::string&>(),
           py::arg("map"), py::arg("calibration"), py::arg("config") = "")
      .def("initialize", &PyTracker::Initialize, py::arg("time_s"), py::arg("map_from_body"),
           py::arg("prior") = py::none(),
           "Starts at a known body pose (4x4 map_from_body); prior: the VIO "
           "pose (4x4) or None.")
      .def("track", &PyTracker::Track, py::arg("time_s"), py::arg("lines"),
           py::arg("prior") = py::none(),
           "Tracks one keyframe: lines (N, 4) undistorted px; returns a dict "
           "with map_from_body, "
           "cam_from_map, fallback, fallback_kind, fallback_detail and the trace.");
  m.def("load_dataset", &LoadDataset, py::arg("path"),
        "A dataset folder -> dict: times, timestamps_ns, lines_files, "
        "image_files, calibration, "
        "groundtruth and prior ((t, poses) or None)");
}

}  // namespace lineloc::python
