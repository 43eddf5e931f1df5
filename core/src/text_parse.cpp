#include "text_parse.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>

namespace lineloc::core::internal {

Status LineReader::Open() {
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec))
    return Status::NotFound(path_.string() + ": no such file");
  if (std::filesystem::is_directory(path_, ec)) {
    return Status::InvalidArgument(path_.string() + ": is a directory, expected a file");
  }
  stream_.open(path_);
  if (!stream_) return Status::Unavailable(path_.string() + ": cannot open for reading");
  return Status::Ok();
}

bool LineReader::Next(std::string* line) {
  while (std::getline(stream_, *line)) {
    ++line_number_;
    if (!line->empty() && line->back() == '\r') line->pop_back();
    const size_t first = line->find_first_not_of(" \t");
    if (first == std::string::npos || (*line)[first] == '#' || (*line)[first] == '%') continue;
    return true;
  }
  return false;
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == ',')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != ',') ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

bool ParseFiniteDouble(std::string_view token, double* value) {
  const std::string s(token);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool ParseInt64(std::string_view token, long long* value) {
  const auto result = std::from_chars(token.data(), token.data() + token.size(), *value);
  return result.ec == std::errc() && result.ptr == token.data() + token.size();
}

Status ParseNumbers(const LineReader& reader, const std::string& line, size_t expected_min,
                    size_t expected_max, std::vector<double>* values) {
  const std::vector<std::string_view> fields = SplitFields(line);
  if (fields.size() < expected_min || fields.size() > expected_max) {
    std::string expected = std::to_string(expected_min);
    if (expected_max != expected_min) {
      expected += expected_max == static_cast<size_t>(-1) ? " or more"
                                                          : " to " + std::to_string(expected_max);
    }
    return reader.Error("expected " + expected + " numbers, got " + std::to_string(fields.size()));
  }
  values->resize(fields.size());
  for (size_t i = 0; i < fields.size(); ++i) {
    if (!ParseFiniteDouble(fields[i], &(*values)[i])) {
      return reader.Error("field " + std::to_string(i + 1) + " is '" + std::string(fields[i]) +
                          "', expected a finite number");
    }
  }
  return Status::Ok();
}

}  // namespace lineloc::core::internal
