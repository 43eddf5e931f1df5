#pragma once

#include <string>
#include <vector>

namespace lineloc::render {

// Names of the GL context backends this build can create ("glfw", "osmesa", "null").
std::vector<std::string> AvailableContextBackends();

}  // namespace lineloc::render
