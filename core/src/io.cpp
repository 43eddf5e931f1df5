#include "lineloc/core/io.h"

#include "lineloc/core/limits.h"
#include "lineloc/core/output.h"

#include "text_parse.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>

namespace lineloc::core {
namespace {

using internal::LineReader;
using internal::ParseNumbers;

// Shorter map segments have no direction (a line map's endpoints are metres apart).
constexpr double kMinSegmentLengthM = 1e-6;

std::string FormatDouble(double v, int precision = 9) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", precision, v);
  return buffer;
}

// Frames from a header such as "# body in map: timestamp(s) tx ...".
void ParseFrameHeader(const std::string& line, Trajectory* trajectory) {
  const size_t hash = line.find('#');
  if (hash == std::string::npos) return;
  std::istringstream in(line.substr(hash + 1));
  std::string source, in_word, target;
  in >> source >> in_word >> target;
  if (in_word != "in" || source.empty() || target.empty()) return;
  if (!target.empty() && target.back() == ':') target.pop_back();
  trajectory->source_frame = source;
  trajectory->target_frame = target;
}

// The frames from the file's first line when it is a '#' comment (read with a bounded line).
void ReadFrameHeader(const std::filesystem::path& path, Trajectory* trajectory) {
  std::ifstream head(path);
  std::string first;
  bool too_long = false;
  if (internal::GetBoundedLine(head, &first, limits::kMaxLineBytes, &too_long) &&
      first.rfind('#', 0) == 0) {
    ParseFrameHeader(first, trajectory);
  }
}

Status CheckSortedStamp(const LineReader& reader, const Trajectory& trajectory, double t) {
  if (!trajectory.poses.empty() && t <= trajectory.poses.back().time_s) {
    return reader.Error("timestamp " + FormatDouble(t, 17) +
                        " is not after the previous one; expected strictly increasing timestamps");
  }
  return Status::Ok();
}

Status CheckQuaternion(const LineReader& reader, const Eigen::Quaterniond& q) {
  const double n = q.norm();
  if (n < 0.5 || n > 1.5) {
    return reader.Error("quaternion has norm " + FormatDouble(n, 4) +
                        ", expected a unit quaternion");
  }
  return Status::Ok();
}

Status CheckPosition(const LineReader& reader, const Eigen::Vector3d& p) {
  if (!(p.cwiseAbs().maxCoeff() <= limits::kMaxCoordinateM)) {
    return reader.Error("position (" + FormatDouble(p.x(), 6) + ", " + FormatDouble(p.y(), 6) +
                        ", " + FormatDouble(p.z(), 6) +
                        ") is out of range; expected metres within +-" +
                        FormatDouble(limits::kMaxCoordinateM, 6) + " on each axis");
  }
  return Status::Ok();
}

// True when a '#' line before the first data line contains "[ns]" (the EuRoC column header).
bool HeaderMentionsNanoseconds(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  bool too_long = false;
  while (internal::GetBoundedLine(in, &line, limits::kMaxLineBytes, &too_long) &&
         (line.empty() || line[0] == '#')) {
    if (line.find("[ns]") != std::string::npos) return true;
  }
  return false;
}

}  // namespace

Status ReadLineMap(const std::filesystem::path& path, LineMap* map) {
  LineReader reader(path);
  LINELOC_RETURN_IF_ERROR(reader.Open());
  map->segments.clear();
  std::string line;
  std::vector<double> v;
  while (reader.Next(&line)) {
    LINELOC_RETURN_IF_ERROR(ParseNumbers(reader, line, 6, 6, &v));
    const Eigen::Vector3d p1(v[0], v[1], v[2]), p2(v[3], v[4], v[5]);
    if (!((p2 - p1).norm() > kMinSegmentLengthM)) {
      return reader.Error("the segment has zero length; expected two distinct endpoints");
    }
    map->segments.emplace_back(p1, p2);
  }
  LINELOC_RETURN_IF_ERROR(reader.EndStatus());
  if (map->segments.empty()) {
    return Status::ParseError(path, 0, "no line segments; expected `x1 y1 z1 x2 y2 z2` per line");
  }
  return Status::Ok();
}

Status WriteLineMap(const std::filesystem::path& path, const LineMap& map) {
  std::string out;
  for (const Segment3d& s : map.segments) {
    out += FormatDouble(s.p1.x()) + " " + FormatDouble(s.p1.y()) + " " + FormatDouble(s.p1.z()) +
           " " + FormatDouble(s.p2.x()) + " " + FormatDouble(s.p2.y()) + " " +
           FormatDouble(s.p2.z()) + "\n";
  }
  return WriteFileAtomic(path, out);
}

