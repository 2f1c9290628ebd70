#pragma once
// Internal to csg_core: reading a regular file's bytes, inflating it when it is gzip-compressed.
// One reader for read_file() and LineReader, so that every .gz input meets the same checks:
// every member of a multi-member stream is read, a corrupt or truncated member and trailing
// bytes that are no gzip member are errors (zlib's gzread ignores such trailing data, and
// drops what follows a corrupt second member), and the inflated size is capped by a ratio to the
// compressed size (a gzip bomb is refused after a few tens of MB).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "csg/error.hpp"
#include "csg/limits.hpp"

namespace csg::io::detail {

/// Sequential reader of a file's content: the bytes as they are, or inflated when `gzip` is
/// set and the file starts with the gzip magic (a file named .gz that is not compressed is read
/// as it is, as zlib's gzopen did). Not copyable; not thread-safe.
class FileBytes {
 public:
  /// Opens `path` (io::require_regular_file() first: a folder, FIFO or device is Error(io)).
  /// Inflated bytes are capped at min(`max_bytes`, max(64 MiB, limits.max_inflate_ratio x the
  /// compressed size)); an empty file named .gz is Error(parse).
  FileBytes(const std::string& path, bool gzip, const Limits& limits, std::uint64_t max_bytes);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;

  /// Reads up to `n` bytes into `out`; 0 at the end. Throws Error(io) for a read error,
  /// Error(parse) for a corrupt, truncated or trailing-garbage gzip stream, Error(limit) when the
  /// inflated size passes the cap.
  std::size_t read(char* out, std::size_t n);
  /// Size of the file on disk.
  std::uint64_t file_size() const noexcept { return size_; }
  /// The cap on the inflated bytes (for messages).
  std::uint64_t cap() const noexcept { return cap_; }
  bool compressed() const noexcept { return z_ != nullptr; }

 private:
  std::size_t read_raw(char* out, std::size_t n);
  bool refill();
  void inflate_into(std::size_t want);
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0, cap_ = 0, produced_ = 0;
  std::size_t ratio_ = 0;
  bool cap_by_ratio_ = false;
  struct Z;
  std::unique_ptr<Z> z_;
  std::string in_;  // the first bytes of a file read as it is
  bool in_eof_ = false;
  bool done_ = false;
  unsigned member_ = 1;
  std::optional<Error> pending_;  // an error met after some bytes of a read; thrown by the next one
};

}  // namespace csg::io::detail
