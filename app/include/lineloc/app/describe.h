#pragma once

#include "lineloc/core/status.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace lineloc::app {

// What a file or folder holds, as readable text (`lineloc info`): a line map, 2D lines, a
// trajectory (TUM or EuRoC csv), a dataset folder, a camera file or a lineloc config.
// Bad input returns the reader's Status (file:line: expectation). `json`, when given, gets the
// same facts as named fields (`lineloc info --json`; docs/json.md lists them), "kind" first.
core::Status DescribePath(const std::filesystem::path& path, std::string* text,
                          nlohmann::ordered_json* json = nullptr);

}  // namespace lineloc::app
