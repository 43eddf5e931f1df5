#include "voxel_grid.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <thread>

namespace lineloc::core::internal {

void VoxelHash::Reserve(size_t expected) {
  const size_t capacity = std::bit_ceil(std::max<size_t>(16, 2 * expected));
  keys_.assign(capacity, kEmpty);
  values_.assign(capacity, -1);
  mask_ = capacity - 1;
  shift_ = 64 - std::countr_zero(capacity);
  size_ = 0;
}

void VoxelHash::Grow() {
  std::vector<uint64_t> old_keys = std::move(keys_);
  std::vector<int> old_values = std::move(values_);
  Reserve(old_keys.size());
  for (size_t i = 0; i < old_keys.size(); ++i) {
    if (old_keys[i] == kEmpty) continue;
    bool inserted;
    FindOrInsert(old_keys[i], old_values[i], &inserted);
  }
}

int VoxelHash::FindOrInsert(uint64_t key, int next_index, bool* inserted) {
  if (keys_.empty() || 2 * (size_ + 1) > keys_.size()) Grow();
  size_t slot = Slot(key);
  while (true) {
    const uint64_t k = keys_[slot];
    if (k == key) {
      *inserted = false;
      return values_[slot];
    }
    if (k == kEmpty) {
      keys_[slot] = key;
      values_[slot] = next_index;
      ++size_;
      *inserted = true;
      return next_index;
    }
    slot = (slot + 1) & mask_;
  }
}

int VoxelIndex::FindOrInsert(const Eigen::Vector3i& cell, int next_index, bool* inserted) {
  bool new_block;
  const int block =
      blocks_.FindOrInsert(BlockKey(cell), static_cast<int>(slots_.size() / 64), &new_block);
  if (new_block) slots_.resize(slots_.size() + 64, -1);
  int& slot = slots_[static_cast<size_t>(block) * 64 + Local(cell)];
  *inserted = slot < 0;
  if (*inserted) slot = next_index;
  return slot;
}

void ParallelFor(size_t n, int num_threads, const std::function<void(size_t, size_t)>& body) {
  const size_t threads = std::clamp<size_t>(num_threads, 1, std::max<size_t>(1, n / 1024));
  if (threads <= 1) {
    body(0, n);
    return;
  }
  std::vector<std::thread> workers;
  const size_t chunk = (n + threads - 1) / threads;
  for (size_t t = 0; t < threads; ++t) {
    const size_t begin = t * chunk, end = std::min(n, begin + chunk);
    if (begin < end) workers.emplace_back(body, begin, end);
  }
  for (std::thread& worker : workers) worker.join();
}

namespace {

Eigen::Vector3i CellOf(const Eigen::Vector3f& p, double inverse_size) {
  return {static_cast<int>(std::floor(p.x() * inverse_size)),
          static_cast<int>(std::floor(p.y() * inverse_size)),
          static_cast<int>(std::floor(p.z() * inverse_size))};
}

// Point indices ordered by their 4 x 4 x 4 voxel block (x fastest): inserting them in this order
// touches each block's memory in one go whatever the file's point order (synthetic clouds and
// merged maps come shuffled). Keys in parallel, halves sorted in parallel, then merged.
std::vector<std::pair<uint64_t, uint32_t>> BlockOrder(const std::vector<Eigen::Vector3f>& points,
                                                      double inverse_size, int num_threads) {
  std::vector<std::pair<uint64_t, uint32_t>> order(points.size());
  ParallelFor(points.size(), num_threads, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const Eigen::Vector3i c = CellOf(points[i], inverse_size);
      order[i] = {PackVoxel(c.x() >> 2, c.y() >> 2, c.z() >> 2), static_cast<uint32_t>(i)};
    }
  });
  const size_t middle = order.size() / 2;
  auto half = [&](size_t begin, size_t end) {
    std::sort(order.begin() + begin, order.begin() + end);
  };
  if (num_threads > 1 && order.size() > 4096) {
    std::thread first(half, 0, middle);
    half(middle, order.size());
    first.join();
    std::inplace_merge(order.begin(), order.begin() + middle, order.end());
  } else {
    half(0, order.size());
  }
  return order;
}

}  // namespace

