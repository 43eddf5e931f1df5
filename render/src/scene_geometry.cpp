#include "scene_geometry.h"

#include <stb/stb_easy_font.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>

namespace lineloc::render {
namespace {

void AddSegment(const Eigen::Vector3f& a, const Eigen::Vector3f& b, Rgba color, std::uint32_t id,
                std::vector<LineVertex>* out) {
  out->push_back({a.x(), a.y(), a.z(), color, id});
  out->push_back({b.x(), b.y(), b.z(), color, id});
}

// Runs `add` (which appends vertices) and records them as one range of `width_px`.
template <typename AddVertices>
void AddRange(float width_px, bool pick_endpoints, LineBatch* batch, AddVertices add) {
  DrawRange range;
  range.first = static_cast<int>(batch->vertices.size());
  add(&batch->vertices);
  range.count = static_cast<int>(batch->vertices.size()) - range.first;
  range.width_px = width_px;
  range.pick_endpoints = pick_endpoints;
  if (range.count > 0) batch->ranges.push_back(range);
}

void MarkLastRangeUnderlay(LineBatch* batch) {
  if (!batch->ranges.empty()) batch->ranges.back().depth_write = false;
}

void AddGrid(const Grid& grid, LineBatch* batch) {
  if (!grid.visible) return;
  const float extent = grid.spacing_m * grid.half_count;
  AddRange(1.0f, false, batch, [&](std::vector<LineVertex>* out) {
    for (int i = -grid.half_count; i <= grid.half_count; ++i) {
      const float s = i * grid.spacing_m;
      AddSegment({s, -extent, grid.z_m}, {s, extent, grid.z_m}, grid.color, 0, out);
      AddSegment({-extent, s, grid.z_m}, {extent, s, grid.z_m}, grid.color, 0, out);
    }
  });
  MarkLastRangeUnderlay(batch);
  if (!grid.axes) return;
  AddRange(3.0f, false, batch, [&](std::vector<LineVertex>* out) {
    const float l = grid.axes_length_m;
    const Eigen::Vector3f o(0, 0, grid.z_m + 1e-3f);
    AddSegment(o, o + Eigen::Vector3f(l, 0, 0), {230, 60, 60, 255}, 0, out);
    AddSegment(o, o + Eigen::Vector3f(0, l, 0), {60, 210, 60, 255}, 0, out);
    AddSegment(o, o + Eigen::Vector3f(0, 0, l), {70, 110, 255, 255}, 0, out);
  });
  MarkLastRangeUnderlay(batch);
}

// A step coprime with n near n / golden ratio: j -> j * step mod n visits every index once, and
// each prefix of that order is spread evenly over 0..n-1 (a Weyl sequence).
size_t SpreadStep(size_t n) {
  size_t step = std::max<size_t>(1, static_cast<size_t>(0.6180339887 * n));
  while (std::gcd(step, n) != 1) ++step;
  return step;
}

void AddSegments(const Segments3d& set, LineBatch* batch) {
  const size_t count = set.endpoints.size() / 2;
  const bool spread = count > kSpreadSegments;
  const size_t step = spread ? SpreadStep(count) : 1;
  AddRange(set.width_px, set.pick_endpoints && set.pick != PickKind::kNone, batch,
           [&](std::vector<LineVertex>* out) {
             for (size_t j = 0; j < count; ++j) {
               const size_t i = spread ? j * step % count : j;
               const Rgba color = i < set.colors.size() ? set.colors[i] : set.color;
               const std::uint32_t index =
                   i < set.pick_indices.size() ? set.pick_indices[i] : static_cast<uint32_t>(i);
               AddSegment(set.endpoints[2 * i], set.endpoints[2 * i + 1], color,
                          EncodePickId(set.pick, index), out);
             }
           });
  if (spread && !batch->ranges.empty()) batch->ranges.back().spread = true;
}

void AddPolyline(const Polyline& line, LineBatch* batch) {
  float lo = line.scalar_min, hi = line.scalar_max;
  if (lo == hi && !line.scalars.empty()) {
    const auto [min_it, max_it] = std::minmax_element(line.scalars.begin(), line.scalars.end());
    lo = *min_it;
    hi = *max_it;
  }
  const bool by_scalar = line.scalars.size() == line.points.size();
  AddRange(line.width_px, false, batch, [&](std::vector<LineVertex>* out) {
    for (size_t i = 0; i + 1 < line.points.size(); ++i) {
      Rgba color = line.color;
      if (by_scalar) {
        const float mean = 0.5f * (line.scalars[i] + line.scalars[i + 1]);
        color = ColorMap(hi > lo ? (mean - lo) / (hi - lo) : 0.5f);
      }
      AddSegment(line.points[i], line.points[i + 1], color,
                 EncodePickId(line.pick, static_cast<uint32_t>(i)), out);
    }
  });
}

void AddFrustum(const Frustum& frustum, LineBatch* batch) {
  const Intrinsics& k = frustum.intrinsics;
  const std::array<Eigen::Vector2d, 4> corners_px = {
      Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(k.width - 0.5, -0.5),
      Eigen::Vector2d(k.width - 0.5, k.height - 0.5), Eigen::Vector2d(-0.5, k.height - 0.5)};
  std::array<Eigen::Vector3f, 4> corners;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d ray((corners_px[i].x() - k.cx) / k.fx, (corners_px[i].y() - k.cy) / k.fy,
                              1.0);
    corners[i] = (frustum.world_from_cam * (ray * frustum.depth_m)).cast<float>();
  }
  const Eigen::Vector3f centre = frustum.world_from_cam.translation().cast<float>();
  const std::uint32_t id = EncodePickId(PickKind::kFrustum, frustum.pick_index);
  AddRange(frustum.width_px, false, batch, [&](std::vector<LineVertex>* out) {
    for (int i = 0; i < 4; ++i) {
      AddSegment(centre, corners[i], frustum.color, id, out);
      AddSegment(corners[i], corners[(i + 1) % 4], frustum.color, id, out);
    }
  });
}

}  // namespace

