#include "point_splat.h"

#include <algorithm>
#include <cstring>

namespace lineloc::render {

void PointSplat::Resize(int width, int height) {
  width_ = width;
  height_ = height;
  const size_t pixels = static_cast<size_t>(width) * height;
  rgba_.assign(pixels, 0);
  depth_.assign(pixels, 1.0f);
  ids_.assign(pixels, 0);
  touched_ = false;
}

void PointSplat::Clear() {
  if (!touched_) return;
  std::fill(depth_.begin(), depth_.end(), 1.0f);
  std::fill(ids_.begin(), ids_.end(), 0u);
  touched_ = false;
}

// Per point: clip = M (x, y, z, 1); inside when |x|, |y|, |z| <= w; window pixel
// ((x/w + 1) W / 2, (y/w + 1) H / 2), depth (z/w + 1) / 2; a size x size square centred there.
size_t PointSplat::Draw(const PointCloud& cloud, const Eigen::Matrix4f& clip_from_world) {
  const float* m = clip_from_world.data();  // column-major
  const float half_w = 0.5f * width_, half_h = 0.5f * height_;
  const int size = std::clamp(cloud.size_px, 1, 16);
  const int lo = -(size - 1) / 2;
  const bool per_point_color = cloud.colors.size() == cloud.points.size();
  std::uint32_t uniform_rgba;
  std::memcpy(&uniform_rgba, &cloud.color, 4);
  size_t drawn = 0;
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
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
    std::uint32_t rgba = uniform_rgba;
    if (per_point_color) std::memcpy(&rgba, &cloud.colors[i], 4);
    const std::uint32_t id = EncodePickId(cloud.pick, static_cast<std::uint32_t>(i));
    ++drawn;
    for (int dy = lo; dy < lo + size; ++dy) {
      const int yy = py + dy;
      if (yy < 0 || yy >= height_) continue;
      for (int dx = lo; dx < lo + size; ++dx) {
        const int xx = px + dx;
        if (xx < 0 || xx >= width_) continue;
        const size_t k = static_cast<size_t>(yy) * width_ + xx;
        if (depth < depth_[k]) {
          depth_[k] = depth;
          rgba_[k] = rgba;
          ids_[k] = id;
        }
      }
    }
  }
  touched_ = touched_ || drawn > 0;
  return drawn;
}

}  // namespace lineloc::render
