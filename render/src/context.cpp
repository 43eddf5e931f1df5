#include "lineloc/render/context.h"

#include "context_backends.h"

namespace lineloc::render {
namespace {

struct Backend {
  const char* name;
  std::unique_ptr<Context> (*create)(const ContextOptions&, std::string*);
};

constexpr Backend kBackends[] = {
    {"osmesa", &CreateOsmesaContext},
    {"glfw", &CreateGlfwContext},
    {"null", &CreateNullContext},
};

}  // namespace

std::unique_ptr<Context> CreateContext(const ContextOptions& options, std::string* error) {
  if (options.width <= 0 || options.height <= 0) {
    if (error) {
      *error = "context size must be positive, got " + std::to_string(options.width) + "x" +
               std::to_string(options.height);
    }
    return nullptr;
  }
  for (const Backend& backend : kBackends) {
    if (options.backend == backend.name) return backend.create(options, error);
  }
  if (error) *error = "unknown GL context backend '" + options.backend + "' (osmesa, glfw, null)";
  return nullptr;
}

std::vector<std::string> AvailableContextBackends() {
  std::vector<std::string> names;
  for (const Backend& backend : kBackends) names.emplace_back(backend.name);
  return names;
}

}  // namespace lineloc::render
