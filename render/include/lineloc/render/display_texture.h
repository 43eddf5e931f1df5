#pragma once

#include <cstdint>
#include <memory>

#include "lineloc/render/image.h"

namespace lineloc::render {

// A GL texture holding an RGB/RGBA/grey Image for display in ImGui (`ImGui::Image(tex.ImGuiId(),
// ...)`): how the GUI shows each view's offscreen render. Needs a current context.
class DisplayTexture {
 public:
  DisplayTexture();
  ~DisplayTexture();
  DisplayTexture(const DisplayTexture&) = delete;
  DisplayTexture& operator=(const DisplayTexture&) = delete;

  // Replaces the texels (reallocating when the size changes); row 0 of `image` is the top.
  void Upload(const Image& image);
  // The texture name as ImGui's ImTextureID (what our ImGui renderer binds).
  void* ImGuiId() const;
  int width() const;
  int height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineloc::render
