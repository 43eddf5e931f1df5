#include "lineloc/core/status.h"

namespace lineloc::core {

Status Status::ParseError(const std::filesystem::path& file, int line, const std::string& what) {
  std::string message = file.string();
  if (line > 0) {
    message += ':';  // appended piecewise: GCC 12's -Wrestrict misfires on ":" + std::string
    message += std::to_string(line);
  }
  message += ": " + what;
  return Status(Code::kParseError, std::move(message));
}

Status Status::WithContext(const std::string& context) const {
  if (ok()) return *this;
  return Status(code_, context + message_);
}

}  // namespace lineloc::core
