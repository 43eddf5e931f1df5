#include "gl_objects.h"

#include <cstddef>

namespace lineloc::render {

LineVertexBuffer::LineVertexBuffer() {
  gl.GenVertexArrays(1, &vao_);
  gl.GenBuffers(1, &vbo_);
  gl.BindVertexArray(vao_);
  gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  const GLsizei stride = sizeof(LineVertex);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                         reinterpret_cast<const void*>(offsetof(LineVertex, x)));
  gl.EnableVertexAttribArray(1);
  gl.VertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride,
                         reinterpret_cast<const void*>(offsetof(LineVertex, color)));
  gl.EnableVertexAttribArray(2);
  gl.VertexAttribIPointer(2, 1, GL_UNSIGNED_INT, stride,
                          reinterpret_cast<const void*>(offsetof(LineVertex, id)));
  gl.BindVertexArray(0);
}

LineVertexBuffer::~LineVertexBuffer() {
  gl.DeleteBuffers(1, &vbo_);
  gl.DeleteVertexArrays(1, &vao_);
}

void LineVertexBuffer::Upload(const std::vector<LineVertex>& vertices) {
  gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(LineVertex)),
                vertices.empty() ? nullptr : vertices.data(), GL_STATIC_DRAW);
  size_ = static_cast<int>(vertices.size());
}

Texture::Texture() { gl.GenTextures(1, &id_); }
Texture::~Texture() { gl.DeleteTextures(1, &id_); }

void Texture::Allocate(GLint internal_format, int width, int height, GLenum format, GLenum type,
                       const void* pixels, GLint filter) {
  width_ = width;
  height_ = height;
  gl.BindTexture(GL_TEXTURE_2D, id_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, internal_format, width, height, 0, format, type, pixels);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

void Texture::Upload(GLenum format, GLenum type, const void* pixels) const {
  gl.BindTexture(GL_TEXTURE_2D, id_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, format, type, pixels);
}

void Texture::Bind(int unit) const {
  gl.ActiveTexture(GL_TEXTURE0 + unit);
  gl.BindTexture(GL_TEXTURE_2D, id_);
}

RenderTarget::RenderTarget() { gl.GenFramebuffers(1, &framebuffer_); }
RenderTarget::~RenderTarget() { gl.DeleteFramebuffers(1, &framebuffer_); }

bool RenderTarget::Resize(int width, int height, std::string* error) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    if (error) {
      *error = "render size must be 1..16384 pixels, got " + std::to_string(width) + "x" +
               std::to_string(height);
    }
    return false;
  }
  color_.Allocate(GL_RGBA8, width, height, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  ids_.Allocate(GL_R32UI, width, height, GL_RED_INTEGER, GL_UNSIGNED_INT, nullptr);
  depth_.Allocate(GL_DEPTH_COMPONENT24, width, height, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT,
                  nullptr);
  gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_.id(), 0);
  gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, ids_.id(), 0);
  gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth_.id(), 0);
  const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    if (error) *error = "offscreen framebuffer incomplete (status " + std::to_string(status) + ")";
    return false;
  }
  return true;
}

void RenderTarget::Bind(Pass pass) const {
  gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  const GLenum color[] = {GL_COLOR_ATTACHMENT0, GL_NONE};
  const GLenum ids[] = {GL_NONE, GL_COLOR_ATTACHMENT1};
  gl.DrawBuffers(2, pass == Pass::kColor ? color : ids);
  gl.Viewport(0, 0, width(), height());
}

}  // namespace lineloc::render
