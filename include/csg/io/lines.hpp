#pragma once
/// @file io/lines.hpp
/// Reading a text file line by line, inflating `.gz` files on the fly, so that a JSON Lines
/// dataset (ProcTHOR-10K's `train.jsonl.gz`: one house per line) is never held in memory whole.

#include <memory>
#include <string>

#include "csg/limits.hpp"

namespace csg::io {

/// Sequential reader of the lines of one file (plain, or gzip-compressed when the name ends in
/// `.gz`). At most one line and a 64 KiB buffer are held. Not copyable; not thread-safe.
class LineReader {
 public:
  /// Opens `path`; Error(io) if it cannot be opened. A line longer than `max_line_bytes` is
  /// Error(limit) naming `path:<line>`.
  explicit LineReader(const std::string& path, std::size_t max_line_bytes = Limits{}.max_file_bytes);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// Reads the next line into `line`, without its "\n" or "\r\n"; returns false at the end of the
  /// file. Throws Error(io) for a read error and Error(parse) for a corrupt or truncated gzip stream.
  bool next(std::string& line);
  /// 1-based number of the line `next` returned last (0 before the first).
  std::size_t line_number() const noexcept { return line_; }
  const std::string& path() const noexcept { return path_; }

 private:
  void fill();
  std::string path_;
  std::size_t max_line_;
  void* gz_ = nullptr;  // gzFile; zlib reads plain files through the same interface
  std::string buf_;
  std::size_t pos_ = 0;
  bool eof_ = false;
  std::size_t line_ = 0;
};

/// True for names of JSON Lines files libcsg reads as scene lists: `*.jsonl` and `*.jsonl.gz`.
bool is_json_lines_path(const std::string& path);

}  // namespace csg::io
