#pragma once

#include "lineloc/render/scene.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace lineloc::render {

// Draws point clouds on the CPU with a depth test; the renderer composites the result with
// gl_FragDepth, so points and GL geometry occlude each other. On llvmpipe this is far cheaper
// than GL_POINTS (0.35-0.65 us per point, DESIGN.md).
//
// SetClouds stores the points in Morton (Z-curve) order of a 1024^3 grid over their bounds, so
// consecutive points land on nearby pixels. Each pixel keeps one 64-bit key, window depth bits
// << 32 | point number: the nearest point wins with one integer compare. Resolve then writes,
// in GL window convention (pixel (x, y) from the bottom-left), one (value, depth bits) pair per
// pixel: value = the packed RGBA8 colour, or the pick id for the ID pass; depth 1.0 = empty.
class PointSplat {
 public:
  void SetClouds(const std::vector<PointCloud>& clouds);
  void Resize(int width, int height);
  // Splats every cloud and resolves colours (or pick ids); returns the number of points inside
  // the view volume. With `budget` > 0 and more points than that, only every k-th point of each
  // cloud in Morton order is drawn, k = ceil(points / budget): a level of detail whose points
  // are spread over the cloud like the whole (one per run of k neighbours on the Z-curve).
  size_t Draw(const Eigen::Matrix4f& clip_from_world, bool ids, size_t budget = 0);

  // Threads for clouds of more than 200k points; 0: half the hardware threads (at most 4).
  void set_threads(int threads) { threads_ = threads; }
  size_t size() const { return positions_.size(); }
  const std::vector<std::uint32_t>& resolved() const { return resolved_; }

 private:
  struct Range {
    size_t begin, end;
    int size_px;
  };
  // kShared: other threads write the same keys (atomic minimum), else a plain minimum.
  // Points cloud_begin + j stride of `range` (a part of the cloud starting at cloud_begin).
  template <bool kShared>
  size_t SplatRange(const Range& range, size_t cloud_begin, size_t stride,
                    const Eigen::Matrix4f& clip_from_world);
  void Resolve(bool ids);

  int width_ = 0, height_ = 0;
  int threads_ = 0;
  std::vector<Eigen::Vector3f> positions_;  // all clouds, each in Morton order
  std::vector<std::uint32_t> rgba_;         // per point, packed Rgba
  std::vector<std::uint32_t> ids_;          // per point, EncodePickId(kind, original index)
  std::vector<Range> ranges_;
  std::uint64_t fingerprint_ = 0;        // of the clouds last given to SetClouds
  std::vector<std::uint64_t> keys_;      // per pixel
  std::vector<std::uint32_t> resolved_;  // per pixel: value, depth bits
};

}  // namespace lineloc::render
