#include "lineloc/core/io.h"
#include "lineloc/core/pnp/pnp.h"

#include "../text_parse.h"
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

namespace lineloc::core {
namespace {

constexpr const char* kFormat = "lineloc-pairs-1";

Status ReadPairsText(const std::filesystem::path& path, PointPairSet* set) {
  internal::LineReader reader(path);
  LINELOC_RETURN_IF_ERROR(reader.Open());
  std::string line;
  std::vector<double> v;
  while (reader.Next(&line)) {
    LINELOC_RETURN_IF_ERROR(internal::ParseNumbers(reader, line, 5, 5, &v));
    PointPair pair;
    pair.point_in_map = {v[0], v[1], v[2]};
    pair.pixel = {v[3], v[4]};
    set->pairs.push_back(pair);
  }
  return Status::Ok();
}

bool ReadVector(const nlohmann::json& j, int n, double* out) {
  if (!j.is_array() || static_cast<int>(j.size()) != n) return false;
  for (int i = 0; i < n; ++i) {
    if (!j[i].is_number()) return false;
    out[i] = j[i].get<double>();
    if (!std::isfinite(out[i])) return false;
  }
  return true;
}

Status ReadPairsJsonUnchecked(const std::filesystem::path& path, PointPairSet* set) {
  std::string text;
  LINELOC_RETURN_IF_ERROR(ReadFileToString(path, &text));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    return Status::ParseError(path, 0, std::string("invalid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string() ||
      j["format"].get<std::string>() != kFormat) {
    return Status::ParseError(
        path, 0, std::string("expected a JSON object with \"format\": \"") + kFormat + "\"");
  }
  set->map_name = j.value("map", "");
  set->map_fingerprint = j.value("map_fingerprint", "");
  set->frame_time_s = j.value("frame_time_s", -1.0);
  if (!j.contains("pairs") || !j["pairs"].is_array()) {
    return Status::ParseError(path, 0, "expected a \"pairs\" array");
  }
  for (size_t i = 0; i < j["pairs"].size(); ++i) {
    const nlohmann::json& p = j["pairs"][i];
    PointPair pair;
    if (!p.is_object() || !p.contains("map_point") || !p.contains("pixel") ||
        !ReadVector(p["map_point"], 3, pair.point_in_map.data()) ||
        !ReadVector(p["pixel"], 2, pair.pixel.data())) {
      return Status::ParseError(path, 0,
                                "pair " + std::to_string(i + 1) +
                                    ": expected {\"map_point\": [x, y, z], \"pixel\": "
                                    "[u, v]} with finite numbers");
    }
    pair.map_line_id = p.value("map_line_id", -1);
    set->pairs.push_back(pair);
  }
  return Status::Ok();
}

// nlohmann::json throws on type mismatches; the exception stops at this boundary.
Status ReadPairsJson(const std::filesystem::path& path, PointPairSet* set) {
  try {
    return ReadPairsJsonUnchecked(path, set);
  } catch (const nlohmann::json::exception& e) {
    return Status::ParseError(path, 0, std::string("unexpected JSON content: ") + e.what());
  }
}

}  // namespace

std::string MapFingerprint(const LineMap& map) {
  // FNV-1a over the count and the coordinates rounded to millimetres.
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](std::int64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= static_cast<std::uint64_t>((v >> (8 * i)) & 0xff);
      h *= 1099511628211ULL;
    }
  };
  mix(static_cast<std::int64_t>(map.size()));
  for (const Segment3d& s : map.segments) {
    for (int k = 0; k < 3; ++k) {
      mix(std::llround(s.p1[k] * 1000.0));
      mix(std::llround(s.p2[k] * 1000.0));
    }
  }
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

Status ReadPointPairs(const std::filesystem::path& path, PointPairSet* set) {
  *set = PointPairSet();
  std::ifstream in(path);
  char first = 0;
  while (in.get(first) && std::isspace(static_cast<unsigned char>(first))) {
  }
  const bool json = path.extension() == ".json" || first == '{';
  LINELOC_RETURN_IF_ERROR(json ? ReadPairsJson(path, set) : ReadPairsText(path, set));
  if (set->pairs.empty()) return Status::ParseError(path, 0, "no point pairs");
  return Status::Ok();
}

Status WritePointPairs(const std::filesystem::path& path, const PointPairSet& set) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["map"] = set.map_name;
  j["map_fingerprint"] = set.map_fingerprint;
  j["frame_time_s"] = set.frame_time_s;
  j["pairs"] = nlohmann::json::array();
  for (const PointPair& p : set.pairs) {
    j["pairs"].push_back(
        {{"map_point", {p.point_in_map.x(), p.point_in_map.y(), p.point_in_map.z()}},
         {"pixel", {p.pixel.x(), p.pixel.y()}},
         {"map_line_id", p.map_line_id}});
  }
  return WriteFileAtomic(path, j.dump(2) + "\n");
}

Status CheckPairsAgainstMap(const PointPairSet& set, const LineMap& map,
                            const std::filesystem::path& pairs_path, const PnpOptions& options) {
  if (!set.map_fingerprint.empty() && set.map_fingerprint != MapFingerprint(map)) {
    return Status::InvalidArgument(pairs_path.string() + ": the pairs were labelled on map '" +
                                   set.map_name + "' (fingerprint " + set.map_fingerprint +
                                   "), not on this map (" + MapFingerprint(map) + ")");
  }
  for (size_t i = 0; i < set.pairs.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (const Segment3d& s : map.segments) {
      best = std::min(best, s.DistanceToSegment(set.pairs[i].point_in_map));
    }
    if (best > options.max_map_distance_m) {
      char buffer[256];
      std::snprintf(buffer, sizeof(buffer),
                    ": pair %zu's 3D point is %.2f m from the nearest map line (limit %.2f m); "
                    "are these pairs from another map?",
                    i + 1, best, options.max_map_distance_m);
      return Status::InvalidArgument(pairs_path.string() + buffer);
    }
  }
  return Status::Ok();
}

}  // namespace lineloc::core
