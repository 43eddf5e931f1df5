#pragma once

// Damage tracking for the ImGui layer: which framebuffer pixels can differ between two frames.
// A GUI that shows the same draw lists over unchanged view textures need not composite again;
// when one window changed (a hover, a counter, a moving map view), only its rectangle is redrawn.
// The redrawn region gets exactly the pixels of a full redraw: it is cleared and every draw list
// is drawn again in order, scissored to it, and rasterisation and blending are per pixel.

#include <cstdint>
#include <vector>

struct ImDrawData;

namespace lineloc::render {

// Framebuffer pixels [x0, x1) x [y0, y1), origin top left.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  int area() const { return empty() ? 0 : (x1 - x0) * (y1 - y0); }
  // The smallest rectangle holding both (an empty one adds nothing).
  PixelRect Union(const PixelRect& other) const;
  bool operator==(const PixelRect& other) const = default;
};

// One ImGui draw list of a frame: a hash of everything it draws (vertices, indices, commands,
// texture names) and the pixels it can touch (the union of its commands' clip rectangles).
struct DrawListDigest {
  std::uint64_t hash = 0;
  PixelRect bounds;
  std::vector<std::uint64_t> textures;   // texture names its commands sample
  std::vector<PixelRect> texture_clips;  // the clip rectangle of each, same order
  bool has_callback = false;             // a user callback may draw anything: always damaged
};

struct FrameDigest {
  int framebuffer_width = 0, framebuffer_height = 0;
  std::vector<DrawListDigest> lists;  // in draw order
};

// Digests the draw data for a framebuffer of the given size (DisplayPos / DisplaySize map to it).
FrameDigest DigestDrawData(const ImDrawData& draw_data, int framebuffer_width,
                           int framebuffer_height);

// The pixels that may differ from `before` to `now`, when the textures named in
// `changed_textures` were re-rendered in between: the old and new bounds of every draw list whose
// hash changed, plus the clip rectangle of every command sampling a changed texture. The whole
// framebuffer when the size or the number of lists changed; empty when nothing did.
PixelRect DamageBetween(const FrameDigest& before, const FrameDigest& now,
                        const std::vector<std::uint64_t>& changed_textures);

}  // namespace lineloc::render
