#pragma once

#include "lineloc/core/status.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace lineloc::core::internal {

// Reads a text file line by line with 1-based line numbers, skipping blank lines and comments.
class LineReader {
 public:
  explicit LineReader(std::filesystem::path path) : path_(std::move(path)) {}
  Status Open();
  // Next non-blank, non-comment line; false at the end of the file.
  bool Next(std::string* line);
  int line_number() const { return line_number_; }
  const std::filesystem::path& path() const { return path_; }
  Status Error(const std::string& what) const {
    return Status::ParseError(path_, line_number_, what);
  }

 private:
  std::filesystem::path path_;
  std::ifstream stream_;
  int line_number_ = 0;
  bool too_long_ = false;

 public:
  // After Next() returned false: true when it stopped at a line over limits::kMaxLineBytes.
  bool stopped_at_long_line() const { return too_long_; }
  // The error for that line (file:line: expectation); Ok otherwise.
  Status EndStatus() const;
};

// Splits on whitespace and commas.
std::vector<std::string_view> SplitFields(std::string_view line);
// Splits a comma-separated line exactly (fields trimmed of blanks); false when a field is empty
// (`1,,2`), with `empty_field` its 1-based index.
bool SplitCsvFields(std::string_view line, std::vector<std::string_view>* fields,
                    size_t* empty_field);
// std::getline with a bound: false at the end of the input or when the line is longer than
// `max_bytes` (then *too_long is set).
bool GetBoundedLine(std::istream& in, std::string* line, size_t max_bytes, bool* too_long);
// Strict number parse of the whole token; false for garbage, NaN or Inf.
bool ParseFiniteDouble(std::string_view token, double* value);
bool ParseInt64(std::string_view token, long long* value);
// "expected N numbers, got M" with the first offending token named when one is not a number.
Status ParseNumbers(const LineReader& reader, const std::string& line, size_t expected_min,
                    size_t expected_max, std::vector<double>* values);

}  // namespace lineloc::core::internal
