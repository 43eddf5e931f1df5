// Scanner viewpoints file (`lineloc extract-lines --viewpoints`, `lineloc synth`'s
// scan_viewpoints.txt).
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/io.h"

#include "../text_parse.h"

#include <cstdio>
#include <string>

namespace lineloc::core {

using internal::LineReader;
using internal::ParseNumbers;

Status ReadViewpoints(const std::filesystem::path& path, std::vector<Eigen::Vector3d>* viewpoints) {
  LineReader reader(path);
  LINELOC_RETURN_IF_ERROR(reader.Open());
  viewpoints->clear();
  std::string line;
  std::vector<double> v;
  while (reader.Next(&line)) {
    LINELOC_RETURN_IF_ERROR(ParseNumbers(reader, line, 3, 3, &v));
    if (viewpoints->size() >= static_cast<size_t>(kMaxViewpoints)) {
      return reader.Error("more than " + std::to_string(kMaxViewpoints) + " viewpoints");
    }
    viewpoints->emplace_back(v[0], v[1], v[2]);
  }
  if (viewpoints->empty()) {
    return Status::ParseError(path, 0, "no viewpoints; expected `x y z` per line");
  }
  return Status::Ok();
}

Status WriteViewpoints(const std::filesystem::path& path,
                       const std::vector<Eigen::Vector3d>& viewpoints) {
  std::string out = "# scanner viewpoints: x y z (metres, the cloud's frame)\n";
  char line[128];
  for (const Eigen::Vector3d& p : viewpoints) {
    std::snprintf(line, sizeof(line), "%.9g %.9g %.9g\n", p.x(), p.y(), p.z());
    out += line;
  }
  return WriteFileAtomic(path, out);
}

}  // namespace lineloc::core