Status ReadLines2d(const std::filesystem::path& path, std::vector<Segment2d>* lines) {
  LineReader reader(path);
  LINELOC_RETURN_IF_ERROR(reader.Open());
  lines->clear();
  std::string line;
  std::vector<double> v;
  while (reader.Next(&line)) {
    LINELOC_RETURN_IF_ERROR(ParseNumbers(reader, line, 4, 4, &v));
    lines->emplace_back(Eigen::Vector2d(v[0], v[1]), Eigen::Vector2d(v[2], v[3]));
  }
  return reader.EndStatus();
}

Status WriteLines2d(const std::filesystem::path& path, const std::vector<Segment2d>& lines) {
  std::string out;
  for (const Segment2d& s : lines) {
    out += FormatDouble(s.p1.x(), 8) + " " + FormatDouble(s.p1.y(), 8) + " " +
           FormatDouble(s.p2.x(), 8) + " " + FormatDouble(s.p2.y(), 8) + "\n";
  }
  return WriteFileAtomic(path, out);
}

Status ReadTumTrajectory(const std::filesystem::path& path, Trajectory* trajectory) {
  LineReader reader(path);
  LINELOC_RETURN_IF_ERROR(reader.Open());
  trajectory->poses.clear();
  ReadFrameHeader(path, trajectory);
  std::string line;
  std::vector<double> v;
  while (reader.Next(&line)) {
    LINELOC_RETURN_IF_ERROR(ParseNumbers(reader, line, 8, 8, &v));
    LINELOC_RETURN_IF_ERROR(CheckSortedStamp(reader, *trajectory, v[0]));
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    LINELOC_RETURN_IF_ERROR(CheckQuaternion(reader, q));
    LINELOC_RETURN_IF_ERROR(CheckPosition(reader, Eigen::Vector3d(v[1], v[2], v[3])));
    trajectory->poses.push_back({v[0], Rigid3d(q, Eigen::Vector3d(v[1], v[2], v[3]))});
  }
  LINELOC_RETURN_IF_ERROR(reader.EndStatus());
  if (trajectory->poses.empty()) {
    return Status::ParseError(path, 0, "no poses; expected `t tx ty tz qx qy qz qw` per line");
  }
  return Status::Ok();
}

Status WriteTumTrajectory(const std::filesystem::path& path, const Trajectory& trajectory) {
  return WriteTrajectory(path, trajectory, TrajectoryFormat::kTum);
}

Status ReadEurocGroundTruth(const std::filesystem::path& path, Trajectory* trajectory) {
  LineReader reader(path);
  LINELOC_RETURN_IF_ERROR(reader.Open());
  trajectory->poses.clear();
  trajectory->target_frame = "world";
  trajectory->source_frame = "body";
  ReadFrameHeader(path, trajectory);
  std::string line;
  std::vector<double> v;
  while (reader.Next(&line)) {
    std::vector<std::string_view> fields;
    size_t empty = 0;
    if (!internal::SplitCsvFields(line, &fields, &empty)) {
      return reader.Error("field " + std::to_string(empty) +
                          " is empty; expected `timestamp_ns, px, py, pz, qw, qx, qy, qz, ...`");
    }
    long long stamp_ns = 0;
    if (fields.empty() || !internal::ParseInt64(fields[0], &stamp_ns)) {
      return reader.Error("expected an integer timestamp in nanoseconds in column 1");
    }
    LINELOC_RETURN_IF_ERROR(ParseNumbers(reader, line, 8, static_cast<size_t>(-1), &v));
    const double t = static_cast<double>(stamp_ns) * 1e-9;
    LINELOC_RETURN_IF_ERROR(CheckSortedStamp(reader, *trajectory, t));
    const Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);
    LINELOC_RETURN_IF_ERROR(CheckQuaternion(reader, q));
    LINELOC_RETURN_IF_ERROR(CheckPosition(reader, Eigen::Vector3d(v[1], v[2], v[3])));
    trajectory->poses.push_back({t, Rigid3d(q, Eigen::Vector3d(v[1], v[2], v[3]))});
  }
  LINELOC_RETURN_IF_ERROR(reader.EndStatus());
  if (trajectory->poses.empty()) {
    return Status::ParseError(path, 0,
                              "no poses; expected `timestamp_ns, px, py, pz, qw, qx, qy, qz, ...`");
  }
  return Status::Ok();
}

Status WriteEurocTrajectory(const std::filesystem::path& path, const Trajectory& trajectory) {
  return WriteTrajectory(path, trajectory, TrajectoryFormat::kEuroc);
}

