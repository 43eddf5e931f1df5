#include "lineloc/app/describe.h"

#include "lineloc/core/config.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/io.h"
#include "lineloc/core/limits.h"
#include "lineloc/core/sensor_yaml.h"

#if LINELOC_HAVE_ROSBAG
#include "lineloc/bag/bag.h"
#endif

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;
using core::Status;
using Json = nlohmann::ordered_json;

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

Json BoxJson(const Eigen::AlignedBox3d& box) {
  return {{"min", {box.min().x(), box.min().y(), box.min().z()}},
          {"max", {box.max().x(), box.max().y(), box.max().z()}}};
}

std::string DescribeLineMap(const core::LineMap& map, Json* json) {
  std::vector<double> lengths;
  for (const auto& s : map.segments) lengths.push_back(s.Length());
  const Eigen::AlignedBox3d box = map.Bounds();
  *json = {{"kind", "line_map"},
           {"segments", map.size()},
           {"bounding_box_m", BoxJson(box)},
           {"length_m",
            {{"min", Quantile(lengths, 0)},
             {"q1", Quantile(lengths, 0.25)},
             {"median", Quantile(lengths, 0.5)},
             {"q3", Quantile(lengths, 0.75)},
             {"max", Quantile(lengths, 1.0)}}}};
  std::string t = "line map: " + std::to_string(map.size()) + " segments\n";
  t += Format("  bounding box: x [%.3f, %.3f]  y [%.3f, %.3f]  z [%.3f, %.3f] m\n", box.min().x(),
              box.max().x(), box.min().y(), box.max().y(), box.min().z(), box.max().z());
  t += Format("  length: min %.3f  q1 %.3f  median %.3f  q3 %.3f  max %.3f m\n",
              Quantile(lengths, 0), Quantile(lengths, 0.25), Quantile(lengths, 0.5),
              Quantile(lengths, 0.75), Quantile(lengths, 1.0));
  return t;
}

Json TrajectoryJson(const core::Trajectory& traj) {
  return {{"kind", "trajectory"},
          {"target_frame", traj.target_frame},
          {"source_frame", traj.source_frame},
          {"poses", traj.size()},
          {"start_s", traj.StartTime()},
          {"end_s", traj.EndTime()},
          {"duration_s", traj.Duration()},
          {"path_length_m", traj.PathLength()}};
}

std::string DescribeTrajectory(const core::Trajectory& traj) {
  std::string t = "trajectory (" + traj.source_frame + " in " + traj.target_frame +
                  "): " + std::to_string(traj.size()) + " poses\n";
  t += Format("  time: %.6f .. %.6f s (%.3f s)\n", traj.StartTime(), traj.EndTime(),
              traj.Duration());
  t += Format("  path length: %.3f m\n", traj.PathLength());
  return t;
}

Json CameraJson(const core::CameraCalibration& c) {
  const core::Camera& cam = c.camera;
  Json json = {{"model", "pinhole"}, {"distortion", core::DistortionModelName(cam.distortion)},
               {"fx", cam.fx},       {"fy", cam.fy},
               {"cx", cam.cx},       {"cy", cam.cy}};
  if (c.has_image_size) {
    json["width"] = cam.width;
    json["height"] = cam.height;
  }
  return json;
}

std::string DescribeCamera(const core::CameraCalibration& c) {
  const core::Camera& cam = c.camera;
  std::string t = "  camera: pinhole " + std::string(core::DistortionModelName(cam.distortion));
  if (c.has_image_size) t += ", " + std::to_string(cam.width) + "x" + std::to_string(cam.height);
  t += Format(", fx %.3f fy %.3f cx %.3f cy %.3f\n", cam.fx, cam.fy, cam.cx, cam.cy);
  return t;
}

