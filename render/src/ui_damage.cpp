#include "lineloc/render/ui_damage.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lineloc::render {
namespace {

// FNV-1a over 8-byte words (a short tail is zero-padded).
void Mix(std::uint64_t* hash, const void* data, size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; i += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, p + i, std::min<size_t>(8, bytes - i));
    *hash = (*hash ^ word) * 1099511628211ull;
  }
}

}  // namespace

PixelRect PixelRect::Union(const PixelRect& other) const {
  if (other.empty()) return *this;
  if (empty()) return other;
  return {std::min(x0, other.x0), std::min(y0, other.y0), std::max(x1, other.x1),
          std::max(y1, other.y1)};
}

// A clip rectangle (display units) in framebuffer pixels, widened to whole pixels plus one on
// every side: the renderer's scissor truncates, so this holds every pixel the command can touch.
static PixelRect ClipToPixels(const ImVec4& clip, const ImVec2& origin, const ImVec2& scale,
                              int width, int height) {
  const PixelRect r{static_cast<int>(std::floor((clip.x - origin.x) * scale.x)) - 1,
                    static_cast<int>(std::floor((clip.y - origin.y) * scale.y)) - 1,
                    static_cast<int>(std::ceil((clip.z - origin.x) * scale.x)) + 1,
                    static_cast<int>(std::ceil((clip.w - origin.y) * scale.y)) + 1};
  return {std::clamp(r.x0, 0, width), std::clamp(r.y0, 0, height), std::clamp(r.x1, 0, width),
          std::clamp(r.y1, 0, height)};
}

FrameDigest DigestDrawData(const ImDrawData& draw_data, int framebuffer_width,
                           int framebuffer_height) {
  FrameDigest digest;
  digest.framebuffer_width = framebuffer_width;
  digest.framebuffer_height = framebuffer_height;
  const ImVec2 size = draw_data.DisplaySize;
  if (size.x <= 0 || size.y <= 0) return digest;
  const ImVec2 scale(framebuffer_width / size.x, framebuffer_height / size.y);
  for (int n = 0; n < draw_data.CmdListsCount; ++n) {
    const ImDrawList& list = *draw_data.CmdLists[n];
    DrawListDigest d;
    d.hash = 1469598103934665603ull;
    Mix(&d.hash, list.VtxBuffer.Data, list.VtxBuffer.Size * sizeof(ImDrawVert));
    Mix(&d.hash, list.IdxBuffer.Data, list.IdxBuffer.Size * sizeof(ImDrawIdx));
    for (const ImDrawCmd& cmd : list.CmdBuffer) {
      const std::uint64_t texture =
          static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(cmd.TextureId));
      const unsigned fields[3] = {cmd.VtxOffset, cmd.IdxOffset, cmd.ElemCount};
      Mix(&d.hash, &cmd.ClipRect, sizeof(cmd.ClipRect));
      Mix(&d.hash, fields, sizeof(fields));
      Mix(&d.hash, &texture, sizeof(texture));
      if (cmd.UserCallback != nullptr) d.has_callback = true;
      const PixelRect clip = ClipToPixels(cmd.ClipRect, draw_data.DisplayPos, scale,
                                          framebuffer_width, framebuffer_height);
      d.bounds = d.bounds.Union(clip);
      d.textures.push_back(texture);
      d.texture_clips.push_back(clip);
    }
    digest.lists.push_back(std::move(d));
  }
  return digest;
}

PixelRect DamageBetween(const FrameDigest& before, const FrameDigest& now,
                        const std::vector<std::uint64_t>& changed_textures) {
  const PixelRect all{0, 0, now.framebuffer_width, now.framebuffer_height};
  if (before.framebuffer_width != now.framebuffer_width ||
      before.framebuffer_height != now.framebuffer_height ||
      before.lists.size() != now.lists.size()) {
    return all;
  }
  PixelRect damage;
  for (size_t i = 0; i < now.lists.size(); ++i) {
    const DrawListDigest& a = before.lists[i];
    const DrawListDigest& b = now.lists[i];
    if (a.hash != b.hash || !(a.bounds == b.bounds) || b.has_callback) {
      damage = damage.Union(a.bounds).Union(b.bounds);
      continue;
    }
    for (size_t c = 0; c < b.textures.size(); ++c) {
      if (std::find(changed_textures.begin(), changed_textures.end(), b.textures[c]) !=
          changed_textures.end()) {
        damage = damage.Union(b.texture_clips[c]);
      }
    }
  }
  return damage;
}

}  // namespace lineloc::render
