#include "csg/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "csg/error.hpp"

namespace csg::io {

namespace {
std::string errno_text() { return std::strerror(errno); }

namespace fs = std::filesystem;

// Writes all of `content` to `fd`; false (errno set) on failure.
bool write_all(int fd, std::string_view content) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

// `path` with every symbolic link of its last component followed (a chain of at most 40, like
// the kernel's): the file a write to `path` would reach. A dangling link gives the path it names.
fs::path resolve_links(const std::string& path) {
  fs::path p(path);
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    if (hops >= 40) throw Error(ErrorCode::io, path, "", "too many levels of symbolic links");
    std::error_code ec;
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) throw Error(ErrorCode::io, path, "", "cannot read the symbolic link: " + ec.message());
    p = next.is_absolute() ? next : (p.has_parent_path() ? p.parent_path() : fs::path(".")) / next;
  }
}

// Streams `content` into an existing non-regular file (a device, a FIFO) or stdout: such a target
// cannot be replaced by a rename, and replacing it would turn /dev/null into a regular file.
void write_stream(int fd, bool close_it, const std::string& path, std::string_view content) {
  const bool wrote = write_all(fd, content);
  const std::string why = wrote ? "" : errno_text();
  const bool closed = !close_it || ::close(fd) == 0;
  if (!wrote) throw Error(ErrorCode::io, path, "", "write failed: " + why);
  if (!closed) throw Error(ErrorCode::io, path, "", "close failed: " + errno_text());
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view content) {
  static std::atomic<unsigned> counter{0};
  if (path == "-") {
    // stdout: whatever buffered text the tool printed before goes first.
    if (std::fflush(stdout) != 0) throw Error(ErrorCode::io, "stdout", "", "write failed: " + errno_text());
    write_stream(STDOUT_FILENO, false, "stdout", content);
    return;
  }
  if (path.empty()) throw Error(ErrorCode::io, path, "", "empty output path");
  // A symbolic link is followed, never replaced: the file it names is written (atomically).
  const fs::path target = resolve_links(path);
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw Error(ErrorCode::io, path, "", "is a folder, not a file");
    if (!S_ISREG(st.st_mode)) {
      const int fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
      if (fd < 0) throw Error(ErrorCode::io, path, "", "cannot open for writing: " + errno_text());
      write_stream(fd, true, path, content);
      return;
    }
  }
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // Same folder as the target so that rename() never crosses a file system.
  std::string name = ".";
  name += target.filename().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  name += '.';
  name += std::to_string(counter.fetch_add(1));
  const fs::path tmp = dir / name;
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(ErrorCode::io, path, "", "cannot create a temporary file next to it: " + errno_text());
  if (!write_all(fd, content)) {
    const std::string why = errno_text();
    ::close(fd);
    ::unlink(tmp.c_str());
    throw Error(ErrorCode::io, path, "", "write failed: " + why);
  }
  const bool synced = ::fsync(fd) == 0;
  const std::string sync_error = synced ? "" : errno_text();
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    const std::string why = synced ? errno_text() : sync_error;
    ::unlink(tmp.c_str());
    throw Error(ErrorCode::io, path, "", "flush failed: " + why);
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp.c_str());
    throw Error(ErrorCode::io, path, "", "cannot rename the temporary file into place: " + why);
  }
}

}  // namespace csg::io
