#pragma once

// The lit, textured mesh painter (TexturedMesh): one interleaved vertex buffer, one index
// buffer, one mipmapped 2D array texture with repeat wrapping; program `mesh`.

#include "lineloc/render/program.h"
#include "lineloc/render/scene.h"

#include <memory>
#include <string>

namespace lineloc::render {

class MeshPainter {
 public:
  static std::unique_ptr<MeshPainter> Create(std::string* error);
  ~MeshPainter();
  MeshPainter(const MeshPainter&) = delete;
  MeshPainter& operator=(const MeshPainter&) = delete;

  // Uploads the mesh and its textures (once per scene); an empty mesh draws nothing.
  void SetMesh(const TexturedMesh& mesh);
  void set_exposure(float exposure) { exposure_ = exposure; }
  // Draws with depth test and write as set by the caller; eye = camera centre in the world.
  void Draw(const Eigen::Matrix4f& clip_from_world, const Eigen::Vector3f& eye) const;

 private:
  MeshPainter() = default;
  std::unique_ptr<Program> program_;
  unsigned int vao_ = 0, vbo_ = 0, ebo_ = 0, texture_ = 0;
  int index_count_ = 0;
  std::vector<Eigen::Vector3f> lights_;
  float light_power_ = 0, ambient_ = 0, exposure_ = 1.0f;
};

}  // namespace lineloc::render
