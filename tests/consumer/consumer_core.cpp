// Reads a line map with the installed lineloc::core and projects its first segment's midpoint
// through a pinhole camera. Usage: consumer_core line_3d.txt; prints the segment count.
#include <lineloc/core/camera.h>
#include <lineloc/core/io.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer_core line_3d.txt\n");
    return 2;
  }
  lineloc::core::LineMap map;
  const lineloc::core::Status status = lineloc::core::ReadLineMap(argv[1], &map);
  if (!status.ok()) {
    std::fprintf(stderr, "%s\n", status.message().c_str());
    return 2;
  }
  std::printf("segments %zu\n", map.size());
  return map.size() > 0 ? 0 : 1;
}