LineBatch BuildWorldLines(const Scene& scene) {
  LineBatch batch;
  AddGrid(scene.grid, &batch);
  for (const Segments3d& set : scene.segments) AddSegments(set, &batch);
  for (const Polyline& line : scene.polylines) AddPolyline(line, &batch);
  for (const Frustum& frustum : scene.frustums) AddFrustum(frustum, &batch);
  return batch;
}

LineBatch BuildOverlayLines(const Overlay2d& overlay) {
  LineBatch batch;
  AddRange(overlay.segment_width_px, true, &batch, [&](std::vector<LineVertex>* out) {
    for (const Overlay2d::Segment& s : overlay.segments) {
      AddSegment({s.start.x(), s.start.y(), 1.0f}, {s.end.x(), s.end.y(), 1.0f}, s.color,
                 EncodePickId(PickKind::kOverlaySegment, s.pick_index), out);
    }
  });
  return batch;
}

std::vector<LineVertex> BuildOverlayTriangles(const Overlay2d& overlay) {
  std::vector<LineVertex> out;
  auto add_quad = [&out](const Eigen::Vector2f& lo, const Eigen::Vector2f& hi, Rgba color,
                         std::uint32_t id) {
    const LineVertex a{lo.x(), lo.y(), 1, color, id}, b{hi.x(), lo.y(), 1, color, id},
        c{hi.x(), hi.y(), 1, color, id}, d{lo.x(), hi.y(), 1, color, id};
    out.insert(out.end(), {a, b, c, a, c, d});
  };
  for (const Overlay2d::Point& p : overlay.points) {
    const Eigen::Vector2f half(0.5f * p.size_px, 0.5f * p.size_px);
    add_quad(p.position - half, p.position + half, p.color,
             EncodePickId(PickKind::kOverlayPoint, p.pick_index));
  }
  std::vector<char> glyphs(1 << 16);
  for (const Overlay2d::Label& label : overlay.labels) {
    std::string text = label.text;
    const int quads = stb_easy_font_print(0, 0, text.data(), nullptr, glyphs.data(),
                                          static_cast<int>(glyphs.size()));
    if (label.background.a != 0) {
      const Eigen::Vector2f size(stb_easy_font_width(text.data()),
                                 stb_easy_font_height(text.data()));
      const Eigen::Vector2f margin(2.0f, 2.0f);
      add_quad(label.position - label.scale * margin,
               label.position + label.scale * (size + margin), label.background, 0);
    }
    // stb_easy_font vertices: x y z float, rgba bytes (16 bytes), four per quad.
    for (int q = 0; q < quads; ++q) {
      const float* v0 = reinterpret_cast<const float*>(glyphs.data() + (4 * q) * 16);
      const float* v2 = reinterpret_cast<const float*>(glyphs.data() + (4 * q + 2) * 16);
      const Eigen::Vector2f lo = label.position + label.scale * Eigen::Vector2f(v0[0], v0[1]);
      const Eigen::Vector2f hi = label.position + label.scale * Eigen::Vector2f(v2[0], v2[1]);
      add_quad(lo, hi, label.color, 0);
    }
  }
  return out;
}

Eigen::Matrix4f OverlayClipFromPixel(int width, int height) {
  Intrinsics pixel_camera;
  pixel_camera.width = width;
  pixel_camera.height = height;
  return GlClipFromCvCam(pixel_camera, 0.5, 2.0).cast<float>();
}

std::uint32_t EncodePickId(PickKind kind, std::uint32_t index) {
  if (kind == PickKind::kNone) return 0;
  return (static_cast<std::uint32_t>(kind) << 28) | (std::min(index, kMaxPickIndex));
}

PickId DecodePickId(std::uint32_t encoded) {
  PickId id;
  id.kind = static_cast<PickKind>(encoded >> 28);
  id.part = static_cast<PickPart>((encoded >> 26) & 3u);
  id.index = encoded & kMaxPickIndex;
  return id;
}

// Viridis sampled at 9 stops, linearly interpolated.
Rgba ColorMap(float t) {
  static constexpr std::uint8_t kStops[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},
                                                {44, 113, 142}, {33, 144, 141}, {39, 173, 129},
                                                {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
  const float x = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f) * 8.0f;
  const int i = std::min(static_cast<int>(x), 7);
  const float f = x - i;
  Rgba color;
  color.r =
      static_cast<std::uint8_t>(std::lround(kStops[i][0] + f * (kStops[i + 1][0] - kStops[i][0])));
  color.g =
      static_cast<std::uint8_t>(std::lround(kStops[i][1] + f * (kStops[i + 1][1] - kStops[i][1])));
  color.b =
      static_cast<std::uint8_t>(std::lround(kStops[i][2] + f * (kStops[i + 1][2] - kStops[i][2])));
  return color;
}

}  // namespace lineloc::render
