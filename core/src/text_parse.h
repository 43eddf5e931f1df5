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
};

// Splits on whitespace and commas.
std::vector<std::string_view> SplitFields(std::string_view line);
// Strict number parse of the whole token; false for garbage, NaN or Inf.
bool ParseFiniteDouble(std::string_view token, double* value);
bool ParseInt64(std::string_view token, long long* value);
// "expected N numbers, got M" with the first offending token named when one is not a number.
Status ParseNumbers(const LineReader& reader, const std::string& line, size_t expected_min,
                    size_t expected_max, std::vector<double>* values);

}  // namespace lineloc::core::internal
