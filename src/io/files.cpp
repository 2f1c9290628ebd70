#include "csg/io/files.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "csg/error.hpp"

namespace csg::io {

namespace {

[[noreturn]] void fail_stat(const std::string& path, int err) {
  if (err == ENOENT || err == ENOTDIR) throw Error(ErrorCode::io, path, "", "no such file or folder");
  if (err == ELOOP) throw Error(ErrorCode::io, path, "", "too many levels of symbolic links (a link loop?)");
  if (err == EACCES) throw Error(ErrorCode::io, path, "", "permission denied");
  throw Error(ErrorCode::io, path, "", std::string("cannot read: ") + std::strerror(err));
}

struct stat stat_of(const std::string& path) {
  if (path.empty()) throw Error(ErrorCode::io, path, "", "empty file name");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail_stat(path, errno);
  return st;
}

void check_regular(const std::string& path, const struct stat& st) {
  if (S_ISDIR(st.st_mode)) throw Error(ErrorCode::io, path, "", "is a folder, not a file");
  if (!S_ISREG(st.st_mode)) {
    const char* what = S_ISFIFO(st.st_mode)   ? "a FIFO (named pipe)"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    throw Error(ErrorCode::io, path, "",
        std::string("is ") + what +
            ", not a regular file; inputs are read from regular files only (a FIFO could block the run, a device "
            "never end)");
  }
}

}  // namespace

void require_regular_file(const std::string& path) { check_regular(path, stat_of(path)); }

void require_exists(const std::string& path) { (void)stat_of(path); }

std::uint64_t regular_file_size(const std::string& path) {
  const struct stat st = stat_of(path);
  check_regular(path, st);
  return static_cast<std::uint64_t>(st.st_size);
}

std::optional<FileId> file_id(const std::string& path) noexcept {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return std::nullopt;
  return FileId{static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)};
}

}  // namespace csg::io
