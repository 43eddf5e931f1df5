// The one place lineloc writes files (docs/limits.md, "Writers"): whole files by
// write-temp-then-rename, whole folders by build-beside-then-rename, and files that grow while a
// run goes on (`.partial`, renamed at the end). Failures are Status::IoError (exit 3), never bad
// input; nothing here leaves a truncated target behind.
#include "lineloc/core/io.h"
#include "lineloc/core/limits.h"
#include "lineloc/core/output.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace lineloc::core {
namespace {

namespace fs = std::filesystem;

Status WriteError(const fs::path& path, const std::string& what, int error) {
  return Status::IoError(path.string() + ": " + what + ": " + std::strerror(error) +
                         (error == ENOSPC ? " (disk full)" : ""));
}

// write(2) until every byte is out; 0 or the errno of the failure (EIO for a 0-byte write).
int WriteAll(int fd, const char* data, size_t size) {
  size_t written = 0;
  while (written < size) {
    const ssize_t n = ::write(fd, data + written, size - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    written += static_cast<size_t>(n);
  }
  return 0;
}

// fsync then close; 0 or the errno of the first failure.
int SyncAndClose(int fd) {
  const int sync_error = ::fsync(fd) != 0 ? errno : 0;
  const int close_error = ::close(fd) != 0 ? errno : 0;
  return sync_error != 0 ? sync_error : close_error;
}

// True when an existing folder may be replaced: it is empty or holds `marker`.
bool Replaceable(const fs::path& dir, const std::string& marker) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  if (!marker.empty() && fs::exists(dir / marker, ec)) return true;
  return fs::is_empty(dir, ec) && !ec;
}

}  // namespace

Status ReadFileToString(const fs::path& path, std::string* content) {
  LINELOC_RETURN_IF_ERROR(limits::CheckRegularFile(path, limits::kMaxWholeFileBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Unavailable(path.string() + ": cannot open for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  *content = buffer.str();
  return Status::Ok();
}

// Write-temp-then-rename: the content goes to a fresh `path.tmp.<pid>.<n>` in the same folder,
// is flushed to disk (fsync), then renamed over `path`. A failure at any step removes the temp
// file and leaves the old `path` untouched.
Status WriteFileAtomic(const fs::path& path, const std::string& content) {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  const std::string tmp = path.string() + ".tmp." + std::to_string(::getpid()) + "." +
                          std::to_string(counter.fetch_add(1));
  auto fail = [&](const std::string& what, int error) {
    ::unlink(tmp.c_str());
    return WriteError(path, what, error);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return fail("cannot create a temporary file", errno);
  if (const int error = WriteAll(fd, content.data(), content.size()); error != 0) {
    ::close(fd);
    return fail("write failed", error);
  }
  if (const int error = SyncAndClose(fd); error != 0) return fail("write failed", error);
  if (::rename(tmp.c_str(), path.c_str()) != 0) return fail("cannot replace the file", errno);
  return Status::Ok();
}

Status ReplaceFolder(const fs::path& dir, const std::string& marker,
                     const std::function<Status(const fs::path& tmp)>& write) {
  const fs::path clean = dir.lexically_normal();
  const fs::path target = clean.filename().empty() ? clean.parent_path() : clean;
  std::error_code ec;
  const bool had_old = fs::exists(target, ec);
  if (had_old && !Replaceable(target, marker)) {
    return Status::InvalidArgument(
        target.string() + ": exists and is not an earlier output of this command" +
        (marker.empty() ? std::string() : " (no " + marker + " in it)") +
        "; expected a new or empty folder, or one this command wrote (it is replaced whole)");
  }
  const std::string pid = std::to_string(::getpid());
  const fs::path tmp = target.string() + ".partial." + pid, old = target.string() + ".old." + pid;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) return Status::IoError(tmp.string() + ": cannot create the folder: " + ec.message());
  const Status status = write(tmp);
  if (!status.ok()) {
    fs::remove_all(tmp, ec);
    return status;
  }
  if (had_old) fs::rename(target, old, ec);
  if (!ec) fs::rename(tmp, target, ec);
  if (ec) {
    const std::string message = ec.message();
    if (had_old && !fs::exists(target)) fs::rename(old, target, ec);
    fs::remove_all(tmp, ec);
    return Status::IoError(target.string() + ": cannot replace the folder: " + message);
  }
  if (had_old) fs::remove_all(old, ec);
  return Status::Ok();
}

Status WriteFolderAtomic(const fs::path& dir,
                         const std::function<Status(const fs::path& tmp)>& write) {
  return ReplaceFolder(dir, "", write);
}

StreamingFile::~StreamingFile() {
  if (fd_ >= 0) ::close(fd_);  // not finished: the `.partial` file stays, marked incomplete
}

fs::path StreamingFile::partial_path() const {
  fs::path partial = path_;
  partial += ".partial";
  return partial;
}

Status StreamingFile::Open(const fs::path& path) {
  if (fd_ >= 0) ::close(fd_);
  path_ = path;
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  const fs::path partial = partial_path();
  fd_ = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) return WriteError(partial, "cannot create the file", errno);
  return Status::Ok();
}

Status StreamingFile::Append(const std::string& text) {
  if (fd_ < 0) return Status::Internal(path_.string() + ": Append on a file that is not open");
  if (const int error = WriteAll(fd_, text.data(), text.size()); error != 0) {
    return WriteError(partial_path(), "write failed", error);
  }
  return Status::Ok();
}

Status StreamingFile::Finish() {
  if (fd_ < 0) return Status::Internal(path_.string() + ": Finish on a file that is not open");
  const int error = SyncAndClose(fd_);
  fd_ = -1;
  if (error != 0) return WriteError(partial_path(), "write failed", error);
  if (::rename(partial_path().c_str(), path_.c_str()) != 0) {
    return WriteError(path_, "cannot replace the file", errno);
  }
  return Status::Ok();
}

}  // namespace lineloc::core
