#include "lineloc/core/limits.h"

#include "text_parse.h"

#include <algorithm>

namespace lineloc::core::limits {

Status CheckImageSize(long long width, long long height, const std::string& what) {
  if (width >= 1 && height >= 1 && width <= kMaxImageSide && height <= kMaxImageSide) {
    return Status::Ok();
  }
  return Status::OutOfRange(what + " is " + std::to_string(width) + "x" + std::to_string(height) +
                            "; expected 1.." + std::to_string(kMaxImageSide) + " pixels each");
}

Status ParseImageSize(const std::string& text, int min_side, int max_side, int* width,
                      int* height) {
  max_side = std::min(max_side, kMaxImageSide);
  const size_t x = text.find('x');
  long long w = 0, h = 0;
  const auto digits = [](std::string_view s) {
    return !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == s.npos;
  };
  const std::string_view view(text);
  const bool parsed = x != std::string::npos && digits(view.substr(0, x)) &&
                      digits(view.substr(x + 1)) && internal::ParseInt64(view.substr(0, x), &w) &&
                      internal::ParseInt64(view.substr(x + 1), &h);
  if (!parsed || w < min_side || h < min_side || w > max_side || h > max_side) {
    return Status::OutOfRange("'" + text + "': expected WIDTHxHEIGHT with " +
                              std::to_string(min_side) + ".." + std::to_string(max_side) +
                              " pixels each, e.g. 1280x720");
  }
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
  return Status::Ok();
}

Status CheckRegularFile(const std::filesystem::path& path, std::uintmax_t max_bytes,
                        std::uintmax_t* size) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Status::NotFound(path.string() + ": no such file");
  if (std::filesystem::is_directory(path, ec)) {
    return Status::InvalidArgument(path.string() + ": is a directory, expected a file");
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status::InvalidArgument(path.string() +
                                   ": not a regular file (a device or pipe?); expected a file");
  }
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) return Status::Unavailable(path.string() + ": cannot read its size: " + ec.message());
  if (bytes > max_bytes) {
    return Status::OutOfRange(path.string() + ": " + std::to_string(bytes) +
                              " bytes; expected at most " + std::to_string(max_bytes));
  }
  if (size) *size = bytes;
  return Status::Ok();
}

}  // namespace lineloc::core::limits
