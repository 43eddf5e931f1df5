#include "pcd_header.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace lineloc::core::internal {
namespace {

constexpr int kMaxHeaderLines = 64;

struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<long long> sizes, counts;
  std::vector<std::string> types;
  long long width = -1, height = -1, points = -1;
  std::string data;
};

template <typename T>
std::vector<T> Words(std::istringstream& in) {
  std::vector<T> values;
  T value;
  while (in >> value) values.push_back(value);
  return values;
}

Status ParseLine(const std::filesystem::path& path, int line_number, const std::string& line,
                 PcdHeader* header) {
  std::istringstream words(line);
  std::string keyword;
  words >> keyword;
  auto error = [&](const std::string& what) { return Status::ParseError(path, line_number, what); };
  if (keyword == "VERSION" || keyword == "VIEWPOINT") return Status::Ok();
  if (keyword == "FIELDS")
    header->fields = Words<std::string>(words);
  else if (keyword == "TYPE")
    header->types = Words<std::string>(words);
  else if (keyword == "SIZE")
    header->sizes = Words<long long>(words);
  else if (keyword == "COUNT")
    header->counts = Words<long long>(words);
  else if (keyword == "WIDTH" && !(words >> header->width))
    return error("expected WIDTH N");
  else if (keyword == "HEIGHT" && !(words >> header->height))
    return error("expected HEIGHT N");
  else if (keyword == "POINTS" && !(words >> header->points))
    return error("expected POINTS N");
  else if (keyword == "DATA")
    words >> header->data;
  else if (keyword != "WIDTH" && keyword != "HEIGHT" && keyword != "POINTS") {
    return error(
        "not a PCD header line (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, "
        "HEIGHT, VIEWPOINT, POINTS or DATA): '" +
        line.substr(0, 40) + "'");
  }
  return Status::Ok();
}

Status CheckFields(const std::filesystem::path& path, int line_number, const PcdHeader& h) {
  auto error = [&](const std::string& what) { return Status::ParseError(path, line_number, what); };
  const size_t n = h.fields.size();
  if (n == 0 || h.sizes.size() != n || h.types.size() != n) {
    return error("FIELDS, SIZE and TYPE must list the same number of entries");
  }
  if (!h.counts.empty() && h.counts.size() != n) return error("COUNT must list one per field");
  for (const char* name : {"x", "y", "z"}) {
    if (std::find(h.fields.begin(), h.fields.end(), name) == h.fields.end()) {
      return error(std::string("PCD has no field '") + name + "'; expected FIELDS with x y z");
    }
  }
  if (h.width < 0 || h.height < 0) return error("expected WIDTH and HEIGHT before DATA");
  if (h.points >= 0 && h.points != h.width * h.height) return error("POINTS != WIDTH * HEIGHT");
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed") {
    return error("DATA must be ascii, binary or binary_compressed, got '" + h.data + "'");
  }
  return Status::Ok();
}

}  // namespace

Status CheckPcdHeader(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound(path.string() + ": cannot open");
  PcdHeader header;
  std::string line;
  int line_number = 0;
  while (header.data.empty()) {
    if (!std::getline(in, line) || ++line_number > kMaxHeaderLines) {
      return Status::ParseError(path, 0, "not a readable PCD file: no DATA line in the header");
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    LINELOC_RETURN_IF_ERROR(ParseLine(path, line_number, line, &header));
  }
  LINELOC_RETURN_IF_ERROR(CheckFields(path, line_number, header));
  if (header.data == "binary") {
    long long point_bytes = 0;
    for (size_t i = 0; i < header.fields.size(); ++i) {
      point_bytes += header.sizes[i] * (header.counts.empty() ? 1 : header.counts[i]);
    }
    const long long header_bytes = static_cast<long long>(in.tellg());
    const long long file_bytes = static_cast<long long>(std::filesystem::file_size(path));
    const long long expected = header_bytes + point_bytes * header.width * header.height;
    if (file_bytes < expected) {
      return Status::ParseError(
          path, 0,
          "binary data is truncated: " + std::to_string(file_bytes - header_bytes) + " bytes for " +
              std::to_string(header.width * header.height) + " points of " +
              std::to_string(point_bytes) + " bytes");
    }
  }
  return Status::Ok();
}

}  // namespace lineloc::core::internal
