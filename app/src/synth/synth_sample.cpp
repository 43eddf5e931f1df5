// The bundled sample: a rendered sequence generated on first use from assets/sample/synth.yaml
// and cached per content hash of that file.
#include "lineloc/app/synth_sequence.h"
#include "lineloc/core/io.h"
#include "lineloc/core/options.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <functional>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;

// Bump when the generator changes what it writes for the same description.
constexpr const char* kGeneratorVersion = "synth-1";

fs::path CacheRoot() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return fs::path(xdg) / "lineloc";
  if (const char* home = std::getenv("HOME"); home && *home) {
    return fs::path(home) / ".cache" / "lineloc";
  }
  return fs::temp_directory_path() / "lineloc-cache";
}

}  // namespace

core::Status ReadSynthDescription(const fs::path& path, SynthOptions* options) {
  core::ConfigFile file;
  LINELOC_RETURN_IF_ERROR(file.Load(path));
  const core::ConfigSection section = core::MakeSection("synth", "rendered sequence", options);
  LINELOC_RETURN_IF_ERROR(file.CheckSections({section}));
  LINELOC_RETURN_IF_ERROR(file.Apply(section));
  std::string error;
  if (!options->IsValid(&error)) {
    return core::Status::InvalidArgument(path.string() + ": synth: " + error);
  }
  return core::Status::Ok();
}

core::Status EnsureRenderedSample(const fs::path& description, RenderedSample* sample) {
  std::string text;
  LINELOC_RETURN_IF_ERROR(core::ReadFileToString(description, &text));
  SynthOptions options;
  LINELOC_RETURN_IF_ERROR(ReadSynthDescription(description, &options));
  char hash[32];
  std::snprintf(hash, sizeof(hash), "%016zx",
                std::hash<std::string>{}(std::string(kGeneratorVersion) + "\n" + text));
  sample->dataset = CacheRoot() / ("sample-" + std::string(hash));
  sample->map = sample->dataset / "true_lines.txt";
  sample->generated = false;
  std::error_code ec;
  if (fs::exists(sample->dataset / "synth.yaml", ec)) return core::Status::Ok();  // complete
  // Generate beside the final folder, then rename: an interrupted run leaves no half sample,
  // and of two processes generating at once the first rename wins (the other's copy is dropped).
  const fs::path partial =
      sample->dataset.string() + ".partial-" + std::to_string(static_cast<long long>(::getpid()));
  fs::remove_all(partial, ec);
  SynthSummary summary;
  LINELOC_RETURN_IF_ERROR(WriteSynthSequence(partial, options, &summary));
  fs::rename(partial, sample->dataset, ec);
  if (ec) {
    fs::remove_all(partial, ec);
    if (fs::exists(sample->dataset / "synth.yaml", ec)) return core::Status::Ok();
    return core::Status::Unavailable(sample->dataset.string() +
                                     ": cannot move the generated sample into place");
  }
  sample->generated = true;
  sample->seconds = summary.total_s;
  return core::Status::Ok();
}

}  // namespace lineloc::app
