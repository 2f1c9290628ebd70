#include "csg/io/lines.hpp"

#include <cstring>
#include <limits>

#include "csg/error.hpp"
#include "inflate.hpp"

namespace csg::io {

namespace {
constexpr std::size_t kChunk = std::size_t{1} << 16;
// A line at least this long is moved out of the buffer instead of copied.
constexpr std::size_t kMoveLine = std::size_t{1} << 20;

void strip_cr(std::string& line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
}
}  // namespace

LineReader::LineReader(const std::string& path, const Limits& limits)
    : path_(path),
      max_line_(limits.max_file_bytes),
      in_(std::make_unique<detail::FileBytes>(
          path, path.ends_with(".gz"), limits, std::numeric_limits<std::uint64_t>::max())) {}

LineReader::LineReader(const std::string& path, std::size_t max_line_bytes)
    : LineReader(path, [&] {
        Limits l;
        l.max_file_bytes = max_line_bytes;
        return l;
      }()) {}

LineReader::~LineReader() = default;

void LineReader::fill() {
  if (pos_ > 0) {
    buf_.erase(0, pos_);
    scan_ -= pos_;
    pos_ = 0;
  }
  const std::size_t old = buf_.size();
  buf_.resize(old + kChunk);
  const std::size_t n = in_->read(buf_.data() + old, kChunk);
  buf_.resize(old + n);
  if (n == 0) eof_ = true;
}

bool LineReader::next(std::string& line) {
  for (;;) {
    const void* hit = scan_ < buf_.size() ? std::memchr(buf_.data() + scan_, '\n', buf_.size() - scan_) : nullptr;
    if (hit) {
      const std::size_t nl = static_cast<std::size_t>(static_cast<const char*>(hit) - buf_.data());
      if (nl - pos_ > max_line_) break;
      ++line_;
      if (pos_ == 0 && nl >= kMoveLine) {
        // A long line: hand the buffer over rather than copy it.
        std::string rest = buf_.substr(nl + 1);
        buf_.resize(nl);
        line.swap(buf_);
        buf_ = std::move(rest);
        pos_ = scan_ = 0;
      } else {
        line.assign(buf_, pos_, nl - pos_);
        pos_ = scan_ = nl + 1;
      }
      strip_cr(line);
      return true;
    }
    scan_ = buf_.size();
    if (buf_.size() - pos_ > max_line_) break;
    if (eof_) {
      if (pos_ >= buf_.size()) return false;
      ++line_;
      line.assign(buf_, pos_, std::string::npos);  // a last line without "\n"
      pos_ = scan_ = buf_.size();
      strip_cr(line);
      return true;
    }
    fill();
  }
  throw Error(ErrorCode::limit, path_ + ":" + std::to_string(line_ + 1), "",
      "line longer than the limit of " + std::to_string(max_line_) + " bytes");
}

bool is_json_lines_path(const std::string& path) { return path.ends_with(".jsonl") || path.ends_with(".jsonl.gz"); }

}  // namespace csg::io
