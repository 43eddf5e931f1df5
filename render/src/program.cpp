#include "lineloc/render/program.h"

#include "lineloc/shaders/embedded.h"

#include <cstdio>
#include <cstdlib>

namespace lineloc::render {
namespace {

GLuint CompileStage(GLenum stage, const std::string& file, const std::string& defines,
                    std::string* error) {
  const std::string_view embedded = shaders::Find(file);
  if (embedded.empty()) {
    *error = "no embedded shader named '" + file + "'";
    return 0;
  }
  // The defines go right after the #version line (the first line of every shader file).
  std::string source(embedded);
  source.insert(source.find('\n') + 1, defines);
  const GLuint shader = gl.CreateShader(stage);
  const GLchar* text = source.data();
  const GLint length = static_cast<GLint>(source.size());
  gl.ShaderSource(shader, 1, &text, &length);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {0};
    gl.GetShaderInfoLog(shader, sizeof(log), nullptr, log);
    *error = "shader " + file + " does not compile: " + log;
    gl.DeleteShader(shader);
    return 0;
  }
  return shader;
}

}  // namespace

const std::vector<ProgramSpec>& BuiltinProgramSpecs() {
  static const std::vector<ProgramSpec> specs = {
      {"lines",
       "lines.vert",
       "lines.geom",
       "lines.frag",
       {"u_clip_from_world", "u_viewport_px", "u_width_px"},
       "#define LINELOC_PICK 0\n"},
      {"lines_pick",
       "lines.vert",
       "lines.geom",
       "lines.frag",
       {"u_clip_from_world", "u_viewport_px", "u_width_px", "u_endpoint_px"},
       "#define LINELOC_PICK 1\n"},
      {"flat", "flat.vert", "", "flat.frag", {"u_clip_from_world", "u_point_size_px"}, ""},
      {"image", "image.vert", "", "image.frag", {"u_image", "u_grey"}, ""},
      {"splat", "splat.vert", "", "splat.frag", {"u_splat"}, ""},
      {"imgui", "imgui.vert", "", "imgui.frag", {"u_clip_from_screen", "u_texture"}, ""},
      {"mesh",
       "mesh.vert",
       "",
       "mesh.frag",
       {"u_clip_from_world", "u_textures", "u_lights", "u_light_count", "u_light_power",
        "u_ambient", "u_exposure", "u_eye"},
       ""},
  };
  return specs;
}

const ProgramSpec& BuiltinProgramSpec(std::string_view name) {
  for (const ProgramSpec& spec : BuiltinProgramSpecs()) {
    if (spec.name == name) return spec;
  }
  std::fprintf(stderr, "lineloc: no built-in GL program '%.*s'\n", static_cast<int>(name.size()),
               name.data());
  std::abort();
}

std::unique_ptr<Program> Program::Create(const ProgramSpec& spec, std::string* error) {
  std::string message;
  std::vector<GLuint> stages;
  const std::pair<GLenum, const std::string*> files[] = {{GL_VERTEX_SHADER, &spec.vertex},
                                                         {GL_GEOMETRY_SHADER, &spec.geometry},
                                                         {GL_FRAGMENT_SHADER, &spec.fragment}};
  for (const auto& [stage, file] : files) {
    if (file->empty()) continue;
    const GLuint shader = CompileStage(stage, *file, spec.defines, &message);
    if (shader == 0) break;
    stages.push_back(shader);
  }
  std::unique_ptr<Program> program;
  if (message.empty()) {
    program.reset(new Program(spec.name, gl.CreateProgram()));
    for (GLuint shader : stages) gl.AttachShader(program->id_, shader);
    gl.LinkProgram(program->id_);
    GLint ok = GL_FALSE;
    gl.GetProgramiv(program->id_, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
      char log[2048] = {0};
      gl.GetProgramInfoLog(program->id_, sizeof(log), nullptr, log);
      message = "program " + spec.name + " does not link: " + log;
    }
  }
  for (GLuint shader : stages) gl.DeleteShader(shader);
  for (size_t i = 0; message.empty() && i < spec.uniforms.size(); ++i) {
    const GLint location = gl.GetUniformLocation(program->id_, spec.uniforms[i].c_str());
    if (location < 0) {
      message = "program " + spec.name + " has no active uniform '" + spec.uniforms[i] + "'";
    }
    program->locations_.emplace_back(spec.uniforms[i], location);
  }
  if (!message.empty()) {
    if (error) *error = message;
    return nullptr;
  }
  return program;
}

Program::~Program() {
  if (id_ != 0 && gl.DeleteProgram) gl.DeleteProgram(id_);
}

void Program::Use() const { gl.UseProgram(id_); }

GLint Program::Location(std::string_view uniform) const {
  for (const auto& [name, location] : locations_) {
    if (name == uniform) return location;
  }
  std::fprintf(stderr, "lineloc: program %s: uniform '%.*s' is not declared in its ProgramSpec\n",
               name_.c_str(), static_cast<int>(uniform.size()), uniform.data());
  std::abort();
}

void Program::Set(std::string_view uniform, const Eigen::Matrix4f& value) const {
  gl.UniformMatrix4fv(Location(uniform), 1, GL_FALSE, value.data());
}
void Program::Set(std::string_view uniform, const Eigen::Vector2f& value) const {
  gl.Uniform2f(Location(uniform), value.x(), value.y());
}
void Program::Set(std::string_view uniform, const Eigen::Vector4f& value) const {
  gl.Uniform4f(Location(uniform), value.x(), value.y(), value.z(), value.w());
}
void Program::Set(std::string_view uniform, float value) const {
  gl.Uniform1f(Location(uniform), value);
}
void Program::Set(std::string_view uniform, int value) const {
  gl.Uniform1i(Location(uniform), value);
}
void Program::Set(std::string_view uniform, const std::vector<Eigen::Vector3f>& values) const {
  if (values.empty()) return;
  gl.Uniform3fv(Location(uniform), static_cast<GLsizei>(values.size()), values[0].data());
}

}  // namespace lineloc::render
