#include "inflate.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <new>
#include <vector>

#include "csg/error.hpp"
#include "csg/io/files.hpp"

namespace csg::io::detail {

namespace {
constexpr std::size_t kInBuffer = std::size_t{1} << 16;
constexpr std::uint64_t kInflateFloor = std::uint64_t{64} << 20;
}  // namespace

struct FileBytes::Z {
  z_stream s{};
  bool init = false;
  std::vector<unsigned char> buf = std::vector<unsigned char>(kInBuffer);
  std::uint64_t read_total = 0;  // compressed bytes read from the file so far
  ~Z() {
    if (init) inflateEnd(&s);
  }
  // Offset in the file of the next compressed byte inflate() would take.
  std::uint64_t position() const noexcept { return read_total - s.avail_in; }
};

FileBytes::FileBytes(const std::string& path, bool gzip, const Limits& limits, std::uint64_t max_bytes) : path_(path) {
  require_regular_file(path);
  // O_NONBLOCK: should the path have become a FIFO since the check, open() must not wait for a writer.
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd_ < 0) throw Error(ErrorCode::io, path, "", std::string("cannot open for reading: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw Error(ErrorCode::io, path, "", "is not a regular file");
  }
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags >= 0) (void)::fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK);
  size_ = static_cast<std::uint64_t>(st.st_size);
  ratio_ = limits.max_inflate_ratio;
  if (!gzip) return;
  if (size_ == 0) {
    ::close(fd_);
    fd_ = -1;
    throw Error(ErrorCode::parse, path, "", "the file is empty (0 bytes): not a gzip stream");
  }
  auto z = std::make_unique<Z>();
  // The first bytes decide: a file named .gz without the gzip magic is read as it is.
  std::size_t have = 0;
  while (have < 2) {
    const ssize_t n = ::read(fd_, z->buf.data() + have, kInBuffer - have);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd_);
      fd_ = -1;
      throw Error(ErrorCode::io, path, "", std::string("read failed: ") + std::strerror(err));
    }
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
  }
  z->read_total = have;
  if (have < 2 || z->buf[0] != 0x1f || z->buf[1] != 0x8b) {
    in_.assign(reinterpret_cast<const char*>(z->buf.data()), have);  // plain text after all
    return;
  }
  // max(64 MiB, ratio x compressed size), at most max_bytes: real JSON inflates 5-20x.
  std::uint64_t by_ratio = std::numeric_limits<std::uint64_t>::max();
  if (ratio_ > 0) {
    const long double r = static_cast<long double>(size_) * static_cast<long double>(ratio_);
    by_ratio = r >= static_cast<long double>(std::numeric_limits<std::uint64_t>::max())
                   ? std::numeric_limits<std::uint64_t>::max()
                   : std::max(kInflateFloor, static_cast<std::uint64_t>(r));
  }
  cap_ = std::min(max_bytes, by_ratio);
  cap_by_ratio_ = by_ratio < max_bytes;
  if (inflateInit2(&z->s, 15 + 16) != Z_OK) throw std::bad_alloc();
  z->init = true;
  z->s.next_in = z->buf.data();
  z->s.avail_in = static_cast<uInt>(have);
  z_ = std::move(z);
}

FileBytes::~FileBytes() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t FileBytes::read_raw(char* out, std::size_t n) {
  for (;;) {
    const ssize_t r = ::read(fd_, out, n);
    if (r >= 0) return static_cast<std::size_t>(r);
    if (errno == EINTR) continue;
    throw Error(ErrorCode::io, path_, "", std::string("read failed: ") + std::strerror(errno));
  }
}

