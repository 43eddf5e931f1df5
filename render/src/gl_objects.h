#pragma once

// Owning wrappers of the few GL objects the painters use.

#include "lineloc/render/gl.h"

#include "scene_geometry.h"

#include <string>
#include <vector>

namespace lineloc::render {

// A VAO + VBO of LineVertex (location 0: vec3 position, 1: normalised RGBA8, 2: uint id).
class LineVertexBuffer {
 public:
  LineVertexBuffer();
  ~LineVertexBuffer();
  LineVertexBuffer(const LineVertexBuffer&) = delete;
  LineVertexBuffer& operator=(const LineVertexBuffer&) = delete;

  void Upload(const std::vector<LineVertex>& vertices);
  void Bind() const { gl.BindVertexArray(vao_); }
  int size() const { return size_; }

 private:
  GLuint vao_ = 0, vbo_ = 0;
  int size_ = 0;
};

// A 2D texture; `Allocate` (re)defines storage, `Upload` replaces all texels.
class Texture {
 public:
  Texture();
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;

  void Allocate(GLint internal_format, int width, int height, GLenum format, GLenum type,
                const void* pixels, GLint filter = GL_NEAREST);
  void Upload(GLenum format, GLenum type, const void* pixels) const;
  void Bind(int unit) const;
  GLuint id() const { return id_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  GLuint id_ = 0;
  int width_ = 0, height_ = 0;
};

// The offscreen target: colour RGBA8 (attachment 0), pick id R32UI (attachment 1), depth.
class RenderTarget {
 public:
  RenderTarget();
  ~RenderTarget();
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;

  [[nodiscard]] bool Resize(int width, int height, std::string* error);
  enum class Pass { kColor, kIds };
  // Binds with only the colour (kColor) or only the pick-id (kIds) attachment drawn; sets the
  // viewport. Both share the depth attachment.
  void Bind(Pass pass) const;
  GLuint framebuffer() const { return framebuffer_; }
  GLuint color_texture() const { return color_.id(); }
  int width() const { return color_.width(); }
  int height() const { return color_.height(); }

 private:
  GLuint framebuffer_ = 0;
  Texture color_, ids_, depth_;
};

}  // namespace lineloc::render
