#pragma once
/// @file io/files.hpp
/// What every reader checks before it opens an input file, and the identity of a file (so that
/// an output is never written onto an input, through symbolic or hard links).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "csg/limits.hpp"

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

/// The bytes of a whole file, for a reader that parses them once, or one that holds the view (a
/// shared_ptr, as text::VectorTable does) as long as it points into them. A plain regular file is
/// memory-mapped (the parse reads the page cache: no copy, and a tenth of the page faults of a
/// buffer, most of a tool's start-up on a virtual machine); a `.gz` file, or one that cannot be
/// mapped, is read as io::read_file() reads it, with the same errors and limits. Keep a view no
/// longer than needed: a file truncated while it is mapped would fault on the lost pages.
class FileView {
 public:
  explicit FileView(const std::string& path, const Limits& limits = {});
  ~FileView();
  FileView(const FileView&) = delete;
  FileView& operator=(const FileView&) = delete;
  std::string_view bytes() const noexcept { return bytes_; }
  /// How many bytes from bytes().data() may be read (at least bytes().size()): a mapping ends at
  /// a page boundary, the rest of its last page reading as zeros. For parsers that read ahead
  /// (simdjson needs 64 bytes) and may then parse in place instead of in a padded copy.
  std::size_t readable() const noexcept { return readable_; }

 private:
  std::string copy_;  // when not mapped
  void* map_ = nullptr;
  std::size_t map_bytes_ = 0;
  std::string_view bytes_;
  std::size_t readable_ = 0;
};

}  // namespace csg::io
