#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace lineloc::core::internal {

// Integer voxel coordinates packed into 64 bits: 21 bits per axis, offset by 2^20.
constexpr int kVoxelAxisBits = 21;
constexpr int64_t kVoxelAxisOffset = int64_t{1} << 20;

inline uint64_t PackVoxel(int64_t ix, int64_t iy, int64_t iz) {
  const uint64_t mask = (uint64_t{1} << kVoxelAxisBits) - 1;
  return (static_cast<uint64_t>(ix + kVoxelAxisOffset) & mask) |
         ((static_cast<uint64_t>(iy + kVoxelAxisOffset) & mask) << kVoxelAxisBits) |
         ((static_cast<uint64_t>(iz + kVoxelAxisOffset) & mask) << (2 * kVoxelAxisBits));
}

inline Eigen::Vector3i UnpackVoxel(uint64_t key) {
  const uint64_t mask = (uint64_t{1} << kVoxelAxisBits) - 1;
  return {static_cast<int>(static_cast<int64_t>(key & mask) - kVoxelAxisOffset),
          static_cast<int>(static_cast<int64_t>((key >> kVoxelAxisBits) & mask) - kVoxelAxisOffset),
          static_cast<int>(static_cast<int64_t>(key >> (2 * kVoxelAxisBits)) - kVoxelAxisOffset)};
}

// Open-addressing hash map from packed voxel key to voxel index (linear probing).
class VoxelHash {
 public:
  void Reserve(size_t expected);
  // Index of `key`, inserting `next_index` if absent; *inserted says which.
  int FindOrInsert(uint64_t key, int next_index, bool* inserted);
  // Index of `key` or -1.
  int Find(uint64_t key) const {
    size_t slot = Slot(key);
    while (true) {
      const uint64_t k = keys_[slot];
      if (k == key) return values_[slot];
      if (k == kEmpty) return -1;
      slot = (slot + 1) & mask_;
    }
  }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t{0};
  size_t Slot(uint64_t key) const {
    return static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_) & mask_;
  }
  void Grow();
  std::vector<uint64_t> keys_;
  std::vector<int> values_;
  size_t mask_ = 0;
  int shift_ = 64;
  size_t size_ = 0;
};

// Cell -> index map: a hash of 4 x 4 x 4 blocks of cells, each block a dense array of 64
// indices. Neighbouring cells share blocks, so neighbourhood queries stay in cache (a flat hash
// of cells scatters them over a table far larger than the cache).
class VoxelIndex {
 public:
  void Reserve(size_t expected_cells) {
    blocks_.Reserve(expected_cells / 8);
    slots_.clear();
  }
  int FindOrInsert(const Eigen::Vector3i& cell, int next_index, bool* inserted);
  int Find(const Eigen::Vector3i& cell) const {
    const int block = blocks_.Find(BlockKey(cell));
    if (block < 0) return -1;
    return slots_[static_cast<size_t>(block) * 64 + Local(cell)];
  }
  // Indices of the 27 cells of the 3 x 3 x 3 neighbourhood of `cell` (-1 where empty), dx
  // fastest, then dy, then dz; the centre is (*out)[13]. Looks each block up once.
  void Neighbourhood(const Eigen::Vector3i& cell, std::array<int, 27>* out) const {
    uint64_t cached_key = ~uint64_t{0};
    int cached_block = -1;
    int k = 0;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx, ++k) {
          const Eigen::Vector3i c = cell + Eigen::Vector3i(dx, dy, dz);
          const uint64_t key = BlockKey(c);
          if (key != cached_key) {
            cached_key = key;
            cached_block = blocks_.Find(key);
          }
          (*out)[k] =
              cached_block < 0 ? -1 : slots_[static_cast<size_t>(cached_block) * 64 + Local(c)];
        }
      }
    }
  }

  // Position of a cell in its block, 0..63.
  static int Local(const Eigen::Vector3i& c) {
    return (c.x() & 3) | ((c.y() & 3) << 2) | ((c.z() & 3) << 4);
  }

 private:
  static uint64_t BlockKey(const Eigen::Vector3i& c) {
    return PackVoxel(c.x() >> 2, c.y() >> 2, c.z() >> 2);  // arithmetic shift: floor(c / 4)
  }
  VoxelHash blocks_;
  std::vector<int> slots_;
};

// The down-sampled cloud: one centroid per occupied voxel, with its normal from the voxels
// around it.
struct VoxelCloud {
  double voxel_size = 0.0;
  std::vector<Eigen::Vector3i> cells;
  std::vector<Eigen::Vector3f> centroids;
  std::vector<int> counts;
  VoxelIndex index;  // cell -> voxel index
  // Filled by ComputeVoxelNormals: unit normal (zero when too few neighbours) and surface
  // variation lambda0 / (lambda0 + lambda1 + lambda2) in [0, 1/3] (1 when no normal).
  std::vector<Eigen::Vector3f> normals;
  std::vector<float> curvature;

  size_t size() const { return centroids.size(); }
  int Find(const Eigen::Vector3i& cell) const { return index.Find(cell); }
};

// Centroids of the finite points per voxel of edge `voxel_size` (metres). The cloud must fit in
// 2^21 voxels per axis (checked by the caller).
void BuildVoxelCloud(const std::vector<Eigen::Vector3f>& points, double voxel_size, int num_threads,
                     VoxelCloud* voxels);

// PCA normals of the voxel centroids in the 3 x 3 x 3 block of normal cells (cubes of
// cell_voxels voxels) around each voxel's cell; every voxel of a cell shares its normal. Needs at
// least min_neighbours voxels in the block. Moments are summed once per cell, so a normal costs
// 27 lookups however many voxels the block holds.
void ComputeVoxelNormals(int cell_voxels, int min_neighbours, int num_threads, VoxelCloud* voxels);

// Runs body(begin, end) on `num_threads` threads over [0, n) in contiguous chunks.
void ParallelFor(size_t n, int num_threads, const std::function<void(size_t, size_t)>& body);

}  // namespace lineloc::core::internal
