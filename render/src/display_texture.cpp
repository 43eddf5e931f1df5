#include "lineloc/render/display_texture.h"

#include <cstdint>

#include "gl_objects.h"

namespace lineloc::render {

struct DisplayTexture::Impl {
  Texture texture;
};

DisplayTexture::DisplayTexture() : impl_(std::make_unique<Impl>()) {}
DisplayTexture::~DisplayTexture() = default;

void DisplayTexture::Upload(const Image& input) {
  if (input.empty()) return;
  Image grey_as_rgb;
  if (input.channels == 1) {
    // GL_RED would show red: expand to RGB.
    grey_as_rgb = {input.width, input.height, 3, {}};
    grey_as_rgb.pixels.reserve(input.pixels.size() * 3);
    for (std::uint8_t v : input.pixels) grey_as_rgb.pixels.insert(grey_as_rgb.pixels.end(), {v, v, v});
  }
  const Image& image = input.channels == 1 ? grey_as_rgb : input;
  const GLenum format = image.channels == 4 ? GL_RGBA : GL_RGB;
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  Texture& t = impl_->texture;
  if (t.width() != image.width || t.height() != image.height) {
    t.Allocate(GL_RGBA8, image.width, image.height, format, GL_UNSIGNED_BYTE, image.pixels.data(),
               GL_LINEAR);
  } else {
    t.Upload(format, GL_UNSIGNED_BYTE, image.pixels.data());
  }
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
}

void* DisplayTexture::ImGuiId() const {
  return reinterpret_cast<void*>(static_cast<std::intptr_t>(impl_->texture.id()));
}

int DisplayTexture::width() const { return impl_->texture.width(); }
int DisplayTexture::height() const { return impl_->texture.height(); }

}  // namespace lineloc::render
