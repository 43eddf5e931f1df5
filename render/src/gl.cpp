#include "lineloc/render/gl.h"

#include <cstdio>

namespace lineloc::render {

GlFunctions gl;

namespace {
#define LINELOC_GL_NAME(type, name) "gl" #name,
constexpr const char* kNames[] = {LINELOC_GL_FUNCTIONS(LINELOC_GL_NAME)};
#undef LINELOC_GL_NAME
}  // namespace

const char* const* GlFunctionNames(int* count) {
  *count = static_cast<int>(sizeof(kNames) / sizeof(kNames[0]));
  return kNames;
}

bool LoadGlFunctions(GlProcAddress proc_address, std::string* error) {
  GlFunctions loaded;
  std::string missing;
#define LINELOC_GL_LOAD(type, name)                               \
  loaded.name = reinterpret_cast<type>(proc_address("gl" #name)); \
  if (loaded.name == nullptr) missing += (missing.empty() ? "gl" : ", gl") + std::string(#name);
  LINELOC_GL_FUNCTIONS(LINELOC_GL_LOAD)
#undef LINELOC_GL_LOAD
  if (!missing.empty()) {
    if (error) *error = "the GL context lacks " + missing;
    return false;
  }
  gl = loaded;
  return true;
}

std::string GlErrorString(const char* what) {
  const GLenum code = gl.GetError();
  if (code == GL_NO_ERROR) return "";
  char text[96];
  std::snprintf(text, sizeof(text), "GL error 0x%04x after %s", code, what);
  return text;
}

}  // namespace lineloc::render
