#include "text_parse.h"

#include "lineloc/core/limits.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>

namespace lineloc::core::internal {

Status LineReader::Open() {
  // Regular files only: a device such as /dev/zero would otherwise be read without end.
  LINELOC_RETURN_IF_ERROR(limits::CheckRegularFile(path_, UINTMAX_MAX));
  stream_.open(path_);
  if (!stream_) return Status::Unavailable(path_.string() + ": cannot open for reading");
  return Status::Ok();
}

bool LineReader::Next(std::string* line) {
  while (GetBoundedLine(stream_, line, limits::kMaxLineBytes, &too_long_)) {
    ++line_number_;
    if (!line->empty() && line->back() == '\r') line->pop_back();
    const size_t first = line->find_first_not_of(" \t");
    if (first == std::string::npos || (*line)[first] == '#' || (*line)[first] == '%') continue;
    return true;
  }
  return false;
}

Status LineReader::EndStatus() const {
  if (!too_long_) return Status::Ok();
  return Status::ParseError(path_, line_number_ + 1,
                            "line longer than " + std::to_string(limits::kMaxLineBytes) +
                                " bytes; expected a text file with short lines");
}

bool GetBoundedLine(std::istream& in, std::string* line, size_t max_bytes, bool* too_long) {
  line->clear();
  *too_long = false;
  std::streambuf* buffer = in.rdbuf();
  if (!in.good() || buffer == nullptr) return false;
  for (;;) {
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      return !line->empty();
    }
    if (c == '\n') return true;
    if (line->size() >= max_bytes) {
      *too_long = true;
      in.setstate(std::ios::failbit);
      return false;
    }
    line->push_back(static_cast<char>(c));
  }
}

bool SplitCsvFields(std::string_view line, std::vector<std::string_view>* fields,
                    size_t* empty_field) {
  fields->clear();
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    std::string_view field =
        line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
    while (!field.empty() && (field.front() == ' ' || field.front() == '\t'))
      field.remove_prefix(1);
    while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) field.remove_suffix(1);
    if (field.empty()) {
      *empty_field = fields->size() + 1;
      return false;
    }
    fields->push_back(field);
    if (comma == std::string_view::npos) return true;
    start = comma + 1;
  }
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
