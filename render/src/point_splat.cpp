#include "point_splat.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <thread>

namespace lineloc::render {
namespace {

constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

// Spreads the low 10 bits of v to every third bit.
std::uint32_t SpreadBits(std::uint32_t v) {
  v &= 0x3ff;
  v = (v | (v << 16)) & 0x030000ff;
  v = (v | (v << 8)) & 0x0300f00f;
  v = (v | (v << 4)) & 0x030c30c3;
  v = (v | (v << 2)) & 0x09249249;
  return v;
}

// *slot = min(*slot, key); with kShared, safe against other splat threads (relaxed: only the final
// minimum matters, read after the threads are joined).
template <bool kShared>
void KeepMin(std::uint64_t* slot, std::uint64_t key) {
  if constexpr (!kShared) {
    *slot = std::min(*slot, key);
    return;
  }
  std::atomic_ref<std::uint64_t> value(*slot);
  std::uint64_t current = value.load(std::memory_order_relaxed);
  while (key < current && !value.compare_exchange_weak(current, key, std::memory_order_relaxed)) {
  }
}

std::uint32_t Pack(Rgba color) {
  std::uint32_t packed;
  std::memcpy(&packed, &color, 4);
  return packed;
}

}  // namespace

// FNV-1a over the clouds' points, colours, sizes and pick kinds: SetClouds skips the Morton
// sort when the GUI re-sends an unchanged cloud with a changed scene.
static std::uint64_t Fingerprint(const std::vector<PointCloud>& clouds) {
  std::uint64_t hash = 1469598103934665603ull;
  auto mix = [&hash](const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; i += 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, p + i, std::min<size_t>(8, bytes - i));
      hash = (hash ^ word) * 1099511628211ull;
    }
  };
  for (const PointCloud& cloud : clouds) {
    mix(cloud.points.data(), cloud.points.size() * sizeof(Eigen::Vector3f));
    mix(cloud.colors.data(), cloud.colors.size() * sizeof(Rgba));
    const int header[3] = {cloud.size_px, static_cast<int>(cloud.pick),
                           static_cast<int>(cloud.points.size())};
    mix(header, sizeof(header));
    mix(&cloud.color, sizeof(Rgba));
  }
  return hash;
}

void PointSplat::SetClouds(const std::vector<PointCloud>& clouds) {
  const std::uint64_t fingerprint = Fingerprint(clouds);
  if (fingerprint == fingerprint_ && !ranges_.empty()) return;
  fingerprint_ = fingerprint;
  positions_.clear();
  rgba_.clear();
  ids_.clear();
  ranges_.clear();
  for (const PointCloud& cloud : clouds) {
    if (cloud.points.empty()) continue;
    Eigen::AlignedBox3f bounds;
    for (const Eigen::Vector3f& p : cloud.points) bounds.extend(p);
    const Eigen::Vector3f scale = (1023.0f / bounds.sizes().array().max(1e-6f)).matrix();
    std::vector<std::pair<std::uint32_t, std::uint32_t>> order(cloud.points.size());
    for (size_t i = 0; i < cloud.points.size(); ++i) {
      const Eigen::Vector3f cell = (cloud.points[i] - bounds.min()).cwiseProduct(scale);
      const std::uint32_t code = SpreadBits(static_cast<std::uint32_t>(cell.x())) |
                                 (SpreadBits(static_cast<std::uint32_t>(cell.y())) << 1) |
                                 (SpreadBits(static_cast<std::uint32_t>(cell.z())) << 2);
      order[i] = {code, static_cast<std::uint32_t>(i)};
    }
    std::sort(order.begin(), order.end());
    const bool per_point_color = cloud.colors.size() == cloud.points.size();
    const Range range{positions_.size(), positions_.size() + order.size(),
                      std::clamp(cloud.size_px, 1, 16)};
    for (const auto& [code, index] : order) {
      positions_.push_back(cloud.points[index]);
      rgba_.push_back(Pack(per_point_color ? cloud.colors[index] : cloud.color));
      ids_.push_back(EncodePickId(cloud.pick, index));
    }
    ranges_.push_back(range);
  }
}

void PointSplat::Resize(int width, int height) {
  width_ = width;
  height_ = height;
  const size_t pixels = static_cast<size_t>(width) * height;
  keys_.assign(pixels, kEmpty);
  resolved_.assign(2 * pixels, 0);
}

