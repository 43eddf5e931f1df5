#include "voxel_grid.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <thread>

#include <Eigen/Eigenvalues>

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

void BuildVoxelCloud(const std::vector<Eigen::Vector3f>& points, double voxel_size,
                     VoxelCloud* voxels) {
  voxels->voxel_size = voxel_size;
  voxels->index.Reserve(points.size() / 4);
  std::vector<Eigen::Vector3d> sums;
  const double inverse = 1.0 / voxel_size;
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector3i cell(static_cast<int>(std::floor(p.x() * inverse)),
                               static_cast<int>(std::floor(p.y() * inverse)),
                               static_cast<int>(std::floor(p.z() * inverse)));
    bool inserted;
    const int index = voxels->index.FindOrInsert(PackVoxel(cell.x(), cell.y(), cell.z()),
                                                 static_cast<int>(sums.size()), &inserted);
    if (inserted) {
      sums.push_back(p.cast<double>());
      voxels->cells.push_back(cell);
      voxels->counts.push_back(1);
    } else {
      sums[index] += p.cast<double>();
      ++voxels->counts[index];
    }
  }
  // Voxels in key order (x fastest, then y, then z): neighbourhood queries of consecutive voxels
  // then touch the same hash slots and nearby centroids, which keeps them in cache.
  std::vector<std::pair<uint64_t, int>> order(sums.size());
  for (size_t i = 0; i < sums.size(); ++i) {
    const Eigen::Vector3i& c = voxels->cells[i];
    order[i] = {PackVoxel(c.x(), c.y(), c.z()), static_cast<int>(i)};
  }
  std::sort(order.begin(), order.end());
  std::vector<Eigen::Vector3i> cells(sums.size());
  std::vector<int> counts(sums.size());
  voxels->centroids.resize(sums.size());
  voxels->index.Reserve(sums.size());
  for (size_t k = 0; k < order.size(); ++k) {
    const int i = order[k].second;
    cells[k] = voxels->cells[i];
    counts[k] = voxels->counts[i];
    voxels->centroids[k] = (sums[i] / counts[k]).cast<float>();
    bool inserted;
    voxels->index.FindOrInsert(order[k].first, static_cast<int>(k), &inserted);
  }
  voxels->cells.swap(cells);
  voxels->counts.swap(counts);
}

namespace {

std::vector<Eigen::Vector3i> SphereOffsets(int radius) {
  std::vector<Eigen::Vector3i> offsets;
  const int limit = radius * radius + radius;  // a little rounder than the cube, fuller than r^2
  for (int dz = -radius; dz <= radius; ++dz) {
    for (int dy = -radius; dy <= radius; ++dy) {
      for (int dx = -radius; dx <= radius; ++dx) {
        if (dx * dx + dy * dy + dz * dz <= limit) offsets.emplace_back(dx, dy, dz);
      }
    }
  }
  return offsets;
}

}  // namespace

void ComputeVoxelNormals(int radius, int min_neighbours, int num_threads, VoxelCloud* voxels) {
  const size_t n = voxels->size();
  voxels->normals.assign(n, Eigen::Vector3f::Zero());
  voxels->curvature.assign(n, 1.0f);
  const std::vector<Eigen::Vector3i> offsets = SphereOffsets(radius);
  ParallelFor(n, num_threads, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      // Covariance about the voxel's own centroid (numerically safe; shifted to the mean below).
      const Eigen::Vector3f origin = voxels->centroids[i];
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
      int count = 0;
      for (const Eigen::Vector3i& offset : offsets) {
        const int j = voxels->Find(voxels->cells[i] + offset);
        if (j < 0) continue;
        const Eigen::Vector3d d = (voxels->centroids[j] - origin).cast<double>();
        sum += d;
        outer.noalias() += d * d.transpose();
        ++count;
      }
      if (count < min_neighbours) continue;
      const Eigen::Vector3d mean = sum / count;
      const Eigen::Matrix3d covariance = outer / count - mean * mean.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
      solver.computeDirect(covariance);
      const Eigen::Vector3d lambda = solver.eigenvalues().cwiseMax(0.0);
      const double total = lambda.sum();
      if (total <= 0.0) continue;
      voxels->normals[i] = solver.eigenvectors().col(0).normalized().cast<float>();
      voxels->curvature[i] = static_cast<float>(lambda(0) / total);
    }
  });
}

}  // namespace lineloc::core::internal
