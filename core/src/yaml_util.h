#pragma once

#include "lineloc/core/status.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace lineloc::core::internal {

// Loads YAML, including OpenCV FileStorage files ("%YAML:1.0" and "!!opencv-matrix" tags are
// neutralised first; line numbers are preserved). yaml-cpp exceptions stop here.
Status LoadYamlFile(const std::filesystem::path& path, YAML::Node* root);

int LineOf(const YAML::Node& node);  // 1-based line of a node, 0 when unknown

// Typed accessors that name the file, line and key on failure.
Status GetDouble(const std::filesystem::path& path, const YAML::Node& parent,
                 const std::string& key, double* value);
Status GetInt(const std::filesystem::path& path, const YAML::Node& parent, const std::string& key,
              int* value);
Status GetString(const std::filesystem::path& path, const YAML::Node& parent,
                 const std::string& key, std::string* value);
Status GetDoubles(const std::filesystem::path& path, const YAML::Node& parent,
                  const std::string& key, size_t count, std::vector<double>* values);
// An OpenCV matrix node {rows, cols, data} or a plain sequence of rows*cols numbers.
Status GetMatrix(const std::filesystem::path& path, const YAML::Node& parent,
                 const std::string& key, int rows, int cols, std::vector<double>* row_major);
// Reports the first key of `node` that is not in `known`.
Status CheckKnownKeys(const std::filesystem::path& path, const YAML::Node& node,
                      const std::set<std::string>& known, const std::string& where);

}  // namespace lineloc::core::internal
