#pragma once

// numpy <-> lineloc conversions for the Python module. Arrays are float64, C
// order; a pose is a 4x4 homogeneous matrix target_from_source; shapes are
// checked and a bad one raises ValueError naming the argument and the expected
// shape.

#include "lineloc/core/lines.h"
#include "lineloc/core/rigid3.h"
#include "lineloc/core/status.h"
#include "lineloc/core/trajectory.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace lineloc::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Raises RuntimeError with the status message unless ok.
void ThrowIfError(const core::Status& status);

// (rows, cols) of `array`, or ValueError "name: expected shape (N, cols)".
Array CheckRows(const py::handle& array, int cols, const char* name);

Array ToArray(const core::Rigid3d& pose);
core::Rigid3d ToRigid(const py::handle& matrix, const char* name);

Array SegmentsToArray(const std::vector<core::Segment2d>& segments);
std::vector<core::Segment2d> ArrayToSegments(const py::handle& array, const char* name);
Array MapToArray(const core::LineMap& map);
core::LineMap ArrayToMap(const py::handle& array, const char* name);

// A trajectory as (t (N,), poses (N, 7): tx ty tz qx qy qz qw), the TUM column
// order.
py::tuple TrajectoryToArrays(const core::Trajectory& trajectory);
core::Trajectory ArraysToTrajectory(const py::handle& times, const py::handle& poses,
                                    const std::string& target, const std::string& source);

// Modules defined in the other source files.
void DefineTracking(py::module_& m);
void DefineAlgorithms(py::module_& m);

}  // namespace lineloc::python
