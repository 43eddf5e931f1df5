#include "mesh_painter.h"

#include <algorithm>
#include <cstddef>

namespace lineloc::render {
namespace {

struct MeshVertex {
  float position[3];
  float normal[3];
  float uvl[3];  // u, v, texture layer
};
static_assert(sizeof(MeshVertex) == 36);

void Attribute(GLuint location, size_t offset) {
  gl.EnableVertexAttribArray(location);
  gl.VertexAttribPointer(location, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                         reinterpret_cast<const void*>(offset));
}

// The textures as layers of one GL_R8 array (first channel of each image); missing or
// mis-sized layers stay mid grey.
std::vector<std::uint8_t> PackLayers(const std::vector<Image>& textures, int w, int h) {
  std::vector<std::uint8_t> texels(static_cast<size_t>(w) * h * textures.size(), 128);
  for (size_t layer = 0; layer < textures.size(); ++layer) {
    const Image& image = textures[layer];
    if (image.width != w || image.height != h || image.channels < 1) continue;
    std::uint8_t* dst = texels.data() + layer * w * h;
    for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i)
      dst[i] = image.pixels[i * image.channels];
  }
  return texels;
}

}  // namespace

std::unique_ptr<MeshPainter> MeshPainter::Create(std::string* error) {
  std::unique_ptr<MeshPainter> painter(new MeshPainter());
  painter->program_ = Program::Create(BuiltinProgramSpec("mesh"), error);
  if (!painter->program_) return nullptr;
  gl.GenVertexArrays(1, &painter->vao_);
  gl.GenBuffers(1, &painter->vbo_);
  gl.GenBuffers(1, &painter->ebo_);
  gl.GenTextures(1, &painter->texture_);
  gl.BindVertexArray(painter->vao_);
  gl.BindBuffer(GL_ARRAY_BUFFER, painter->vbo_);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, painter->ebo_);
  Attribute(0, offsetof(MeshVertex, position));
  Attribute(1, offsetof(MeshVertex, normal));
  Attribute(2, offsetof(MeshVertex, uvl));
  gl.BindVertexArray(0);
  return painter;
}

MeshPainter::~MeshPainter() {
  gl.DeleteTextures(1, &texture_);
  gl.DeleteBuffers(1, &ebo_);
  gl.DeleteBuffers(1, &vbo_);
  gl.DeleteVertexArrays(1, &vao_);
}

void MeshPainter::SetMesh(const TexturedMesh& mesh) {
  index_count_ = 0;
  const size_t n = mesh.positions.size();
  if (mesh.empty() || mesh.normals.size() != n || mesh.uvs.size() != n || mesh.layers.size() != n ||
      mesh.textures.empty()) {
    return;
  }
  std::vector<MeshVertex> vertices(n);
  for (size_t i = 0; i < n; ++i) {
    vertices[i] = {{mesh.positions[i].x(), mesh.positions[i].y(), mesh.positions[i].z()},
                   {mesh.normals[i].x(), mesh.normals[i].y(), mesh.normals[i].z()},
                   {mesh.uvs[i].x(), mesh.uvs[i].y(), mesh.layers[i]}};
  }
  gl.BindVertexArray(vao_);
  gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(n * sizeof(MeshVertex)), vertices.data(),
                GL_STATIC_DRAW);
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                mesh.indices.data(), GL_STATIC_DRAW);
  gl.BindVertexArray(0);
  const int w = mesh.textures[0].width, h = mesh.textures[0].height;
  const std::vector<std::uint8_t> texels = PackLayers(mesh.textures, w, h);
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, texture_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_R8, w, h, static_cast<GLsizei>(mesh.textures.size()), 0,
                GL_RED, GL_UNSIGNED_BYTE, texels.data());
  gl.GenerateMipmap(GL_TEXTURE_2D_ARRAY);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
  lights_.assign(mesh.lights.begin(),
                 mesh.lights.begin() + std::min<size_t>(mesh.lights.size(), kMaxMeshLights));
  light_power_ = mesh.light_power;
  ambient_ = mesh.ambient;
  index_count_ = static_cast<int>(mesh.indices.size());
}

void MeshPainter::Draw(const Eigen::Matrix4f& clip_from_world, const Eigen::Vector3f& eye) const {
  if (index_count_ == 0) return;
  program_->Use();
  program_->Set("u_clip_from_world", clip_from_world);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, texture_);
  program_->Set("u_textures", 0);
  program_->Set("u_lights", lights_);
  program_->Set("u_light_count", static_cast<int>(lights_.size()));
  program_->Set("u_light_power", light_power_);
  program_->Set("u_ambient", ambient_);
  program_->Set("u_exposure", exposure_);
  program_->Set("u_eye", std::vector<Eigen::Vector3f>{eye});
  gl.BindVertexArray(vao_);
  gl.DrawElementsBaseVertex(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr, 0);
  gl.BindVertexArray(0);
}

}  // namespace lineloc::render
