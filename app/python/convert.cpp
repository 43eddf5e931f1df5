#include "convert.h"

#include <stdexcept>

namespace lineloc::python {

void ThrowIfError(const core::Status& status) {
  if (!status.ok()) throw std::runtime_error(status.message());
}

Array CheckRows(const py::handle& array, int cols, const char* name) {
  Array a = Array::ensure(array);
  if (!a || a.ndim() != 2 || a.shape(1) != cols) {
    throw py::value_error(std::string(name) + ": expected a float array of shape (N, " +
                          std::to_string(cols) + ")");
  }
  return a;
}

Array ToArray(const core::Rigid3d& pose) {
  Array out({4, 4});
  const Eigen::Matrix4d m = pose.Matrix();
  auto v = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) v(r, c) = m(r, c);
  }
  return out;
}

core::Rigid3d ToRigid(const py::handle& matrix, const char* name) {
  Array a = Array::ensure(matrix);
  if (!a || a.ndim() != 2 || a.shape(0) < 3 || a.shape(0) > 4 || a.shape(1) != 4) {
    throw py::value_error(std::string(name) + ": expected a 4x4 (or 3x4) pose matrix");
  }
  Eigen::Matrix<double, 3, 4> m;
  auto v = a.unchecked<2>();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = v(r, c);
  }
  const Eigen::Matrix3d rotation = m.leftCols<3>();
  if ((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm() > 1e-6) {
    throw py::value_error(std::string(name) + ": the 3x3 block is not a rotation");
  }
  return core::Rigid3d::FromMatrix(m);
}

Array SegmentsToArray(const std::vector<core::Segment2d>& segments) {
  Array out({static_cast<py::ssize_t>(segments.size()), py::ssize_t(4)});
  auto v = out.mutable_unchecked<2>();
  for (size_t i = 0; i < segments.size(); ++i) {
    v(i, 0) = segments[i].p1.x();
    v(i, 1) = segments[i].p1.y();
    v(i, 2) = segments[i].p2.x();
    v(i, 3) = segments[i].p2.y();
  }
  return out;
}

std::vector<core::Segment2d> ArrayToSegments(const py::handle& array, const char* name) {
  const Array a = CheckRows(array, 4, name);
  auto v = a.unchecked<2>();
  std::vector<core::Segment2d> out;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    out.emplace_back(Eigen::Vector2d(v(i, 0), v(i, 1)), Eigen::Vector2d(v(i, 2), v(i, 3)));
  }
  return out;
}

Array MapToArray(const core::LineMap& map) {
  Array out({static_cast<py::ssize_t>(map.size()), py::ssize_t(6)});
  auto v = out.mutable_unchecked<2>();
  for (size_t i = 0; i < map.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      v(i, k) = map.segments[i].p1[k];
      v(i, 3 + k) = map.segments[i].p2[k];
    }
  }
  return out;
}

core::LineMap ArrayToMap(const py::handle& array, const char* name) {
  const Array a = CheckRows(array, 6, name);
  auto v = a.unchecked<2>();
  core::LineMap map;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    map.segments.emplace_back(Eigen::Vector3d(v(i, 0), v(i, 1), v(i, 2)),
                              Eigen::Vector3d(v(i, 3), v(i, 4), v(i, 5)));
  }
  return map;
}

py::tuple TrajectoryToArrays(const core::Trajectory& trajectory) {
  const auto n = static_cast<py::ssize_t>(trajectory.size());
  Array times(n), poses({n, py::ssize_t(7)});
  auto t = times.mutable_unchecked<1>();
  auto p = poses.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const core::StampedPose& s = trajectory.poses[i];
    t(i) = s.time_s;
    const double values[7] = {
        s.pose.translation.x(), s.pose.translation.y(), s.pose.translation.z(), s.pose.rotation.x(),
        s.pose.rotation.y(),    s.pose.rotation.z(),    s.pose.rotation.w()};
    for (int k = 0; k < 7; ++k) p(i, k) = values[k];
  }
  return py::make_tuple(times, poses);
}

core::Trajectory ArraysToTrajectory(const py::handle& times, const py::handle& poses,
                                    const std::string& target, const std::string& source) {
  const Array t = Array::ensure(times);
  const Array p = CheckRows(poses, 7, "poses");
  if (!t || t.ndim() != 1 || t.shape(0) != p.shape(0)) {
    throw py::value_error("times: expected shape (N,) with N the rows of poses");
  }
  core::Trajectory trajectory;
  trajectory.target_frame = target;
  trajectory.source_frame = source;
  auto tv = t.unchecked<1>();
  auto pv = p.unchecked<2>();
  for (py::ssize_t i = 0; i < p.shape(0); ++i) {
    const Eigen::Quaterniond q(pv(i, 6), pv(i, 3), pv(i, 4), pv(i, 5));
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      throw py::value_error("poses row " + std::to_string(i) + ": quaternion not unit length");
    }
    trajectory.poses.push_back(
        {tv(i), core::Rigid3d(q.normalized(), Eigen::Vector3d(pv(i, 0), pv(i, 1), pv(i, 2)))});
  }
  return trajectory;
}

}  // namespace lineloc::python
