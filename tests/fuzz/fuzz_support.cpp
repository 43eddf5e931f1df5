#include "fuzz_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

namespace lineloc::fuzz {
namespace fs = std::filesystem;

namespace {

fs::path g_scratch;

void RemoveScratch() {
  std::error_code ec;
  if (!g_scratch.empty()) fs::remove_all(g_scratch, ec);
}

}  // namespace

const fs::path& ScratchDir() {
  if (g_scratch.empty()) {
    std::error_code ec;
    const fs::path base =
        fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
    g_scratch = base / ("lineloc-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(g_scratch);
    std::atexit(RemoveScratch);
  }
  return g_scratch;
}

fs::path WriteScratchFile(const fs::path& dir, const std::string& name, std::string_view content) {
  const fs::path path = dir / name;
  std::error_code ec;
  if (!fs::is_directory(path.parent_path(), ec)) fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

void WriteScratchFiles(const fs::path& dir, const std::vector<std::string>& names,
                       const std::vector<std::string_view>& contents) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i < contents.size()) {
      WriteScratchFile(dir, names[i], contents[i]);
    } else {
      std::error_code ec;
      fs::remove(dir / names[i], ec);
    }
  }
}

std::vector<std::string_view> SplitParts(std::string_view input, std::size_t max_parts) {
  std::vector<std::string_view> parts;
  while (parts.size() + 1 < max_parts) {
    const std::size_t at = input.find(kPartSeparator);
    if (at == std::string_view::npos) break;
    parts.push_back(input.substr(0, at));
    input.remove_prefix(at + kPartSeparator.size());
  }
  parts.push_back(input);
  return parts;
}

const FuzzReader& FindReader(std::string_view name) {
  for (const FuzzReader& reader : Readers()) {
    if (name == reader.name) return reader;
  }
  std::fprintf(stderr, "fuzz: no reader '%.*s'; readers:", static_cast<int>(name.size()),
               name.data());
  for (const FuzzReader& reader : Readers()) std::fprintf(stderr, " %s", reader.name);
  std::fprintf(stderr, "\n");
  std::abort();
}

}  // namespace lineloc::fuzz
