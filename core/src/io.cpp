#include "lineloc/core/io.h"

#include "lineloc/core/limits.h"

#include "text_parse.h"
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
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

// True when a '#' line before the first data line contains "[ns]" (the EuRoC column header).
bool HeaderMentionsNanoseconds(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && (line.empty() || line[0] == '#')) {
    if (line.find("[ns]") != std::string::npos) return true;
  }
  return false;
}

}  // namespace

Status ReadFileToString(const std::filesystem::path& path, std::string* content) {
  LINELOC_RETURN_IF_ERROR(limits::CheckRegularFile(path, limits::kMaxWholeFileBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Unavailable(path.string() + ": cannot open for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  *content = buffer.str();
  return Status::Ok();
}

// Write-temp-then-rename: the content goes to a fresh `path.tmp.<pid>.<n>` in the same folder,
// is flushed to disk (fsync), then renamed over `path`. A failure at any step removes the temp
// file and leaves the old `path` untouched; it is an I/O error (Status::IoError), not bad input.
Status WriteFileAtomic(const std::filesystem::path& path, const std::string& content) {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  const std::string tmp = path.string() + ".tmp." + std::to_string(::getpid()) + "." +
                          std::to_string(counter.fetch_add(1));
  auto fail = [&](const std::string& what, int error) {
    ::unlink(tmp.c_str());
    return Status::IoError(path.string() + ": " + what + ": " + std::strerror(error) +
                           (error == ENOSPC ? " (disk full)" : ""));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return fail("cannot create a temporary file", errno);
  size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : EIO;
      ::close(fd);
      return fail("write failed", error);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    return fail("write failed", error);
  }
  if (::close(fd) != 0) return fail("write failed", errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) return fail("cannot replace the file", errno);
  return Status::Ok();
}

Status WriteFolderAtomic(const std::filesystem::path& dir,
                         const std::function<Status(const std::filesystem::path& tmp)>& write) {
  namespace fs = std::filesystem;
  const fs::path clean = dir.lexically_normal();
  const fs::path target = clean.filename().empty() ? clean.parent_path() : clean;
  const std::string pid = std::to_string(::getpid());
  const fs::path tmp = target.string() + ".partial." + pid, old = target.string() + ".old." + pid;
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) return Status::IoError(tmp.string() + ": cannot create the folder: " + ec.message());
  const Status status = write(tmp);
  if (!status.ok()) {
    fs::remove_all(tmp, ec);
    return status;
  }
  const bool had_old = fs::exists(target, ec);
  if (had_old) fs::rename(target, old, ec);
  if (!ec) fs::rename(tmp, target, ec);
  if (ec) {
    const std::string message = ec.message();
    if (had_old && !fs::exists(target)) fs::rename(old, target, ec);
    fs::remove_all(tmp, ec);
    return Status::IoError(target.string() + ": cannot replace the folder: " + message);
  }
  if (had_old) fs::remove_all(old, ec);
  return Status::Ok();
}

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
  {
    std::ifstream head(path);
    std::string first;
    bool too_long = false;
    if (internal::GetBoundedLine(head, &first, limits::kMaxLineBytes, &too_long) &&
        first.rfind('#', 0) == 0) {
      ParseFrameHeader(first, trajectory);
    }
  }
  std::string line;
  std::vector<double> v;
  while (reader.Next(&line)) {
    LINELOC_RETURN_IF_ERROR(ParseNumbers(reader, line, 8, 8, &v));
    LINELOC_RETURN_IF_ERROR(CheckSortedStamp(reader, *trajectory, v[0]));
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    LINELOC_RETURN_IF_ERROR(CheckQuaternion(reader, q));
    trajectory->poses.push_back({v[0], Rigid3d(q, Eigen::Vector3d(v[1], v[2], v[3]))});
  }
  LINELOC_RETURN_IF_ERROR(reader.EndStatus());
  if (trajectory->poses.empty()) {
    return Status::ParseError(path, 0, "no poses; expected `t tx ty tz qx qy qz qw` per line");
  }
  return Status::Ok();
}

Status WriteTumTrajectory(const std::filesystem::path& path, const Trajectory& trajectory) {
  std::string out = "# " + trajectory.source_frame + " in " + trajectory.target_frame +
                    ": timestamp(s) tx ty tz qx qy qz qw\n";
  char buffer[256];
  for (const StampedPose& p : trajectory.poses) {
    const Eigen::Quaterniond& q = p.pose.rotation;
    const Eigen::Vector3d& t = p.pose.translation;
    std::snprintf(buffer, sizeof(buffer), "%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.time_s,
                  t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    out += buffer;
  }
  return WriteFileAtomic(path, out);
}

Status ReadEurocGroundTruth(const std::filesystem::path& path, Trajectory* trajectory) {
  LineReader reader(path);
  LINELOC_RETURN_IF_ERROR(reader.Open());
  trajectory->poses.clear();
  trajectory->target_frame = "world";
  trajectory->source_frame = "body";
  {
    std::ifstream head(path);
    std::string first;
    bool too_long = false;
    if (internal::GetBoundedLine(head, &first, limits::kMaxLineBytes, &too_long) &&
        first.rfind('#', 0) == 0) {
      ParseFrameHeader(first, trajectory);
    }
  }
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
  std::string out = "# " + trajectory.source_frame + " in " + trajectory.target_frame + "\n" +
                    "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],"
                    "q_RS_y [],q_RS_z []\n";
  char buffer[256];
  for (const StampedPose& p : trajectory.poses) {
    const Eigen::Quaterniond& q = p.pose.rotation;
    const Eigen::Vector3d& t = p.pose.translation;
    std::snprintf(buffer, sizeof(buffer), "%lld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n",
                  static_cast<long long>(std::llround(p.time_s * 1e9)), t.x(), t.y(), t.z(), q.w(),
                  q.x(), q.y(), q.z());
    out += buffer;
  }
  return WriteFileAtomic(path, out);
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
  std::string out;
  for (const StampedPose& p : trajectory.poses) {
    const Eigen::Matrix3d r = p.pose.rotation.toRotationMatrix();
    const Eigen::Vector3d& t = p.pose.translation;
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) out += FormatDouble(r(row, col), 12) + " ";
      out += FormatDouble(t[row], 12) + (row < 2 ? " " : "\n");
    }
  }
  return WriteFileAtomic(path, out);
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

Status WriteTrajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                       TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kEuroc:
      return WriteEurocTrajectory(path, trajectory);
    case TrajectoryFormat::kKitti:
      return WriteKittiTrajectory(path, trajectory);
    case TrajectoryFormat::kTum:
      break;
  }
  return WriteTumTrajectory(path, trajectory);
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
