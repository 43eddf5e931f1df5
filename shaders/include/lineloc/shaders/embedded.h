#pragma once

#include <string_view>
#include <vector>

namespace lineloc::shaders {

// Source of an embedded shader by file name (e.g. "lines.vert"); empty when there is none.
std::string_view Find(std::string_view file_name);
// All embedded file names.
std::vector<std::string_view> Names();

}  // namespace lineloc::shaders