// Moves the unread compressed bytes to the front of the buffer and reads more after them;
// false at the end of the file.
bool FileBytes::refill() {
  Z& z = *z_;
  if (in_eof_) return false;
  const std::size_t left = z.s.avail_in;
  if (left > 0 && z.s.next_in != z.buf.data()) std::memmove(z.buf.data(), z.s.next_in, left);
  const std::size_t got = read_raw(reinterpret_cast<char*>(z.buf.data()) + left, kInBuffer - left);
  z.read_total += got;
  z.s.next_in = z.buf.data();
  z.s.avail_in = static_cast<uInt>(left + got);
  if (got == 0) in_eof_ = true;
  return got > 0;
}

std::size_t FileBytes::read(char* out, std::size_t n) {
  if (n == 0 || done_) return 0;
  if (!z_) {
    if (!in_.empty()) {
      const std::size_t k = std::min(n, in_.size());
      std::memcpy(out, in_.data(), k);
      in_.erase(0, k);
      return k;
    }
    return read_raw(out, n);
  }
  if (pending_) {
    const Error e = *pending_;
    pending_.reset();
    done_ = true;
    throw e;
  }
  Z& z = *z_;
  const std::size_t want = std::min<std::size_t>(n, std::numeric_limits<uInt>::max());
  z.s.next_out = reinterpret_cast<Bytef*>(out);
  z.s.avail_out = static_cast<uInt>(want);
  try {
    inflate_into(want);
  } catch (const Error& e) {
    // What was inflated before the error is handed out first (the lines before a damaged
    // member are read); the error comes with the next read.
    if (z.s.avail_out == want) throw;
    pending_ = e;
  }
  const std::size_t got = want - z.s.avail_out;
  produced_ += got;
  if (produced_ > cap_)
    throw Error(ErrorCode::limit, path_, "",
        cap_by_ratio_ ? "inflates to more than " + std::to_string(cap_) + " bytes, " + std::to_string(ratio_) +
                            " times its compressed size of " + std::to_string(size_) + " bytes (a gzip bomb?)"
                      : "inflated size exceeds the limit of " + std::to_string(cap_) + " bytes");
  return got;
}

void FileBytes::inflate_into(std::size_t want) {
  Z& z = *z_;
  while (z.s.avail_out == want) {
    if (z.s.avail_in == 0) refill();
    const int rc = inflate(&z.s, Z_NO_FLUSH);
    if (rc == Z_STREAM_END) {
      // The end of one member: another member, zero padding to the end, or an error.
      while (z.s.avail_in < 2 && refill()) {
      }
      if (z.s.avail_in == 0) {
        done_ = true;
        break;
      }
      if (z.s.avail_in >= 2 && z.s.next_in[0] == 0x1f && z.s.next_in[1] == 0x8b) {
        if (inflateReset(&z.s) != Z_OK) throw std::bad_alloc();
        ++member_;
        continue;
      }
      const std::uint64_t at = z.position();
      for (;;) {
        for (uInt k = 0; k < z.s.avail_in; ++k)
          if (z.s.next_in[k] != 0)
            throw Error(ErrorCode::parse, path_, "",
                "trailing data after gzip member " + std::to_string(member_) + " at byte " + std::to_string(at) +
                    " is not a gzip member (a damaged or truncated concatenation?)");
        z.s.avail_in = 0;
        if (!refill()) break;
      }
      done_ = true;  // zero padding to the end of the file: ignored, as gzip(1) does
      break;
    }
    if (rc == Z_OK) continue;
    if (rc == Z_BUF_ERROR && z.s.avail_in == 0 && in_eof_)
      throw Error(ErrorCode::parse, path_, "",
          "truncated gzip stream: member " + std::to_string(member_) + " ends at byte " + std::to_string(size_) +
              " before its end");
    if (rc == Z_BUF_ERROR) continue;
    if (rc == Z_MEM_ERROR) throw std::bad_alloc();
    throw Error(ErrorCode::parse, path_, "",
        "corrupt gzip stream (member " + std::to_string(member_) + ", near byte " + std::to_string(z.position()) +
            "): " + (z.s.msg ? z.s.msg : "invalid data"));
  }
}

}  // namespace csg::io::detail
