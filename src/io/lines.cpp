#include "csg/io/lines.hpp"

#include <zlib.h>

#include "csg/error.hpp"

namespace csg::io {

LineReader::LineReader(const std::string& path, std::size_t max_line_bytes) : path_(path), max_line_(max_line_bytes) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw Error(ErrorCode::io, path, "", "cannot open file for reading (does it exist?)");
  gzbuffer(f, 1 << 16);
  gz_ = f;
}

LineReader::~LineReader() {
  if (gz_) gzclose(static_cast<gzFile>(gz_));
}

void LineReader::fill() {
  auto* f = static_cast<gzFile>(gz_);
  if (pos_ > 0) {
    buf_.erase(0, pos_);
    pos_ = 0;
  }
  char chunk[1 << 16];
  const int n = gzread(f, chunk, sizeof chunk);
  if (n < 0) {
    int err = 0;
    const std::string msg = gzerror(f, &err);
    throw Error(err == Z_ERRNO ? ErrorCode::io : ErrorCode::parse, path_, "",
        (err == Z_ERRNO ? "read failed: " : "corrupt gzip stream: ") + msg);
  }
  if (n == 0) {
    // gzread gives 0 both at a clean end and at a truncated stream; gzerror tells them apart.
    int err = 0;
    const char* msg = gzerror(f, &err);
    if (err != Z_OK && err != Z_STREAM_END)
      throw Error(
          ErrorCode::parse, path_, "", std::string("truncated gzip stream") + (msg ? std::string(": ") + msg : ""));
    eof_ = true;
    return;
  }
  buf_.append(chunk, static_cast<std::size_t>(n));
}

bool LineReader::next(std::string& line) {
  for (;;) {
    const std::size_t nl = buf_.find('\n', pos_);
    if (nl != std::string::npos) {
      if (nl - pos_ > max_line_) break;
      line.assign(buf_, pos_, nl - pos_);
      pos_ = nl + 1;
      ++line_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return true;
    }
    if (buf_.size() - pos_ > max_line_) break;
    if (eof_) {
      if (pos_ >= buf_.size()) return false;
      line.assign(buf_, pos_, std::string::npos);  // a last line without "\n"
      pos_ = buf_.size();
      ++line_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return true;
    }
    fill();
  }
  throw Error(ErrorCode::limit, path_ + ":" + std::to_string(line_ + 1), "",
      "line longer than the limit of " + std::to_string(max_line_) + " bytes");
}

bool is_json_lines_path(const std::string& path) { return path.ends_with(".jsonl") || path.ends_with(".jsonl.gz"); }

}  // namespace csg::io
