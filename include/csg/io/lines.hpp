#pragma once
/// @file io/lines.hpp
/// Reading a text file line by line, inflating `.gz` files on the fly, so that a JSON Lines
/// dataset (ProcTHOR-10K's `train.jsonl.gz`: one house per line) is never held in memory whole.

#include <memory>
#include <string>

#include "csg/limits.hpp"

namespace csg::io {

namespace detail {
class FileBytes;
}

/// Sequential reader of the lines of one file (plain, or gzip-compressed when the name ends in
/// `.gz`). At most one line and a 64 KiB buffer are held; each byte is scanned once, so a line
/// of n bytes costs O(n) time and about 2n bytes at most. Not copyable; not thread-safe.
///
/// A `.gz` file is read member by member (a multi-member stream, as `cat a.gz b.gz` makes, is
/// one text); a corrupt or truncated member, or trailing bytes that are no gzip member (zero
/// padding excepted), are Error(parse) when the reader reaches them, and the inflated text may
/// be at most max(64 MiB, `limits.max_inflate_ratio` x the compressed size), else Error(limit).
class LineReader {
 public:
  /// Opens `path`: Error(io) unless it is a regular file that can be opened (a folder, FIFO or
  /// device is refused without being opened). A line longer than `limits.max_file_bytes` is
  /// Error(limit) naming `path:<line>`.
  explicit LineReader(const std::string& path, const Limits& limits = {});
  /// The same with a line limit of `max_line_bytes` and the default inflation ratio.
  LineReader(const std::string& path, std::size_t max_line_bytes);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// Reads the next line into `line`, without its "\n" or "\r\n"; returns false at the end of the
  /// file. Throws Error(io) for a read error, Error(parse) for a corrupt, truncated or
  /// trailing-garbage gzip stream and Error(limit) as above.
  bool next(std::string& line);
  /// 1-based number of the line `next` returned last (0 before the first).
  std::size_t line_number() const noexcept { return line_; }
  const std::string& path() const noexcept { return path_; }

 private:
  void fill();
  std::string path_;
  std::size_t max_line_;
  std::unique_ptr<detail::FileBytes> in_;
  std::string buf_;
  std::size_t pos_ = 0;   // start of the next line in buf_
  std::size_t scan_ = 0;  // buf_ holds no '\n' in [pos_, scan_): each byte is searched once
  bool eof_ = false;
  std::size_t line_ = 0;
};

/// True for names of JSON Lines files libcsg reads as scene lists: `*.jsonl` and `*.jsonl.gz`.
bool is_json_lines_path(const std::string& path);

}  // namespace csg::io
