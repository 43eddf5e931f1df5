#pragma once

#include "lineloc/core/status.h"

#include <Eigen/Core>

#include <filesystem>
#include <vector>

namespace lineloc::core {

// An unorganised point cloud in metres, in whatever frame the file uses (for prior maps: the map
// frame). Points may hold NaN or Inf after reading; ExtractLines drops them and counts them.
struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  // Where the scanner stood for each station of a terrestrial scan, same frame, when known
  // (`lineloc extract-lines --viewpoints`; `lineloc synth` writes them). Extraction uses them to
  // tell the edges of occlusion shadows from real edges; the readers leave them empty.
  std::vector<Eigen::Vector3d> viewpoints;

  size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
};

// Reads x, y, z of every point of a .pcd (ascii, binary or binary_compressed, through PCL) or .ply
// (ascii, binary_little_endian or binary_big_endian; the vertex element with float or double
// x y z) file. Other fields are ignored. Bad files are errors naming the file and what was
// expected; a file with no points is an error.
[[nodiscard]] Status ReadPointCloud(const std::filesystem::path& path, PointCloud* cloud);

// Scanner viewpoints (the stations of a terrestrial scan): `x y z` per line, metres, '#'
// comments; at most kMaxViewpoints.
constexpr int kMaxViewpoints = 10000;
[[nodiscard]] Status ReadViewpoints(const std::filesystem::path& path,
                                    std::vector<Eigen::Vector3d>* viewpoints);
[[nodiscard]] Status WriteViewpoints(const std::filesystem::path& path,
                                     const std::vector<Eigen::Vector3d>& viewpoints);

// Writes a binary .pcd (x y z float) or binary little-endian .ply, chosen by the extension.
[[nodiscard]] Status WritePointCloud(const std::filesystem::path& path, const PointCloud& cloud);

}  // namespace lineloc::core
