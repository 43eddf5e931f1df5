#include "yaml_util.h"

#include "lineloc/core/io.h"

#include <cmath>
#include <regex>

namespace lineloc::core::internal {

Status LoadYamlFile(const std::filesystem::path& path, YAML::Node* root) {
  std::string text;
  LINELOC_RETURN_IF_ERROR(ReadFileToString(path, &text));
  if (text.rfind("%YAML:", 0) == 0) text.replace(0, 1, "#");
  text = std::regex_replace(text, std::regex("!!opencv-matrix"), "");
  try {
    *root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::ParseError(path, e.mark.line + 1, "invalid YAML: " + e.msg);
  }
  if (!root->IsMap())
    return Status::ParseError(path, 0, "expected a YAML mapping at the top level");
  return Status::Ok();
}

int LineOf(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

namespace {

Status Missing(const std::filesystem::path& path, const YAML::Node& parent, const std::string& key,
               const std::string& expected) {
  return Status::ParseError(path, LineOf(parent),
                            "missing key '" + key + "', expected " + expected);
}

// yaml-cpp throws on a scalar's operator[] (a file with `projection_parameters: 3`), so every
// accessor asks this first: anything but a mapping is reported with its line.
Status CheckMapping(const std::filesystem::path& path, const YAML::Node& parent,
                    const std::string& key, const std::string& expected) {
  if (parent.IsMap()) return Status::Ok();
  return Status::ParseError(path, LineOf(parent),
                            "expected a mapping holding '" + key + "' (" + expected + ")");
}

bool ScalarToDouble(const YAML::Node& node, double* v) {
  if (!node.IsScalar()) return false;
  try {
    *v = node.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return std::isfinite(*v);
}

}  // namespace

Status GetDouble(const std::filesystem::path& path, const YAML::Node& parent,
                 const std::string& key, double* value) {
  LINELOC_RETURN_IF_ERROR(CheckMapping(path, parent, key, "a number"));
  const YAML::Node node = parent[key];
  if (!node) return Missing(path, parent, key, "a number");
  if (!ScalarToDouble(node, value)) {
    return Status::ParseError(path, LineOf(node), "'" + key + "' must be a finite number");
  }
  return Status::Ok();
}

Status GetInt(const std::filesystem::path& path, const YAML::Node& parent, const std::string& key,
              int* value) {
  double v = 0;
  LINELOC_RETURN_IF_ERROR(GetDouble(path, parent, key, &v));
  if (v != std::floor(v) || std::abs(v) > 2e9) {
    return Status::ParseError(path, LineOf(parent[key]),
                              "'" + key + "' must be an integer in [-2e9, 2e9]");
  }
  *value = static_cast<int>(v);
  return Status::Ok();
}

Status GetString(const std::filesystem::path& path, const YAML::Node& parent,
                 const std::string& key, std::string* value) {
  LINELOC_RETURN_IF_ERROR(CheckMapping(path, parent, key, "a string"));
  const YAML::Node node = parent[key];
  if (!node) return Missing(path, parent, key, "a string");
  if (!node.IsScalar()) {
    return Status::ParseError(path, LineOf(node), "'" + key + "' must be a string");
  }
  *value = node.as<std::string>();
  return Status::Ok();
}

Status GetDoubles(const std::filesystem::path& path, const YAML::Node& parent,
                  const std::string& key, size_t count, std::vector<double>* values) {
  const std::string expected = "a list of " + std::to_string(count) + " numbers";
  LINELOC_RETURN_IF_ERROR(CheckMapping(path, parent, key, expected));
  const YAML::Node node = parent[key];
  if (!node) return Missing(path, parent, key, expected);
  if (!node.IsSequence() || node.size() != count) {
    return Status::ParseError(
        path, LineOf(node),
        "'" + key + "' must be a list of " + std::to_string(count) + " numbers");
  }
  values->resize(count);
  for (size_t i = 0; i < count; ++i) {
    if (!ScalarToDouble(node[i], &(*values)[i])) {
      return Status::ParseError(
          path, LineOf(node),
          "'" + key + "' entry " + std::to_string(i + 1) + " must be a finite number");
    }
  }
  return Status::Ok();
}

Status GetMatrix(const std::filesystem::path& path, const YAML::Node& parent,
                 const std::string& key, int rows, int cols, std::vector<double>* row_major) {
  const std::string shape = std::to_string(rows) + "x" + std::to_string(cols);
  const std::string expected = "a " + shape + " matrix";
  LINELOC_RETURN_IF_ERROR(CheckMapping(path, parent, key, expected));
  const YAML::Node node = parent[key];
  if (!node) return Missing(path, parent, key, expected);
  if (node.IsSequence()) return GetDoubles(path, parent, key, rows * cols, row_major);
  if (!node.IsMap()) {
    return Status::ParseError(path, LineOf(node), "'" + key + "' must be a " + shape + " matrix");
  }
  int r = 0, c = 0;
  LINELOC_RETURN_IF_ERROR(GetInt(path, node, "rows", &r));
  LINELOC_RETURN_IF_ERROR(GetInt(path, node, "cols", &c));
  if (r != rows || c != cols) {
    return Status::ParseError(
        path, LineOf(node),
        "'" + key + "' is " + std::to_string(r) + "x" + std::to_string(c) + ", expected " + shape);
  }
  return GetDoubles(path, node, "data", rows * cols, row_major);
}

Status CheckKnownKeys(const std::filesystem::path& path, const YAML::Node& node,
                      const std::set<std::string>& known, const std::string& where) {
  if (!node.IsMap())
    return Status::ParseError(path, LineOf(node), "expected a mapping in " + where);
  for (const auto& entry : node) {
    // A key may be any node in YAML (`[a, b]: 1`); only plain names are ever known.
    if (!entry.first.IsScalar()) {
      return Status::ParseError(path, LineOf(entry.first),
                                "a key in " + where + " must be a plain name");
    }
    const std::string key = entry.first.as<std::string>();
    if (!known.count(key)) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      return Status::ParseError(
          path, LineOf(entry.first),
          "unknown key '" + key + "' in " + where + "; expected one of: " + list);
    }
  }
  return Status::Ok();
}

}  // namespace lineloc::core::internal
