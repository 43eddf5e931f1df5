#pragma once

#include "lineloc/render/gl.h"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace lineloc::render {

// A GL program built from embedded shader files (shaders/*.vert|geom|frag), with the uniforms
// it uses declared in C++: creation fails when a declared uniform is missing from the linked
// program, so the null context checks the names without a GPU.
struct ProgramSpec {
  std::string name;
  std::string vertex;    // embedded file names
  std::string geometry;  // empty: no geometry stage
  std::string fragment;
  std::vector<std::string> uniforms;
  std::string defines;  // GLSL lines inserted after #version, e.g. "#define LINELOC_PICK 1\n"
};

// Every program the renderer uses (lines, lines_pick, flat, image, splat, imgui).
const std::vector<ProgramSpec>& BuiltinProgramSpecs();
const ProgramSpec& BuiltinProgramSpec(std::string_view name);

class Program {
 public:
  // Compiles and links; nullptr with the shader log or the missing uniform in `error`.
  static std::unique_ptr<Program> Create(const ProgramSpec& spec, std::string* error);
  ~Program();
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  void Use() const;
  GLuint id() const { return id_; }
  // Location of a declared uniform; aborts (a programmer error) for an undeclared one.
  GLint Location(std::string_view uniform) const;
  void Set(std::string_view uniform, const Eigen::Matrix4f& value) const;
  void Set(std::string_view uniform, const Eigen::Vector2f& value) const;
  void Set(std::string_view uniform, const Eigen::Vector4f& value) const;
  void Set(std::string_view uniform, float value) const;
  void Set(std::string_view uniform, int value) const;
  // A vec3 array uniform (`uniform vec3 name[N]`): values.size() <= N elements from [0].
  void Set(std::string_view uniform, const std::vector<Eigen::Vector3f>& values) const;

 private:
  Program(std::string name, GLuint id) : name_(std::move(name)), id_(id) {}
  std::string name_;
  GLuint id_ = 0;
  std::vector<std::pair<std::string, GLint>> locations_;
};

}  // namespace lineloc::render
