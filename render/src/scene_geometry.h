#pragma once

// CPU side of the painters: draw lists -> vertex arrays for the GL programs.

#include "lineloc/render/scene.h"

#include <cstdint>
#include <vector>

namespace lineloc::render {

// The vertex of every untextured program (lines, flat): 20 bytes.
struct LineVertex {
  float x, y, z;
  Rgba color;
  std::uint32_t id;  // EncodePickId(), 0: not pickable
};
static_assert(sizeof(LineVertex) == 20);

// Consecutive vertices drawn with one width.
struct DrawRange {
  int first = 0;
  int count = 0;
  float width_px = 1.0f;
  bool pick_endpoints = false;
  bool depth_write = true;  // false: depth-tested but never hides later geometry (the grid)
  // Large segment sets (over kSpreadSegments) are stored in a spread order: any prefix of the
  // range is a subset spread over the whole set, which a level of detail may draw alone.
  bool spread = false;
};

inline constexpr size_t kSpreadSegments = 4096;

struct LineBatch {
  std::vector<LineVertex> vertices;  // GL_LINES pairs
  std::vector<DrawRange> ranges;
};

// Grid and axes, segment sets, polylines coloured by scalar, frustums: in world coordinates.
LineBatch BuildWorldLines(const Scene& scene);
// Overlay segments at (u, v, 1): drawn with the pixel camera of OverlayClipFromPixel().
LineBatch BuildOverlayLines(const Overlay2d& overlay);
// Overlay points (squares) and label glyphs (stb_easy_font quads) as GL_TRIANGLES at (u, v, 1).
std::vector<LineVertex> BuildOverlayTriangles(const Overlay2d& overlay);

// Clip from image pixels: GlClipFromCvCam with fx = fy = 1, cx = cy = 0, points at z = 1.
Eigen::Matrix4f OverlayClipFromPixel(int width, int height);

}  // namespace lineloc::render
