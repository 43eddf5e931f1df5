#pragma once

// The documented bounds every reader checks before it allocates: sizes and counts from a file
// header are compared with these and with the file's own size, so no input makes lineloc
// allocate more than the file could hold (docs/limits.md lists them).

#include "lineloc/core/status.h"

#include <cstdint>
#include <filesystem>
#include <string>

namespace lineloc::core::limits {

// Images and windows: width and height in pixels (camera resolution, --size, decoded images).
constexpr int kMaxImageSide = 16384;
// One line of a text file (line maps, trajectories, csv, PCD/PLY ascii rows), bytes.
constexpr std::size_t kMaxLineBytes = 1 << 20;
// A whole file read into memory (YAML, JSON), bytes.
constexpr std::uintmax_t kMaxWholeFileBytes = 256u << 20;
// Points of a point cloud (PCD, PLY): 2^31 (24 GB as float xyz would not fit this machine).
constexpr long long kMaxCloudPoints = 1LL << 31;
// LZF (PCD binary_compressed) expands at most ~132x (a 2-byte back-reference copies 264 bytes).
constexpr long long kMaxLzfExpansion = 132;
// A position in a trajectory (TUM, EuRoC, KITTI), metres per axis: 1000 km. A ground truth
// with a 1e300 coordinate overflowed the path length and the ATE to inf (and exited 0).
constexpr double kMaxCoordinateM = 1e6;

// "`what` is WxH; expected 1..16384 pixels each" unless both sides lie in [1, kMaxImageSide].
Status CheckImageSize(long long width, long long height, const std::string& what);

// Parses "WxH" exactly (digits only, no sign, no trailing text), each side in
// [min_side, max_side] (max_side <= kMaxImageSide).
Status ParseImageSize(const std::string& text, int min_side, int max_side, int* width, int* height);

// The file is a regular file (not a device, FIFO or folder) of at most `max_bytes`.
Status CheckRegularFile(const std::filesystem::path& path, std::uintmax_t max_bytes,
                        std::uintmax_t* size = nullptr);

}  // namespace lineloc::core::limits
