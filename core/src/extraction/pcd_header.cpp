#include "pcd_header.h"

#include "lineloc/core/limits.h"

#include "../text_parse.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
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
  std::map<std::string, int> line_of;  // keyword -> its header line, so errors name that line
};

// The rest of the line as words.
void Words(std::istringstream& in, std::vector<std::string>* words) {
  words->clear();
  std::string word;
  while (in >> word) words->push_back(word);
}

// The rest of the line as whole numbers; false when a word is not one as a whole (e.g. a COUNT
// past the range of long long: a stream would stop there and leave the list short or empty,
// and PCL's own parser would read the word as a huge count and allocate for it).
bool Words(std::istringstream& in, std::vector<long long>* values) {
  values->clear();
  std::string word;
  while (in >> word) {
    long long value = 0;
    const char* end = word.data() + word.size();
    const auto [ptr, ec] = std::from_chars(word.data(), end, value);
    if (ec != std::errc() || ptr != end) return false;
    values->push_back(value);
  }
  return true;
}

Status ParseLine(const std::filesystem::path& path, int line_number, const std::string& line,
                 PcdHeader* header) {
  std::istringstream words(line);
  std::string keyword;
  words >> keyword;
  auto error = [&](const std::string& what) { return Status::ParseError(path, line_number, what); };
  // PCL takes the last of a repeated keyword: refuse repeats here.
  if (!header->line_of.emplace(keyword, line_number).second) {
    return error("header entry " + keyword + " given twice; expected each once");
  }
  if (keyword == "VERSION" || keyword == "VIEWPOINT") return Status::Ok();
  if (keyword == "FIELDS")
    Words(words, &header->fields);
  else if (keyword == "TYPE")
    Words(words, &header->types);
  else if (keyword == "SIZE" && !Words(words, &header->sizes))
    return error("SIZE: expected whole numbers, one per field");
  else if (keyword == "COUNT" && !Words(words, &header->counts))
    return error("COUNT: expected whole numbers 1..4096, one per field");
  else if (keyword == "WIDTH" && !(words >> header->width))
    return error("expected WIDTH N");
  else if (keyword == "HEIGHT" && !(words >> header->height))
    return error("expected HEIGHT N");
  else if (keyword == "POINTS" && !(words >> header->points))
    return error("expected POINTS N");
  else if (keyword == "DATA")
    words >> header->data;
  else if (keyword != "WIDTH" && keyword != "HEIGHT" && keyword != "POINTS" && keyword != "SIZE" &&
           keyword != "COUNT") {
    return error(
        "not a PCD header line (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, "
        "HEIGHT, VIEWPOINT, POINTS or DATA): '" +
        line.substr(0, 40) + "'");
  }
  return Status::Ok();
}

// Errors name the line of the entry they are about (`keyword`; the DATA line when absent).
Status CheckFields(const std::filesystem::path& path, int data_line, const PcdHeader& h) {
  auto line_of = [&](const char* keyword) {
    const auto it = h.line_of.find(keyword);
    return it == h.line_of.end() ? data_line : it->second;
  };
  auto error = [&](const std::string& what, const char* keyword = "DATA") {
    return Status::ParseError(path, line_of(keyword), what);
  };
  const size_t n = h.fields.size();
  if (n == 0 || h.sizes.size() != n || h.types.size() != n) {
    return error("FIELDS, SIZE and TYPE must list the same number of entries");
  }
  if (!h.counts.empty() && h.counts.size() != n) {
    return error("COUNT must list one per field", "COUNT");
  }
  for (size_t i = 0; i < n; ++i) {
    const long long size = h.sizes[i], count = h.counts.empty() ? 1 : h.counts[i];
    const std::string& type = h.types[i];
    if (size != 1 && size != 2 && size != 4 && size != 8) {
      return error("SIZE of field '" + h.fields[i] + "' is " + std::to_string(size) +
                       "; expected 1, 2, 4 or 8",
                   "SIZE");
    }
    if (type != "F" && type != "I" && type != "U") {
      return error("TYPE of field '" + h.fields[i] + "' is '" + type + "'; expected F, I or U",
                   "TYPE");
    }
    if (type == "F" && size != 4 && size != 8)
      return error("a TYPE F field has SIZE 4 or 8", "SIZE");
    if (count < 1 || count > 4096) {
      return error(
          "COUNT of field '" + h.fields[i] + "' is " + std::to_string(count) + "; expected 1..4096",
          "COUNT");
    }
  }
  for (const char* name : {"x", "y", "z"}) {
    if (std::find(h.fields.begin(), h.fields.end(), name) == h.fields.end()) {
      return error(std::string("PCD has no field '") + name + "'; expected FIELDS with x y z",
                   "FIELDS");
    }
  }
  if (h.width < 0 || h.height < 0) return error("expected WIDTH and HEIGHT before DATA");
  if (h.width > limits::kMaxCloudPoints || h.height > limits::kMaxCloudPoints ||
      (h.height > 0 && h.width > limits::kMaxCloudPoints / h.height)) {
    return error("WIDTH * HEIGHT is over the limit of " + std::to_string(limits::kMaxCloudPoints) +
                     " points",
                 "WIDTH");
  }
  if (h.points >= 0 && h.points != h.width * h.height)
    return error("POINTS != WIDTH * HEIGHT", "POINTS");
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed") {
    return error("DATA must be ascii, binary or binary_compressed, got '" + h.data + "'");
  }
  return Status::Ok();
}

