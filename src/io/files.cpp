#include "csg/io/files.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "csg/error.hpp"
#include "csg/io/json.hpp"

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

FileView::FileView(const std::string& path, const Limits& limits) {
  const bool gz = path.size() >= 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
  if (!gz) {
    require_regular_file(path);  // a FIFO or device by name, never opened
    if (const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC); fd >= 0) {
      struct stat st {};
      if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
        const auto size = static_cast<std::uint64_t>(st.st_size);
        if (size > limits.max_file_bytes) {
          ::close(fd);
          throw Error(ErrorCode::limit, path, "",
              "file size " + std::to_string(size) + " exceeds the limit of " + std::to_string(limits.max_file_bytes) +
                  " bytes");
        }
        void* map = ::mmap(nullptr, static_cast<std::size_t>(size), PROT_READ, MAP_PRIVATE, fd, 0);
        ::close(fd);
        if (map != MAP_FAILED) {
          map_ = map;
          map_bytes_ = static_cast<std::size_t>(size);
          bytes_ = std::string_view(static_cast<const char*>(map), map_bytes_);
          const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
          readable_ = page > 0 ? (map_bytes_ + page - 1) / page * page : map_bytes_;
          return;
        }
      } else {
        ::close(fd);
      }
    }
  }
  // An empty file, a .gz, or a mapping refused: read it (read_file() names any error).
  copy_ = read_file(path, limits);
  bytes_ = copy_;
  readable_ = copy_.size();
}

FileView::~FileView() {
  if (map_) ::munmap(map_, map_bytes_);
}

std::optional<FileId> file_id(const std::string& path) noexcept {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return std::nullopt;
  return FileId{static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)};
}

}  // namespace csg::io
