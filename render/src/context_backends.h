#pragma once

#include "lineloc/render/context.h"

#include <memory>
#include <string>

namespace lineloc::render {

// One factory per backend file. Each returns a current context with `gl` loaded, or nullptr
// with a message in `error`.
std::unique_ptr<Context> CreateOsmesaContext(const ContextOptions& options, std::string* error);
std::unique_ptr<Context> CreateGlfwContext(const ContextOptions& options, std::string* error);
std::unique_ptr<Context> CreateNullContext(const ContextOptions& options, std::string* error);

}  // namespace lineloc::render
