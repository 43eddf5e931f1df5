#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "lineloc/render/scene.h"

namespace lineloc::render {

// Draws point clouds on the CPU into colour / depth / id buffers of the viewport, with a depth
// test; the renderer composites them with depth, so points and GL geometry occlude each other.
// On llvmpipe this is ~20x cheaper than GL_POINTS (0.35-0.65 us per point, DESIGN.md).
//
// Buffers are in GL window convention: pixel (x, y) from the bottom-left, depth in [0, 1] with
// 1 = empty, exactly what the viewport transform of clip space gives.
class PointSplat {
 public:
  void Resize(int width, int height);
  void Clear();
  // Returns the number of points that landed in the viewport.
  size_t Draw(const PointCloud& cloud, const Eigen::Matrix4f& clip_from_world);

  int width() const { return width_; }
  int height() const { return height_; }
  bool touched() const { return touched_; }
  const std::vector<std::uint32_t>& rgba() const { return rgba_; }  // RGBA8 packed, memory order
  const std::vector<float>& depth() const { return depth_; }
  const std::vector<std::uint32_t>& ids() const { return ids_; }

 private:
  int width_ = 0, height_ = 0;
  bool touched_ = false;
  std::vector<std::uint32_t> rgba_;
  std::vector<float> depth_;
  std::vector<std::uint32_t> ids_;
};

}  // namespace lineloc::render
