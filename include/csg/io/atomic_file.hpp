#pragma once
/// @file io/atomic_file.hpp
/// Writing outputs so that an interrupted run leaves either the old file or the complete new one.

#include <string>
#include <string_view>

namespace csg::io {

/// Writes `content` to a temporary file in the same folder as `path`, flushes it to disk, then
/// renames it over `path` (atomic on POSIX file systems). On any failure the temporary file is
/// removed, `path` is untouched, and csg::Error(io) names `path`.
///
/// What is never replaced: `-` is stdout; an existing device, FIFO or socket (/dev/null,
/// /dev/full, a named pipe) is opened and written directly, since renaming over it would turn it
/// into a regular file; a symbolic link is followed and the file it names (even through a
/// chain of links, or not existing yet) is written atomically, the link itself stays. A folder is
/// Error(io).
///
/// The first write into a folder removes the temporary files of runs killed mid-write
/// (".<name>.tmp.<pid>.<n>" of this user whose process is gone, untouched for a minute).
void write_file_atomic(const std::string& path, std::string_view content);

/// Builds an output in memory piece by piece and commits it atomically; if the object is
/// destroyed without commit() (an exception unwound past it), nothing is written.
class AtomicWriter {
 public:
  explicit AtomicWriter(std::string path) : path_(std::move(path)) {}
  void append(std::string_view s) { buf_.append(s); }
  void commit() {
    write_file_atomic(path_, buf_);
    committed_ = true;
  }
  bool committed() const noexcept { return committed_; }
  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  std::string buf_;
  bool committed_ = false;
};

}  // namespace csg::io
