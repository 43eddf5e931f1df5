#include "ply_reader.h"

#include "lineloc/core/limits.h"

#include "text_parse.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace lineloc::core::internal {
namespace {

enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

constexpr int kMaxHeaderLines = 1000;

struct PlyProperty {
  std::string name;
  std::string type;
  int size = 0;  // bytes
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  size_t vertex_count = 0;
  std::vector<PlyProperty> vertex_properties;
  std::array<int, 3> xyz = {-1, -1, -1};  // property index of x, y, z
  int header_lines = 0;
};

int ScalarSize(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32") return 4;
  if (type == "float" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

double DecodeScalar(const char* bytes, const PlyProperty& p, bool swap) {
  char buffer[8];
  std::memcpy(buffer, bytes, p.size);
  if (swap) std::reverse(buffer, buffer + p.size);
  const std::string& t = p.type;
  if (t == "float" || t == "float32") {
    float v;
    std::memcpy(&v, buffer, 4);
    return v;
  }
  if (t == "double" || t == "float64") {
    double v;
    std::memcpy(&v, buffer, 8);
    return v;
  }
  if (t == "int" || t == "int32") {
    int32_t v;
    std::memcpy(&v, buffer, 4);
    return v;
  }
  if (t == "uint" || t == "uint32") {
    uint32_t v;
    std::memcpy(&v, buffer, 4);
    return v;
  }
  if (t == "short" || t == "int16") {
    int16_t v;
    std::memcpy(&v, buffer, 2);
    return v;
  }
  if (t == "ushort" || t == "uint16") {
    uint16_t v;
    std::memcpy(&v, buffer, 2);
    return v;
  }
  if (t == "char" || t == "int8") return static_cast<int8_t>(buffer[0]);
  return static_cast<uint8_t>(buffer[0]);
}

Status ParseHeader(const std::filesystem::path& path, std::istream& in, PlyHeader* header) {
  std::string line;
  auto error = [&](const std::string& what) {
    return Status::ParseError(path, header->header_lines, what);
  };
  bool in_vertex = false, seen_vertex = false, seen_format = false;
  bool too_long = false;
  while (GetBoundedLine(in, &line, limits::kMaxLineBytes, &too_long)) {
    if (++header->header_lines > kMaxHeaderLines) return error("the header is too long");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (header->header_lines == 1) {
      if (line != "ply") return error("not a PLY file: expected 'ply' on the first line");
      continue;
    }
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") break;
    if (keyword == "comment" || keyword == "obj_info" || keyword.empty()) continue;
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format == "ascii")
        header->format = PlyFormat::kAscii;
      else if (format == "binary_little_endian")
        header->format = PlyFormat::kBinaryLittle;
      else if (format == "binary_big_endian")
        header->format = PlyFormat::kBinaryBig;
      else
        return error("unknown PLY format '" + format + "'");
      seen_format = true;
    } else if (keyword == "element") {
      std::string name, count_text, extra;
      long long count = -1;
      words >> name >> count_text;
      if (!ParseInt64(count_text, &count) || count < 0 || (words >> extra)) {
        return error("expected 'element NAME COUNT' with COUNT a whole number >= 0, got '" +
                     count_text + "'");
      }
      if (count > limits::kMaxCloudPoints) {
        return error("element count " + count_text + " is over the limit of " +
                     std::to_string(limits::kMaxCloudPoints));
      }
      if (name == "vertex") {
        if (seen_vertex) return error("a second vertex element");
        header->vertex_count = static_cast<size_t>(count);
        in_vertex = seen_vertex = true;
      } else {
        if (!seen_vertex) return error("the vertex element must come first (found '" + name + "')");
        in_vertex = false;
      }
    } else if (keyword == "property") {
      if (!in_vertex) continue;
      PlyProperty p;
      words >> p.type >> p.name;
      if (p.type == "list") return error("list properties in the vertex element are unsupported");
      p.size = ScalarSize(p.type);
      if (p.size == 0) return error("unknown PLY property type '" + p.type + "'");
      for (int axis = 0; axis < 3; ++axis) {
        if (p.name == std::string(1, "xyz"[axis]))
          header->xyz[axis] = static_cast<int>(header->vertex_properties.size());
      }
      header->vertex_properties.push_back(p);
    } else {
      return error("unknown PLY header keyword '" + keyword + "'");
    }
  }
  if (line != "end_header") return error("the header has no end_header line");
  if (!seen_format) return error("the header has no format line");
  if (!seen_vertex) return error("no vertex element");
  for (int axis = 0; axis < 3; ++axis) {
    if (header->xyz[axis] < 0) return error("the vertex element has no x, y and z properties");
  }
  return Status::Ok();
}

Status ReadAsciiVertices(const std::filesystem::path& path, std::istream& in,
                         const PlyHeader& header, PointCloud* cloud) {
  std::string line;
  int line_number = header.header_lines;
  const size_t fields = header.vertex_properties.size();
  bool too_long = false;
  while (cloud->points.size() < header.vertex_count) {
    if (!GetBoundedLine(in, &line, limits::kMaxLineBytes, &too_long)) {
      if (too_long) return Status::ParseError(path, line_number + 1, "vertex line too long");
      return Status::ParseError(path, line_number,
                                "the file ends after " + std::to_string(cloud->points.size()) +
                                    " of " + std::to_string(header.vertex_count) + " vertices");
    }
    ++line_number;
    const std::vector<std::string_view> tokens = SplitFields(line);
    if (tokens.size() != fields) {
      return Status::ParseError(path, line_number,
                                "expected " + std::to_string(fields) + " vertex values, got " +
                                    std::to_string(tokens.size()));
    }
    Eigen::Vector3f p;
    for (int axis = 0; axis < 3; ++axis) {
      double value = 0.0;
      const std::string_view token = tokens[header.xyz[axis]];
      // NaN and Inf are kept (ExtractLines counts and drops them); garbage is an error.
      if (!ParseFiniteDouble(token, &value)) {
        const std::string text(token);
        if (text == "nan" || text == "NaN" || text == "-nan" || text == "inf" || text == "-inf") {
          value = std::strtod(text.c_str(), nullptr);
        } else {
          return Status::ParseError(path, line_number, "'" + text + "' is not a number");
        }
      }
      p[axis] = static_cast<float>(value);
    }
    cloud->points.push_back(p);
  }
  return Status::Ok();
}

Status ReadBinaryVertices(const std::filesystem::path& path, std::istream& in,
                          const PlyHeader& header, PointCloud* cloud) {
  std::vector<int> offsets;
  int stride = 0;
  for (const PlyProperty& p : header.vertex_properties) {
    offsets.push_back(stride);
    stride += p.size;
  }
  std::vector<char> bytes(header.vertex_count * stride);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<size_t>(in.gcount()) != bytes.size()) {
    return Status::ParseError(path, 0,
                              "the file ends after " +
                                  std::to_string(in.gcount() / std::max(1, stride)) + " of " +
                                  std::to_string(header.vertex_count) + " binary vertices");
  }
  const bool file_is_little = header.format == PlyFormat::kBinaryLittle;
  const bool swap = file_is_little != (std::endian::native == std::endian::little);
  cloud->points.resize(header.vertex_count);
  for (size_t i = 0; i < header.vertex_count; ++i) {
    const char* vertex = bytes.data() + i * stride;
    for (int axis = 0; axis < 3; ++axis) {
      const int index = header.xyz[axis];
      cloud->points[i][axis] = static_cast<float>(
          DecodeScalar(vertex + offsets[index], header.vertex_properties[index], swap));
    }
  }
  return Status::Ok();
}