// ascii rows: one per point, each with exactly `values` numbers (PCL would accept short or long
// rows and shift the columns).
Status CheckAsciiRows(const std::filesystem::path& path, std::istream& in, int first_line,
                      long long points, long long values) {
  std::string line;
  bool too_long = false;
  long long rows = 0;
  int line_number = first_line;
  while (GetBoundedLine(in, &line, limits::kMaxLineBytes, &too_long)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<std::string_view> tokens = SplitFields(line);
    if (tokens.empty()) continue;
    if (static_cast<long long>(tokens.size()) != values) {
      return Status::ParseError(path, line_number,
                                "expected " + std::to_string(values) +
                                    " values (one per FIELDS x "
                                    "COUNT), got " +
                                    std::to_string(tokens.size()));
    }
    if (++rows > points) break;
  }
  if (too_long) return Status::ParseError(path, line_number + 1, "data line too long");
  if (rows != points) {
    return Status::ParseError(path, line_number,
                              "the header declares " + std::to_string(points) + " points but " +
                                  (rows > points ? "more" : std::to_string(rows)) + " rows follow");
  }
  return Status::Ok();
}

// binary_compressed: `compressed_size uncompressed_size` (uint32 each) then the LZF data. The
// uncompressed size must be what the header declares and LZF cannot expand more than ~132x, so
// a tiny file cannot make PCL allocate gigabytes.
Status CheckCompressed(const std::filesystem::path& path, std::istream& in, long long body_bytes,
                       long long expected_bytes) {
  unsigned char sizes[8] = {};
  in.read(reinterpret_cast<char*>(sizes), 8);
  if (in.gcount() != 8) return Status::ParseError(path, 0, "binary_compressed data is truncated");
  auto u32 = [&](int at) {
    return static_cast<long long>(sizes[at]) | static_cast<long long>(sizes[at + 1]) << 8 |
           static_cast<long long>(sizes[at + 2]) << 16 |
           static_cast<long long>(sizes[at + 3]) << 24;
  };
  const long long compressed = u32(0), uncompressed = u32(4);
  if (compressed > body_bytes - 8 || uncompressed != expected_bytes ||
      uncompressed > compressed * limits::kMaxLzfExpansion + 64) {
    return Status::ParseError(path, 0,
                              "binary_compressed sizes do not fit: " + std::to_string(compressed) +
                                  " compressed / " + std::to_string(uncompressed) +
                                  " uncompressed bytes for " + std::to_string(expected_bytes) +
                                  " declared, " + std::to_string(body_bytes) +
                                  " bytes in the file");
  }
  return Status::Ok();
}

}  // namespace

Status CheckPcdHeader(const std::filesystem::path& path) {
  LINELOC_RETURN_IF_ERROR(limits::CheckRegularFile(path, UINTMAX_MAX));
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
    // PCL misplaces the data after blank header lines (a SEGV in PCDReader::read on a binary
    // file, found by fuzz_pcd): refuse them here.
    if (line.find_first_not_of(" \t") == std::string::npos) {
      return Status::ParseError(path, line_number,
                                "blank line in the PCD header; expected one header entry per "
                                "line up to DATA");
    }
    if (line[0] == '#') continue;
    LINELOC_RETURN_IF_ERROR(ParseLine(path, line_number, line, &header));
  }
  LINELOC_RETURN_IF_ERROR(CheckFields(path, line_number, header));
  long long point_bytes = 0, values = 0;
  for (size_t i = 0; i < header.fields.size(); ++i) {
    point_bytes += header.sizes[i] * (header.counts.empty() ? 1 : header.counts[i]);
    values += header.counts.empty() ? 1 : header.counts[i];
  }
  const long long points = header.width * header.height;
  const long long header_bytes = static_cast<long long>(in.tellg());
  const long long file_bytes = static_cast<long long>(std::filesystem::file_size(path));
  if (header.data == "ascii") return CheckAsciiRows(path, in, line_number, points, values);
  if (header.data == "binary_compressed") {
    return CheckCompressed(path, in, file_bytes - header_bytes, point_bytes * points);
  }
  if (header.data == "binary") {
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
