#include "lineloc/core/io.h"
#include "lineloc/core/pnp/pnp.h"

#include "../text_parse.h"
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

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
  return reader.EndStatus();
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

bool ReadPoint(const nlohmann::json& p, PointPair* pair) {
  return p.is_object() && p.contains("map_point") && p.contains("pixel") &&
         ReadVector(p["map_point"], 3, pair->point_in_map.data()) &&
         ReadVector(p["pixel"], 2, pair->pixel.data());
}

bool ReadLine(const nlohmann::json& p, LinePair* pair) {
  return p.is_object() && p.contains("map_line") && p.contains("segment") &&
         p["map_line"].is_array() && p["map_line"].size() == 2 && p["segment"].is_array() &&
         p["segment"].size() == 2 && ReadVector(p["map_line"][0], 3, pair->line_in_map.p1.data()) &&
         ReadVector(p["map_line"][1], 3, pair->line_in_map.p2.data()) &&
         ReadVector(p["segment"][0], 2, pair->segment.p1.data()) &&
         ReadVector(p["segment"][1], 2, pair->segment.p2.data());
}

// "map_line_id": a map line's 0-based index, or -1 (also when absent) for unknown.
bool ReadLineId(const nlohmann::json& pair, int* id) {
  *id = -1;
  if (!pair.contains("map_line_id")) return true;
  const nlohmann::json& value = pair["map_line_id"];
  if (!value.is_number_integer()) return false;
  const long long v = value.get<long long>();
  if (v < -1 || v > std::numeric_limits<int>::max()) return false;
  *id = static_cast<int>(v);
  return true;
}

// "source": "map_line" (also when absent: files before cloud points) or "cloud".
bool ReadSource(const nlohmann::json& pair, PairSource* source) {
  *source = PairSource::kMapLine;
  if (!pair.contains("source")) return true;
  return pair["source"].is_string() &&
         ParseEnum(kPairSourceNames, pair["source"].get<std::string>(), source);
}

Status BadLineId(const std::filesystem::path& path, const char* what, size_t i) {
  return Status::ParseError(path, 0,
                            std::string(what) + " " + std::to_string(i + 1) +
                                ": map_line_id must be a map line's 0-based index (an integer), "
                                "or -1 when unknown");
}

Status ParsePairsJsonUnchecked(const std::string& text, const std::filesystem::path& path,
                               PointPairSet* set) {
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
    PointPair pair;
    if (!ReadPoint(j["pairs"][i], &pair)) {
      return Status::ParseError(path, 0,
                                "pair " + std::to_string(i + 1) +
                                    ": expected {\"map_point\": [x, y, z], \"pixel\": "
                                    "[u, v]} with finite numbers");
    }
    if (!ReadLineId(j["pairs"][i], &pair.map_line_id)) return BadLineId(path, "pair", i);
    if (!ReadSource(j["pairs"][i], &pair.source)) {
      return Status::ParseError(path, 0,
                                "pair " + std::to_string(i + 1) + ": \"source\" must be one of " +
                                    AllowedNames(kPairSourceNames, ", "));
    }
    set->pairs.push_back(pair);
  }
  const nlohmann::json lines = j.value("line_pairs", nlohmann::json::array());
  for (size_t i = 0; i < lines.size(); ++i) {
    LinePair pair;
    if (!ReadLine(lines[i], &pair)) {
      return Status::ParseError(path, 0,
                                "line pair " + std::to_string(i + 1) +
                                    ": expected {\"map_line\": [[x, y, z], [x, y, z]], "
                                    "\"segment\": [[u, v], [u, v]]} with finite numbers");
    }
    if (!ReadLineId(lines[i], &pair.map_line_id)) return BadLineId(path, "line pair", i);
    set->line_pairs.push_back(pair);
  }
  return Status::Ok();
}

// nlohmann::json throws on type mismatches; the exception stops at this boundary.
Status ParsePairsJson(const std::string& text, const std::filesystem::path& path,
                      PointPairSet* set) {
  try {
    return ParsePairsJsonUnchecked(text, path, set);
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
  if (json) {
    std::string text;
    LINELOC_RETURN_IF_ERROR(ReadFileToString(path, &text));
    LINELOC_RETURN_IF_ERROR(PointPairsFromJson(text, path, set));
  } else {
    LINELOC_RETURN_IF_ERROR(ReadPairsText(path, set));
  }
  if (set->empty()) return Status::ParseError(path, 0, "no point or line pairs");
  return Status::Ok();
}

Status PointPairsFromJson(const std::string& text, const std::filesystem::path& origin,
                          PointPairSet* set) {
  *set = PointPairSet();
  return ParsePairsJson(text, origin, set);
}

std::string PointPairsToJson(const PointPairSet& set) {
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
         {"map_line_id", p.map_line_id},
         {"source", NameOf(kPairSourceNames, p.source)}});
  }
  if (!set.line_pairs.empty()) j["line_pairs"] = nlohmann::json::array();
  for (const LinePair& l : set.line_pairs) {
    const Segment3d& m = l.line_in_map;
    j["line_pairs"].push_back(
        {{"map_line", {{m.p1.x(), m.p1.y(), m.p1.z()}, {m.p2.x(), m.p2.y(), m.p2.z()}}},
         {"segment", {{l.segment.p1.x(), l.segment.p1.y()}, {l.segment.p2.x(), l.segment.p2.y()}}},
         {"map_line_id", l.map_line_id}});
  }
  return j.dump(2) + "\n";
}