// The header's vertex count against what the rest of the file can hold, before allocating: a
// binary vertex takes its stride, an ascii one at least two bytes per value ("0 0 0\n").
Status CheckVertexCount(const std::filesystem::path& path, std::istream& in,
                        const PlyHeader& header) {
  const long long header_bytes = static_cast<long long>(in.tellg());
  std::error_code ec;
  const long long body =
      static_cast<long long>(std::filesystem::file_size(path, ec)) - std::max(0LL, header_bytes);
  long long stride = 0;
  for (const PlyProperty& p : header.vertex_properties) stride += p.size;
  const bool binary = header.format != PlyFormat::kAscii;
  const long long per_vertex =
      binary ? stride : 2 * static_cast<long long>(header.vertex_properties.size());
  if (ec || static_cast<long long>(header.vertex_count) > body / std::max(1LL, per_vertex)) {
    return Status::ParseError(path, header.header_lines,
                              "the header declares " + std::to_string(header.vertex_count) +
                                  " vertices but the file holds " + std::to_string(body) +
                                  " bytes after the header (at least " +
                                  std::to_string(per_vertex) + " per vertex)");
  }
  return Status::Ok();
}

}  // namespace

Status ReadPly(const std::filesystem::path& path, PointCloud* cloud) {
  LINELOC_RETURN_IF_ERROR(limits::CheckRegularFile(path, UINTMAX_MAX));
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound(path.string() + ": cannot open");
  PlyHeader header;
  LINELOC_RETURN_IF_ERROR(ParseHeader(path, in, &header));
  LINELOC_RETURN_IF_ERROR(CheckVertexCount(path, in, header));
  if (header.format == PlyFormat::kAscii) return ReadAsciiVertices(path, in, header, cloud);
  return ReadBinaryVertices(path, in, header, cloud);
}

}  // namespace lineloc::core::internal