void BuildVoxelCloud(const std::vector<Eigen::Vector3f>& points, double voxel_size, int num_threads,
                     VoxelCloud* voxels) {
  voxels->voxel_size = voxel_size;
  voxels->index.Reserve(points.size() / 4);
  const double inverse = 1.0 / voxel_size;
  const std::vector<std::pair<uint64_t, uint32_t>> order = BlockOrder(points, inverse, num_threads);
  // Points of one block are consecutive: accumulate its 64 cells locally, then emit its voxels.
  // Voxels are thus numbered block by block in key order, so that neighbourhood queries of
  // consecutive voxels touch the same blocks and nearby centroids (cache).
  std::array<Eigen::Vector3d, 64> sums;
  std::array<int, 64> counts;
  std::array<Eigen::Vector3i, 64> cells;
  counts.fill(0);
  for (size_t begin = 0; begin < order.size();) {
    size_t end = begin;
    for (; end < order.size() && order[end].first == order[begin].first; ++end) {
      const Eigen::Vector3f& p = points[order[end].second];
      const Eigen::Vector3i cell = CellOf(p, inverse);
      const int local = VoxelIndex::Local(cell);
      if (counts[local]++ == 0) {
        sums[local] = p.cast<double>();
        cells[local] = cell;
      } else {
        sums[local] += p.cast<double>();
      }
    }
    for (int local = 0; local < 64; ++local) {
      if (counts[local] == 0) continue;
      bool inserted;
      voxels->index.FindOrInsert(cells[local], static_cast<int>(voxels->centroids.size()),
                                 &inserted);
      voxels->centroids.push_back((sums[local] / counts[local]).cast<float>());
      voxels->cells.push_back(cells[local]);
      voxels->counts.push_back(counts[local]);
      counts[local] = 0;
    }
    begin = end;
  }
}

namespace {

// Zeroth, first and second moments of points about a reference point.
struct Moments {
  double count = 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();

  void Add(const Eigen::Vector3d& d) {
    count += 1.0;
    sum += d;
    outer.noalias() += d * d.transpose();
  }
  // Adds moments taken about a reference `shift` away from this one's.
  void AddShifted(const Moments& other, const Eigen::Vector3d& shift) {
    outer += other.outer + other.sum * shift.transpose() + shift * other.sum.transpose() +
             other.count * shift * shift.transpose();
    sum += other.sum + other.count * shift;
    count += other.count;
  }
};

int FloorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

void ComputeVoxelNormals(int cell_voxels, int min_neighbours, int num_threads, VoxelCloud* voxels) {
  const size_t n = voxels->size();
  // Moments of the voxel centroids per normal cell, about the cell's corner.
  VoxelIndex cell_index;
  cell_index.Reserve(n / 2);
  std::vector<Eigen::Vector3i> cells;
  std::vector<Moments> moments;
  std::vector<int> cell_of_voxel(n);
  const double cell_size = cell_voxels * voxels->voxel_size;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3i& v = voxels->cells[i];
    const Eigen::Vector3i c(FloorDiv(v.x(), cell_voxels), FloorDiv(v.y(), cell_voxels),
                            FloorDiv(v.z(), cell_voxels));
    bool inserted;
    const int k = cell_index.FindOrInsert(c, static_cast<int>(cells.size()), &inserted);
    if (inserted) {
      cells.push_back(c);
      moments.emplace_back();
    }
    cell_of_voxel[i] = k;
    moments[k].Add(voxels->centroids[i].cast<double>() - c.cast<double>() * cell_size);
  }
  // PCA over the 3 x 3 x 3 cells around each cell.
  std::vector<Eigen::Vector3f> cell_normals(cells.size(), Eigen::Vector3f::Zero());
  std::vector<float> cell_curvature(cells.size(), 1.0f);
  ParallelFor(cells.size(), num_threads, [&](size_t begin, size_t end) {
    std::array<int, 27> around;
    for (size_t k = begin; k < end; ++k) {
      Moments total;
      cell_index.Neighbourhood(cells[k], &around);
      for (int n = 0; n < 27; ++n) {
        if (around[n] < 0) continue;
        const Eigen::Vector3d shift(n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1);
        total.AddShifted(moments[around[n]], shift * cell_size);
      }
      if (total.count < min_neighbours) continue;
      const Eigen::Vector3d mean = total.sum / total.count;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
      solver.computeDirect(total.outer / total.count - mean * mean.transpose());
      const Eigen::Vector3d lambda = solver.eigenvalues().cwiseMax(0.0);
      if (lambda.sum() <= 0.0) continue;
      cell_normals[k] = solver.eigenvectors().col(0).normalized().cast<float>();
      cell_curvature[k] = static_cast<float>(lambda(0) / lambda.sum());
    }
  });
  voxels->normals.resize(n);
  voxels->curvature.resize(n);
  for (size_t i = 0; i < n; ++i) {
    voxels->normals[i] = cell_normals[cell_of_voxel[i]];
    voxels->curvature[i] = cell_curvature[cell_of_voxel[i]];
  }
}

}  // namespace lineloc::core::internal