Status ReadKittiTrajectory(const std::filesystem::path& path, Trajectory* trajectory) {
  LineReader reader(path);
  LINELOC_RETURN_IF_ERROR(reader.Open());
  trajectory->poses.clear();
  std::string line;
  std::vector<double> v;
  while (reader.Next(&line)) {
    LINELOC_RETURN_IF_ERROR(ParseNumbers(reader, line, 12, 12, &v));
    Eigen::Matrix3d r;
    r << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
    const double error = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
    if (error > 1e-4 || r.determinant() < 0) {
      return reader.Error("the 3x4 matrix's left 3x3 block is not a rotation (|R^T R - I| = " +
                          FormatDouble(error, 3) + "); expected KITTI `r11 r12 r13 tx r21 ... tz`");
    }
    const double t = static_cast<double>(trajectory->poses.size());
    LINELOC_RETURN_IF_ERROR(CheckPosition(reader, Eigen::Vector3d(v[3], v[7], v[11])));
    trajectory->poses.push_back(
        {t, Rigid3d(Eigen::Quaterniond(r).normalized(), Eigen::Vector3d(v[3], v[7], v[11]))});
  }
  LINELOC_RETURN_IF_ERROR(reader.EndStatus());
  if (trajectory->poses.empty()) {
    return Status::ParseError(path, 0, "no poses; expected 12 numbers (KITTI 3x4) per line");
  }
  return Status::Ok();
}

Status WriteKittiTrajectory(const std::filesystem::path& path, const Trajectory& trajectory) {
  return WriteTrajectory(path, trajectory, TrajectoryFormat::kKitti);
}

namespace {
constexpr std::pair<TrajectoryFormat, const char*> kTrajectoryFormatNames[] = {
    {TrajectoryFormat::kTum, "tum"},
    {TrajectoryFormat::kEuroc, "euroc"},
    {TrajectoryFormat::kKitti, "kitti"}};
}  // namespace

const char* TrajectoryFormatName(TrajectoryFormat format) {
  for (const auto& [value, name] : kTrajectoryFormatNames) {
    if (value == format) return name;
  }
  return "?";
}

bool ParseTrajectoryFormat(const std::string& name, TrajectoryFormat* format) {
  for (const auto& [value, known] : kTrajectoryFormatNames) {
    if (name == known) {
      *format = value;
      return true;
    }
  }
  return false;
}

std::string TrajectoryHeader(const Trajectory& frames, TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kEuroc:
      return "# " + frames.source_frame + " in " + frames.target_frame + "\n" +
             "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],"
             "q_RS_y [],q_RS_z []\n";
    case TrajectoryFormat::kKitti:
      return "";
    case TrajectoryFormat::kTum:
      break;
  }
  return "# " + frames.source_frame + " in " + frames.target_frame +
         ": timestamp(s) tx ty tz qx qy qz qw\n";
}

std::string TrajectoryRow(const StampedPose& p, TrajectoryFormat format) {
  const Eigen::Quaterniond& q = p.pose.rotation;
  const Eigen::Vector3d& t = p.pose.translation;
  char buffer[256];
  switch (format) {
    case TrajectoryFormat::kEuroc:
      std::snprintf(buffer, sizeof(buffer), "%lld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n",
                    static_cast<long long>(std::llround(p.time_s * 1e9)), t.x(), t.y(), t.z(),
                    q.w(), q.x(), q.y(), q.z());
      return buffer;
    case TrajectoryFormat::kKitti: {
      const Eigen::Matrix3d r = q.toRotationMatrix();
      std::string out;
      for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) out += FormatDouble(r(row, col), 12) + " ";
        out += FormatDouble(t[row], 12) + (row < 2 ? " " : "\n");
      }
      return out;
    }
    case TrajectoryFormat::kTum:
      break;
  }
  std::snprintf(buffer, sizeof(buffer), "%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.time_s,
                t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  return buffer;
}

Status WriteTrajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                       TrajectoryFormat format) {
  std::string out = TrajectoryHeader(trajectory, format);
  for (const StampedPose& p : trajectory.poses) out += TrajectoryRow(p, format);
  return WriteFileAtomic(path, out);
}

Status ReadTrajectory(const std::filesystem::path& path, Trajectory* trajectory) {
  LineReader reader(path);
  LINELOC_RETURN_IF_ERROR(reader.Open());
  std::string line;
  if (!reader.Next(&line)) {
    LINELOC_RETURN_IF_ERROR(reader.EndStatus());
    return Status::ParseError(path, 0, "empty file; expected a TUM, EuRoC or KITTI trajectory");
  }
  const auto fields = internal::SplitFields(line);
  long long stamp = 0;
  const bool comma = line.find(',') != std::string::npos;
  // Nanosecond stamps: large integers, or small ones under a header that says "[ns]" (a
  // simulated sequence starts at 0).
  const bool euroc = comma && !fields.empty() && internal::ParseInt64(fields[0], &stamp) &&
                     (stamp > 100000000000LL || HeaderMentionsNanoseconds(path));
  if (euroc) return ReadEurocGroundTruth(path, trajectory);
  if (!comma && fields.size() == 12) return ReadKittiTrajectory(path, trajectory);
  return ReadTumTrajectory(path, trajectory);
}

}  // namespace lineloc::core
