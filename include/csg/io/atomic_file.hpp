#pragma once
/// @file io/atomic_file.hpp
/// Writing outputs so that an interrupted run leaves either the old file or the complete new one.

#include <cstdint>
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

/// write_file_atomic for an output too large to build in memory: appended text streams (through a
/// 1 MiB buffer) into the temporary file, and commit() flushes it to disk and renames it over
/// `path`. Destroyed without commit() (an exception unwound past it), the temporary file is removed
/// and `path` is untouched. Stdout (`-`), devices and FIFOs are written through, as
/// write_file_atomic writes them; nothing written to them can be taken back. Errors are
/// csg::Error(io) naming `path`. Not thread-safe.
class AtomicStream {
 public:
  explicit AtomicStream(std::string path);
  ~AtomicStream();
  AtomicStream(const AtomicStream&) = delete;
  AtomicStream& operator=(const AtomicStream&) = delete;

  void append(std::string_view s);
  /// Bytes appended so far (after truncate(), the size it kept).
  std::uint64_t size() const noexcept { return written_ + buf_.size(); }
  /// Takes back everything appended after the first `size` bytes (an item that failed after
  /// writing part of its output). Error(io) for a stream or device once the bytes went out.
  void truncate(std::uint64_t size);
  void commit();
  bool committed() const noexcept { return committed_; }
  const std::string& path() const noexcept { return path_; }

 private:
  void write_out(std::string_view s);
  std::string path_, target_, temp_;
  std::string buf_;
  std::uint64_t written_ = 0;
  int fd_ = -1;
  bool own_fd_ = false, through_ = false, committed_ = false;
};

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
