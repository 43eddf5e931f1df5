#include "lineloc/app/describe.h"

#include "lineloc/core/config.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/io.h"
#include "lineloc/core/sensor_yaml.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <vector>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;
using core::Status;

std::string Format(const char* fmt, double a, double b = 0, double c = 0, double d = 0,
                   double e = 0, double f = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), fmt, a, b, c, d, e, f);
  return buffer;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

std::string DescribeLineMap(const core::LineMap& map) {
  std::vector<double> lengths;
  for (const auto& s : map.segments) lengths.push_back(s.Length());
  const Eigen::AlignedBox3d box = map.Bounds();
  std::string t = "line map: " + std::to_string(map.size()) + " segments\n";
  t += Format("  bounding box: x [%.3f, %.3f]  y [%.3f, %.3f]  z [%.3f, %.3f] m\n", box.min().x(),
              box.max().x(), box.min().y(), box.max().y(), box.min().z(), box.max().z());
  t += Format("  length: min %.3f  q1 %.3f  median %.3f  q3 %.3f  max %.3f m\n",
              Quantile(lengths, 0), Quantile(lengths, 0.25), Quantile(lengths, 0.5),
              Quantile(lengths, 0.75), Quantile(lengths, 1.0));
  return t;
}

std::string DescribeTrajectory(const core::Trajectory& traj) {
  std::string t = "trajectory (" + traj.source_frame + " in " + traj.target_frame +
                  "): " + std::to_string(traj.size()) + " poses\n";
  t += Format("  time: %.6f .. %.6f s (%.3f s)\n", traj.StartTime(), traj.EndTime(),
              traj.Duration());
  t += Format("  path length: %.3f m\n", traj.PathLength());
  return t;
}

std::string DescribeCamera(const core::CameraCalibration& c) {
  const core::Camera& cam = c.camera;
  std::string t = "  camera: pinhole " + std::string(core::DistortionModelName(cam.distortion));
  if (c.has_image_size) t += ", " + std::to_string(cam.width) + "x" + std::to_string(cam.height);
  t += Format(", fx %.3f fy %.3f cx %.3f cy %.3f\n", cam.fx, cam.fy, cam.cx, cam.cy);
  return t;
}

Status DescribeDataset(const fs::path& path, std::string* text) {
  core::Dataset dataset;
  LINELOC_RETURN_IF_ERROR(core::LoadDataset(path, &dataset));
  const auto& frames = dataset.frames;
  *text = std::string("dataset (") +
          (dataset.kind == core::Dataset::Kind::kEuroc ? "EuRoC ASL" : "lineloc simulated") +
          "): " + std::to_string(frames.size()) + " frames";
  if (dataset.kind == core::Dataset::Kind::kEuroc) {
    *text += " of " + std::to_string(dataset.camera().width) + "x" +
             std::to_string(dataset.camera().height);
  }
  *text += "\n" + Format("  time: %.6f .. %.6f s (%.3f s)\n", frames.front().time_s,
                         frames.back().time_s, frames.back().time_s - frames.front().time_s);
  *text += DescribeCamera(dataset.calibration);
  if (dataset.groundtruth) *text += "  ground truth: " + DescribeTrajectory(*dataset.groundtruth);
  if (dataset.prior) *text += "  prior: " + DescribeTrajectory(*dataset.prior);
  return Status::Ok();
}

// Number of fields on the first data line, and whether it has commas.
void PeekFirstLine(const fs::path& path, size_t* fields, bool* commas) {
  std::ifstream in(path);
  std::string line;
  *fields = 0;
  *commas = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == '%') continue;
    *commas = line.find(',') != std::string::npos;
    size_t n = 0;
    bool in_token = false;
    for (char ch : line) {
      const bool sep = ch == ' ' || ch == '\t' || ch == ',' || ch == '\r';
      if (!sep && !in_token) ++n;
      in_token = !sep;
    }
    *fields = n;
    return;
  }
}

Status DescribeYaml(const fs::path& path, std::string* text) {
  core::CameraCalibration calibration;
  std::ifstream in(path);
  const std::string head((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (head.find("intrinsics") != std::string::npos ||
      head.find("projection_parameters") != std::string::npos) {
    LINELOC_RETURN_IF_ERROR(core::ReadCameraCalibration(path, &calibration));
    *text = "camera calibration\n" + DescribeCamera(calibration);
    const Eigen::Vector3d t = calibration.body_from_cam.translation;
    *text += Format("  body_from_cam translation: %.4f %.4f %.4f m\n", t.x(), t.y(), t.z());
    return Status::Ok();
  }
  core::LinelocConfig config;
  LINELOC_RETURN_IF_ERROR(config.Load(path));
  *text = "lineloc config: " + std::to_string(config.Sections().size()) +
          " sections known; file is valid\n";
  return Status::Ok();
}

// A point cloud (e.g. `lineloc synth`'s scan.ply): points and bounding box.
Status DescribeCloud(const fs::path& path, std::string* text) {
  core::PointCloud cloud;
  LINELOC_RETURN_IF_ERROR(core::ReadPointCloud(path, &cloud));
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& p : cloud.points) {
    if (p.allFinite()) box.extend(p);
  }
  *text = Format("point cloud: %zu points\n", cloud.size());
  if (!box.isEmpty()) {
    *text += Format("  bounding box: %.2f %.2f %.2f .. %.2f %.2f %.2f m\n", box.min().x(),
                    box.min().y(), box.min().z(), box.max().x(), box.max().y(), box.max().z());
  }
  return Status::Ok();
}

}  // namespace

Status DescribePath(const fs::path& path, std::string* text) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Status::NotFound(path.string() + ": no such file or folder");
  if (fs::is_directory(path, ec)) return DescribeDataset(path, text);
  const std::string ext = path.extension().string();
  if (ext == ".yaml" || ext == ".yml") return DescribeYaml(path, text);
  if (ext == ".ply" || ext == ".pcd") return DescribeCloud(path, text);
  size_t fields = 0;
  bool commas = false;
  PeekFirstLine(path, &fields, &commas);
  if (fields == 0) return Status::ParseError(path, 0, "empty file; nothing to describe");
  if (commas || fields == 8) {
    core::Trajectory traj;
    LINELOC_RETURN_IF_ERROR(core::ReadTrajectory(path, &traj));
    *text = DescribeTrajectory(traj);
    return Status::Ok();
  }
  if (fields == 4) {
    std::vector<core::Segment2d> lines;
    LINELOC_RETURN_IF_ERROR(core::ReadLines2d(path, &lines));
    *text = "2D lines: " + std::to_string(lines.size()) + " segments\n";
    return Status::Ok();
  }
  core::LineMap map;
  LINELOC_RETURN_IF_ERROR(core::ReadLineMap(path, &map));
  *text = DescribeLineMap(map);
  return Status::Ok();
}

}  // namespace lineloc::app