Status DescribeDataset(const fs::path& path, std::string* text, Json* json,
                       const core::DatasetLoadOptions& options) {
  core::Dataset dataset;
  LINELOC_RETURN_IF_ERROR(core::LoadDataset(path, &dataset, options));
  const auto& frames = dataset.frames;
  const bool euroc = dataset.kind == core::Dataset::Kind::kEuroc;
  *json = {{"kind", "dataset"},
           {"layout", euroc ? "euroc" : "simulated"},
           {"frames", frames.size()},
           {"start_s", frames.front().time_s},
           {"end_s", frames.back().time_s},
           {"camera", CameraJson(dataset.calibration)}};
  if (dataset.groundtruth) (*json)["groundtruth"] = TrajectoryJson(*dataset.groundtruth);
  if (dataset.prior) (*json)["prior"] = TrajectoryJson(*dataset.prior);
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

// A ROS 1 bag: its topics, types, counts and time span.
Status DescribeBag(const fs::path& path, std::string* text, Json* json) {
#if LINELOC_HAVE_ROSBAG
  bag::BagInfo info;
  LINELOC_RETURN_IF_ERROR(bag::ReadBagInfo(path, &info));
  *json = {{"kind", "bag"},
           {"messages", info.messages},
           {"start_s", info.start_s},
           {"end_s", info.end_s},
           {"duration_s", info.end_s - info.start_s},
           {"topics", Json::array()}};
  *text = "ROS 1 bag: " + std::to_string(info.messages) + " messages on " +
          std::to_string(info.topics.size()) + " topics\n" +
          Format("  time: %.6f .. %.6f s (%.3f s)\n", info.start_s, info.end_s,
                 info.end_s - info.start_s);
  for (const bag::TopicInfo& t : info.topics) {
    (*json)["topics"].push_back({{"topic", t.topic},
                                 {"type", t.type},
                                 {"messages", t.messages},
                                 {"start_s", t.start_s},
                                 {"end_s", t.end_s}});
    *text += "  " + t.topic + "  " + t.type + "  " + std::to_string(t.messages) + " messages" +
             Format("  %.6f .. %.6f s\n", t.start_s, t.end_s);
  }
  return Status::Ok();
#else
  return Status::Unavailable(path.string() +
                             ": this lineloc was built without ROS bag support "
                             "(librosbag-storage-dev; see scripts/install_deps.sh)");
#endif
}

// Number of fields on the first data line, and whether it has commas.
void PeekFirstLine(const fs::path& path, size_t* fields, bool* commas) {
  // The first 64 KiB are enough to classify a text file (and bound a file without newlines).
  std::ifstream in(path, std::ios::binary);
  std::string head(1 << 16, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(std::max<std::streamsize>(0, in.gcount())));
  std::istringstream lines(head);
  std::string line;
  *fields = 0;
  *commas = false;
  while (std::getline(lines, line)) {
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

Status DescribeYaml(const fs::path& path, std::string* text, Json* json) {
  core::CameraCalibration calibration;
  std::string head;
  LINELOC_RETURN_IF_ERROR(core::ReadFileToString(path, &head));
  if (head.find("intrinsics") != std::string::npos ||
      head.find("projection_parameters") != std::string::npos) {
    LINELOC_RETURN_IF_ERROR(core::ReadCameraCalibration(path, &calibration));
    *text = "camera calibration\n" + DescribeCamera(calibration);
    const Eigen::Vector3d t = calibration.body_from_cam.translation;
    *json = {{"kind", "camera"},
             {"camera", CameraJson(calibration)},
             {"body_from_cam_translation_m", {t.x(), t.y(), t.z()}}};
    *text += Format("  body_from_cam translation: %.4f %.4f %.4f m\n", t.x(), t.y(), t.z());
    return Status::Ok();
  }
  core::LinelocConfig config;
  LINELOC_RETURN_IF_ERROR(config.Load(path));
  *json = {{"kind", "config"}, {"sections", config.Sections().size()}};
  *text = "lineloc config: " + std::to_string(config.Sections().size()) +
          " sections known; file is valid\n";
  return Status::Ok();
}

// A point cloud (e.g. `lineloc synth`'s scan.ply): points and bounding box.
Status DescribeCloud(const fs::path& path, std::string* text, Json* json) {
  core::PointCloud cloud;
  LINELOC_RETURN_IF_ERROR(core::ReadPointCloud(path, &cloud));
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& p : cloud.points) {
    if (p.allFinite()) box.extend(p.cast<double>());
  }
  *text = "point cloud: " + std::to_string(cloud.size()) + " points\n";
  *json = {{"kind", "point_cloud"}, {"points", cloud.size()}};
  if (!box.isEmpty()) {
    (*json)["bounding_box_m"] = BoxJson(box);
    *text += Format("  bounding box: %.2f %.2f %.2f .. %.2f %.2f %.2f m\n", box.min().x(),
                    box.min().y(), box.min().z(), box.max().x(), box.max().y(), box.max().z());
  }
  return Status::Ok();
}

}  // namespace

Status DescribePath(const fs::path& path, std::string* text, Json* json,
                    const core::DatasetLoadOptions& dataset_options) {
  Json unused;
  if (!json) json = &unused;
  std::error_code ec;
  if (!fs::exists(path, ec)) return Status::NotFound(path.string() + ": no such file or folder");
  if (fs::is_directory(path, ec)) return DescribeDataset(path, text, json, dataset_options);
  // Devices and pipes (/dev/zero) have no end: only regular files are described.
  LINELOC_RETURN_IF_ERROR(core::limits::CheckRegularFile(path, UINTMAX_MAX));
  const std::string ext = path.extension().string();
  if (ext == ".yaml" || ext == ".yml") return DescribeYaml(path, text, json);
  if (ext == ".bag") return DescribeBag(path, text, json);
  if (ext == ".ply" || ext == ".pcd") return DescribeCloud(path, text, json);
  size_t fields = 0;
  bool commas = false;
  PeekFirstLine(path, &fields, &commas);
  if (fields == 0) return Status::ParseError(path, 0, "empty file; nothing to describe");
  if (commas || fields == 8 || fields == 12) {
    core::Trajectory traj;
    LINELOC_RETURN_IF_ERROR(core::ReadTrajectory(path, &traj));
    *text = DescribeTrajectory(traj);
    *json = TrajectoryJson(traj);
    return Status::Ok();
  }
  if (fields == 4) {
    std::vector<core::Segment2d> lines;
    LINELOC_RETURN_IF_ERROR(core::ReadLines2d(path, &lines));
    *text = "2D lines: " + std::to_string(lines.size()) + " segments\n";
    *json = {{"kind", "lines_2d"}, {"segments", lines.size()}};
    return Status::Ok();
  }
  core::LineMap map;
  LINELOC_RETURN_IF_ERROR(core::ReadLineMap(path, &map));
  *text = DescribeLineMap(map, json);
  return Status::Ok();
}

}  // namespace lineloc::app
