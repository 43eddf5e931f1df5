// Point cloud files: .pcd through PCL's reader, .ply with a small reader of our own (PCL's PLY
// reader aborts on some malformed headers), and binary writers for both.
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/io.h"

#include "pcd_header.h"
#include "ply_reader.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#ifdef LINELOC_HAVE_PCL
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#endif

namespace lineloc::core {
namespace {

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

#ifdef LINELOC_HAVE_PCL
// PCL prints its own errors; ours name the file and the expectation, so PCL is quiet meanwhile.
class QuietPcl {
 public:
  QuietPcl() : previous_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(previous_); }

 private:
  pcl::console::VERBOSITY_LEVEL previous_;
};

Status ReadPcd(const std::filesystem::path& path, PointCloud* cloud) {
  // PCL's reader crashes on some malformed headers: check the header before handing it over.
  LINELOC_RETURN_IF_ERROR(internal::CheckPcdHeader(path));
  pcl::PCLPointCloud2 blob;
  int result = -1;
  try {
    QuietPcl quiet;
    pcl::PCDReader reader;
    result = reader.read(path.string(), blob);
  } catch (const std::exception& e) {
    return Status::ParseError(path, 0, std::string("not a readable PCD file: ") + e.what());
  }
  if (result < 0) {
    return Status::ParseError(path, 0,
                              "not a readable PCD file (expected a VERSION/FIELDS/SIZE/TYPE/COUNT/"
                              "WIDTH/HEIGHT/POINTS/DATA header and that many points)");
  }
  for (const char* name : {"x", "y", "z"}) {
    const bool found = std::any_of(blob.fields.begin(), blob.fields.end(),
                                   [&](const pcl::PCLPointField& f) { return f.name == name; });
    if (!found) {
      return Status::ParseError(
          path, 0, std::string("PCD has no field '") + name + "'; expected FIELDS with x y z");
    }
  }
  // WIDTH or HEIGHT 0: fromPCLPointCloud2 would bind a reference to points[0] of an empty vector
  // (UB, found by fuzz_pcd), so an empty cloud stops here.
  if (blob.width == 0 || blob.height == 0 || blob.data.empty()) {
    return Status::ParseError(path, 0, "the cloud has no points (WIDTH x HEIGHT is 0)");
  }
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::fromPCLPointCloud2(blob, xyz);
  cloud->points.resize(xyz.size());
  for (size_t i = 0; i < xyz.size(); ++i) cloud->points[i] = xyz[i].getVector3fMap();
  return Status::Ok();
}
#else
Status ReadPcd(const std::filesystem::path& path, PointCloud*) {
  return Status::Unavailable(path.string() + ": lineloc was built without PCL; .pcd unsupported");
}
#endif

// `header` followed by the points as little-endian float32 x y z, written atomically.
Status WriteBinaryXyz(const std::filesystem::path& path, std::string header,
                      const PointCloud& cloud) {
  const size_t offset = header.size();
  header.resize(offset + cloud.size() * 12);
  for (size_t i = 0; i < cloud.size(); ++i) {
    std::memcpy(&header[offset + 12 * i], cloud.points[i].data(), 12);
  }
  return WriteFileAtomic(path, header);
}

Status WritePcd(const std::filesystem::path& path, const PointCloud& cloud) {
  std::ostringstream out;
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
      << "TYPE F F F\nCOUNT 1 1 1\nWIDTH " << cloud.size() << "\nHEIGHT 1\n"
      << "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << cloud.size() << "\nDATA binary\n";
  return WriteBinaryXyz(path, out.str(), cloud);
}

Status WritePly(const std::filesystem::path& path, const PointCloud& cloud) {
  std::ostringstream out;
  out << "ply\nformat binary_little_endian 1.0\ncomment written by lineloc\nelement vertex "
      << cloud.size() << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  return WriteBinaryXyz(path, out.str(), cloud);
}

}  // namespace

Status ReadPointCloud(const std::filesystem::path& path, PointCloud* cloud) {
  cloud->points.clear();
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    return Status::NotFound(path.string() + ": no such point cloud file");
  }
  const std::string ext = LowerExtension(path);
  Status status;
  if (ext == ".pcd") {
    status = ReadPcd(path, cloud);
  } else if (ext == ".ply") {
    status = internal::ReadPly(path, cloud);
  } else {
    return Status::InvalidArgument(path.string() + ": unknown point cloud extension '" + ext +
                                   "'; expected .pcd or .ply");
  }
  if (!status.ok()) return status;
  if (cloud->empty()) return Status::ParseError(path, 0, "the cloud has no points");
  return Status::Ok();
}

Status WritePointCloud(const std::filesystem::path& path, const PointCloud& cloud) {
  const std::string ext = LowerExtension(path);
  if (ext == ".pcd") return WritePcd(path, cloud);
  if (ext == ".ply") return WritePly(path, cloud);
  return Status::InvalidArgument(path.string() + ": unknown point cloud extension '" + ext +
                                 "'; expected .pcd or .ply");
}

}  // namespace lineloc::core