// Large clouds are split into contiguous (Morton-ordered, so spatially compact) chunks over half
// the hardware threads (the other half rasterises the lines flushed before, in llvmpipe); the
// per-pixel minimum is an atomic compare-and-swap, so the result is the same as one thread's.
size_t PointSplat::Draw(const Eigen::Matrix4f& clip_from_world, bool ids, size_t budget) {
  std::fill(keys_.begin(), keys_.end(), kEmpty);
  constexpr size_t kMinPointsPerThread = 200000;
  const size_t stride =
      budget > 0 && positions_.size() > budget ? (positions_.size() + budget - 1) / budget : 1;
  const size_t wanted =
      threads_ > 0 ? threads_ : std::min(std::thread::hardware_concurrency() / 2, 4u);
  const size_t threads = std::clamp<size_t>(
      wanted, 1, std::max<size_t>(positions_.size() / stride / kMinPointsPerThread, 1));
  std::vector<size_t> drawn(threads, 0);
  auto work = [&](size_t t) {
    for (const Range& range : ranges_) {
      const size_t n = range.end - range.begin;
      const Range chunk{range.begin + n * t / threads, range.begin + n * (t + 1) / threads,
                        range.size_px};
      drawn[t] += threads > 1 ? SplatRange<true>(chunk, range.begin, stride, clip_from_world)
                              : SplatRange<false>(chunk, range.begin, stride, clip_from_world);
    }
  };
  std::vector<std::thread> workers;
  for (size_t t = 1; t < threads; ++t) workers.emplace_back(work, t);
  work(0);
  for (std::thread& worker : workers) worker.join();
  Resolve(ids);
  size_t total = 0;
  for (size_t n : drawn) total += n;
  return total;
}

// Per point: clip = M (x, y, z, 1); inside when |x|, |y|, |z| <= w; window pixel
// ((x/w + 1) W / 2, (y/w + 1) H / 2), depth (z/w + 1) / 2; a size x size square centred there.
template <bool kShared>
size_t PointSplat::SplatRange(const Range& range, size_t cloud_begin, size_t stride,
                              const Eigen::Matrix4f& clip_from_world) {
  const float* m = clip_from_world.data();  // column-major
  const float half_w = 0.5f * width_, half_h = 0.5f * height_;
  const int size = range.size_px;
  const int lo = -(size - 1) / 2;
  size_t drawn = 0;
  // The cloud's points cloud_begin + j stride: the same subset however it is split over threads.
  const size_t first = cloud_begin + (range.begin - cloud_begin + stride - 1) / stride * stride;
  for (size_t i = first; i < range.end; i += stride) {
    const Eigen::Vector3f& p = positions_[i];
    const float w = m[3] * p.x() + m[7] * p.y() + m[11] * p.z() + m[15];
    if (!(w > 1e-6f)) continue;
    const float inv_w = 1.0f / w;
    const float x = (m[0] * p.x() + m[4] * p.y() + m[8] * p.z() + m[12]) * inv_w;
    const float y = (m[1] * p.x() + m[5] * p.y() + m[9] * p.z() + m[13]) * inv_w;
    const float z = (m[2] * p.x() + m[6] * p.y() + m[10] * p.z() + m[14]) * inv_w;
    if (x < -1.0f || x >= 1.0f || y < -1.0f || y >= 1.0f || z < -1.0f || z > 1.0f) continue;
    const int px = static_cast<int>((x + 1.0f) * half_w);
    const int py = static_cast<int>((y + 1.0f) * half_h);
    const float depth = 0.5f * z + 0.5f;
    std::uint32_t depth_bits;  // positive floats order like their bit patterns
    std::memcpy(&depth_bits, &depth, 4);
    const std::uint64_t key = (std::uint64_t{depth_bits} << 32) | i;
    ++drawn;
    if (size == 1) {
      KeepMin<kShared>(&keys_[static_cast<size_t>(py) * width_ + px], key);
      continue;
    }
    for (int yy = std::max(py + lo, 0); yy < std::min(py + lo + size, height_); ++yy) {
      for (int xx = std::max(px + lo, 0); xx < std::min(px + lo + size, width_); ++xx) {
        KeepMin<kShared>(&keys_[static_cast<size_t>(yy) * width_ + xx], key);
      }
    }
  }
  return drawn;
}

void PointSplat::Resolve(bool ids) {
  constexpr std::uint32_t kOneBits = 0x3f800000u;  // 1.0f
  const std::vector<std::uint32_t>& values = ids ? ids_ : rgba_;
  for (size_t k = 0; k < keys_.size(); ++k) {
    const std::uint64_t key = keys_[k];
    if (key == kEmpty) {
      resolved_[2 * k + 1] = kOneBits;
      continue;
    }
    resolved_[2 * k] = values[static_cast<std::uint32_t>(key)];
    resolved_[2 * k + 1] = static_cast<std::uint32_t>(key >> 32);
  }
}

}  // namespace lineloc::render
