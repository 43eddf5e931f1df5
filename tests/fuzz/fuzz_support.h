#pragma once

// Support for the libFuzzer harnesses (tests/fuzz): every lineloc reader takes a path, so a
// harness writes its input into a scratch folder on a tmpfs (/dev/shm when there is one) and
// calls the reader on that file.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lineloc::fuzz {

// One reader under test: `run` feeds it one input.
struct FuzzReader {
  const char* name;
  void (*run)(std::string_view input);
};

// Every harnessed reader, by name (`fuzz_<name>` is its libFuzzer target).
const std::vector<FuzzReader>& Readers();
// The reader called `name`; aborts with the list of names when there is none.
const FuzzReader& FindReader(std::string_view name);

// A folder of this process (`/dev/shm/lineloc-fuzz-<pid>`, else under the temp dir), created on
// first use and removed at exit.
const std::filesystem::path& ScratchDir();
// Writes `content` to `dir/name` (parent folders created) and returns the path.
std::filesystem::path WriteScratchFile(const std::filesystem::path& dir, const std::string& name,
                                       std::string_view content);
// Writes contents[i] to dir/names[i] and removes dir/names[i] for the names past the contents
// (so no file of an earlier input is left over; cheaper than a fresh folder per input).
void WriteScratchFiles(const std::filesystem::path& dir, const std::vector<std::string>& names,
                       const std::vector<std::string_view>& contents);

// Multi-file inputs (dataset folders): the input is split at kPartSeparator into at most
// `max_parts` pieces; the last piece keeps any further separators.
inline constexpr std::string_view kPartSeparator = "\n@@\n";
std::vector<std::string_view> SplitParts(std::string_view input, std::size_t max_parts);

}  // namespace lineloc::fuzz
