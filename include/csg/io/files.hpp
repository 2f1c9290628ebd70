#pragma once
/// @file io/files.hpp
/// What every reader checks before it opens an input file, and the identity of a file (so that
/// an output is never written onto an input, through symbolic or hard links).

#include <cstdint>
#include <optional>
#include <string>

namespace csg::io {

/// Throws Error(io) naming `path` unless it names an existing regular file (symbolic links are
/// followed): "no such file or folder", "is a folder, not a file", "is not a regular file (a FIFO,
/// device or socket ...)", "too many levels of symbolic links (a link loop?)", or the system's
/// reason. Only stat(2) is called, never open(2): a FIFO given as an input cannot block the run,
/// and /dev/zero or /dev/urandom (which never end) are refused instead of being read.
void require_regular_file(const std::string& path);

/// Throws Error(io) naming `path` unless something exists there (links followed), with the
/// same reasons as require_regular_file().
void require_exists(const std::string& path);

/// A file's identity: its device and inode, symbolic links followed. Two paths with equal ids
/// are the same file, whatever links lead to it.
struct FileId {
  std::uint64_t device = 0;
  std::uint64_t inode = 0;
  bool operator==(const FileId&) const = default;
  auto operator<=>(const FileId&) const = default;
};

/// The id of the file `path` names (links followed), or nullopt when it does not exist or
/// cannot be reached.
std::optional<FileId> file_id(const std::string& path) noexcept;

/// The size of the regular file `path` (require_regular_file() first).
std::uint64_t regular_file_size(const std::string& path);

}  // namespace csg::io