Status WritePointPairs(const std::filesystem::path& path, const PointPairSet& set) {
  return WriteFileAtomic(path, PointPairsToJson(set));
}

namespace {
std::vector<int> PairLineIds(const PointPairSet& set) {
  std::vector<int> ids;
  for (const PointPair& p : set.pairs) ids.push_back(p.map_line_id);
  for (const LinePair& p : set.line_pairs) ids.push_back(p.map_line_id);
  return ids;
}

// A cloud point lies on no map line: finite, and at most max_cloud_outside_m outside the map's
// bounding box (its distance to the box: the norm of the per-axis excess).
Status CheckCloudPoint(const Eigen::Vector3d& p, size_t i, const LineMap& map,
                       const std::filesystem::path& pairs_path, const PnpOptions& options) {
  char buffer[256];
  if (!p.allFinite()) {
    std::snprintf(buffer, sizeof(buffer), ": pair %zu's cloud point is not finite", i + 1);
    return Status::InvalidArgument(pairs_path.string() + buffer);
  }
  const Eigen::AlignedBox3d box = map.Bounds();
  const Eigen::Vector3d excess =
      (box.min() - p).cwiseMax(p - box.max()).cwiseMax(Eigen::Vector3d::Zero());
  if (!box.isEmpty() && excess.norm() <= options.max_cloud_outside_m) return Status::Ok();
  std::snprintf(buffer, sizeof(buffer),
                ": pair %zu's cloud point (%.2f, %.2f, %.2f) lies %.2f m outside the map's "
                "bounding box (limit %.2f m, pnp.max_cloud_outside_m); are these pairs from "
                "another map?",
                i + 1, p.x(), p.y(), p.z(), excess.norm(), options.max_cloud_outside_m);
  return Status::InvalidArgument(pairs_path.string() + buffer);
}
}  // namespace

Status CheckPairsAgainstMap(const PointPairSet& set, const LineMap& map,
                            const std::filesystem::path& pairs_path, const PnpOptions& options) {
  if (!set.map_fingerprint.empty() && set.map_fingerprint != MapFingerprint(map)) {
    return Status::InvalidArgument(pairs_path.string() + ": the pairs were labelled on map '" +
                                   set.map_name + "' (content hash " + set.map_fingerprint +
                                   "), not on this map (content hash " + MapFingerprint(map) + ")");
  }
  for (const int id : PairLineIds(set)) {
    if (id >= static_cast<long long>(map.size())) {
      return Status::InvalidArgument(pairs_path.string() + ": a pair names map line " +
                                     std::to_string(id) + " but the map has " +
                                     std::to_string(map.size()) + " lines (ids 0.." +
                                     std::to_string(map.size() - 1) + ")");
    }
  }
  auto distance = [&map](const Eigen::Vector3d& p) {
    double best = std::numeric_limits<double>::infinity();
    for (const Segment3d& s : map.segments) best = std::min(best, s.DistanceToSegment(p));
    return best;
  };
  for (size_t i = 0; i < set.line_pairs.size(); ++i) {
    const Segment3d& l = set.line_pairs[i].line_in_map;
    const double best = std::max(distance(l.p1), distance(l.p2));
    if (best > options.max_map_distance_m) {
      char buffer[256];
      std::snprintf(buffer, sizeof(buffer),
                    ": line pair %zu's map line is %.2f m from the nearest map line (limit "
                    "%.2f m); are these pairs from another map?",
                    i + 1, best, options.max_map_distance_m);
      return Status::InvalidArgument(pairs_path.string() + buffer);
    }
  }
  for (size_t i = 0; i < set.pairs.size(); ++i) {
    const PointPair& pair = set.pairs[i];
    if (pair.source == PairSource::kCloud) {
      LINELOC_RETURN_IF_ERROR(CheckCloudPoint(pair.point_in_map, i, map, pairs_path, options));
      continue;
    }
    const double best = distance(pair.point_in_map);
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
