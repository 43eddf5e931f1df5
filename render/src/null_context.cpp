// The null context: a GL function table without a GPU. Every entry point exists; object
// creation hands out names, compilation and linking succeed, and glGetUniformLocation answers
// from the GLSL sources given to glShaderSource (a uniform is found when a linked shader
// declares it). Painters run unchanged on it, so contract tests check that the uniform names
// declared in C++ match the shader files without a GPU or display.
#include "context_backends.h"

#include <map>
#include <regex>
#include <set>
#include <type_traits>
#include <vector>

namespace lineloc::render {
namespace {

struct NullState {
  GLuint next_name = 1;
  std::map<GLuint, std::string> shader_sources;
  std::map<GLuint, std::vector<GLuint>> program_shaders;
};

NullState& State() {
  static NullState state;
  return state;
}

// A do-nothing entry point of any signature, returning a zero value.
template <typename Function>
struct Stub;
template <typename Result, typename... Args>
struct Stub<Result (*)(Args...)> {
  static Result Call(Args...) {
    if constexpr (!std::is_void_v<Result>) return Result{};
  }
};

void GenNames(GLsizei count, GLuint* names) {
  for (GLsizei i = 0; i < count; ++i) names[i] = State().next_name++;
}
GLuint CreateName() { return State().next_name++; }
GLuint CreateShaderName(GLenum) { return CreateName(); }
void ShaderSource(GLuint shader, GLsizei count, const GLchar* const* strings,
                  const GLint* lengths) {
  std::string& source = State().shader_sources[shader];
  source.clear();
  for (GLsizei i = 0; i < count; ++i) {
    source += lengths && lengths[i] >= 0 ? std::string(strings[i], lengths[i]) : strings[i];
  }
}
void AttachShader(GLuint program, GLuint shader) {
  State().program_shaders[program].push_back(shader);
}
void ReportSuccess(GLuint, GLenum, GLint* value) { *value = GL_TRUE; }
void EmptyLog(GLuint, GLsizei, GLsizei* length, GLchar* log) {
  if (length) *length = 0;
  if (log) *log = '\0';
}
GLenum FramebufferComplete(GLenum) { return GL_FRAMEBUFFER_COMPLETE; }
const GLubyte* NullString(GLenum) { return reinterpret_cast<const GLubyte*>("lineloc null GL"); }

GLint UniformLocation(GLuint program, const GLchar* name) {
  const std::regex declaration("uniform\\s+\\w+\\s+" + std::string(name) + "\\s*[;\\[]");
  GLint location = 0;
  for (GLuint shader : State().program_shaders[program]) {
    if (std::regex_search(State().shader_sources[shader], declaration)) {
      return location + static_cast<GLint>(std::hash<std::string>{}(name) % 1000);
    }
  }
  return -1;
}

template <typename Function>
void* Address(Function function) {
  return reinterpret_cast<void*>(function);
}

void* NullProcAddress(const char* name) {
  static const std::map<std::string, void*> overrides = {
      {"glGenBuffers", Address(&GenNames)},
      {"glGenVertexArrays", Address(&GenNames)},
      {"glGenTextures", Address(&GenNames)},
      {"glGenFramebuffers", Address(&GenNames)},
      {"glCreateShader", Address(&CreateShaderName)},
      {"glCreateProgram", Address(&CreateName)},
      {"glShaderSource", Address(&ShaderSource)},
      {"glAttachShader", Address(&AttachShader)},
      {"glGetShaderiv", Address(&ReportSuccess)},
      {"glGetProgramiv", Address(&ReportSuccess)},
      {"glGetShaderInfoLog", Address(&EmptyLog)},
      {"glGetProgramInfoLog", Address(&EmptyLog)},
      {"glGetUniformLocation", Address(&UniformLocation)},
      {"glCheckFramebufferStatus", Address(&FramebufferComplete)},
      {"glGetString", Address(&NullString)},
  };
#define LINELOC_NULL_STUB(type, entry) {"gl" #entry, Address(&Stub<type>::Call)},
  static const std::map<std::string, void*> stubs = {LINELOC_GL_FUNCTIONS(LINELOC_NULL_STUB)};
#undef LINELOC_NULL_STUB
  if (auto it = overrides.find(name); it != overrides.end()) return it->second;
  if (auto it = stubs.find(name); it != stubs.end()) return it->second;
  return nullptr;
}

class NullContext final : public Context {
 public:
  NullContext(int width, int height) : width_(width), height_(height) {}
  const char* backend() const override { return "null"; }
  GlProcAddress ProcAddress() const override { return &NullProcAddress; }
  bool MakeCurrent(std::string* error) override { return LoadGlFunctions(&NullProcAddress, error); }
  void FramebufferSize(int* width, int* height) const override {
    *width = width_;
    *height = height_;
  }

 private:
  int width_, height_;
};

}  // namespace

std::unique_ptr<Context> CreateNullContext(const ContextOptions& options, std::string* error) {
  auto context = std::make_unique<NullContext>(options.width, options.height);
  if (!context->MakeCurrent(error)) return nullptr;
  return context;
}

}  // namespace lineloc::render
