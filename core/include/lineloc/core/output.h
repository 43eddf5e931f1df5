#pragma once

// Outputs written while a run goes on, and multi-file outputs (core/src/atomic_io.cpp; the whole
// files: io.h's WriteFileAtomic). Failures are Status::IoError (exit 3); docs/limits.md.

#include "lineloc/core/io.h"
#include "lineloc/core/status.h"
#include "lineloc/core/trajectory.h"

#include <filesystem>
#include <functional>
#include <string>

namespace lineloc::core {

// A file written while a run goes on (`lineloc track --out / --stats`): Open creates
// `path.partial` (the name says the run is not complete), every Append goes to the kernel at once
// (one write(2): a kill keeps every row appended so far), Finish fsyncs it and renames it to
// `path`. Until Finish an old `path` is untouched; an unfinished file stays as `path.partial`.
class StreamingFile {
 public:
  StreamingFile() = default;
  ~StreamingFile();
  StreamingFile(const StreamingFile&) = delete;
  StreamingFile& operator=(const StreamingFile&) = delete;

  Status Open(const std::filesystem::path& path);
  Status Append(const std::string& text);
  Status Finish();
  bool is_open() const { return fd_ >= 0; }
  std::filesystem::path partial_path() const;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

// A multi-file output built beside its target and renamed into place: `write` fills a fresh
// `dir.partial.<pid>`; only when it succeeds is an old `dir` moved aside, the new one renamed to
// `dir` and the old one removed, so `dir` is always one complete run, never a mix of two. An
// existing `dir` is replaced only when it is empty or holds `marker` (a file every complete
// output of this kind has, e.g. simulation.yaml): any other folder is an error, never deleted.
// On failure the partial folder is removed and an old `dir` kept.
Status ReplaceFolder(const std::filesystem::path& dir, const std::string& marker,
                     const std::function<Status(const std::filesystem::path& tmp)>& write);

// A trajectory file a pose at a time (WriteTrajectory writes the same bytes): the header (from
// `frames`' source and target frames; empty for KITTI) and one pose's line.
std::string TrajectoryHeader(const Trajectory& frames, TrajectoryFormat format);
std::string TrajectoryRow(const StampedPose& pose, TrajectoryFormat format);

}  // namespace lineloc::core
