#include "csg/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>

#include "csg/error.hpp"

namespace csg::io {

namespace {
std::string errno_text() { return std::strerror(errno); }

namespace fs = std::filesystem;

// Writes all of `content` to `fd`; false (errno set) on failure.
bool write_all(int fd, std::string_view content) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

// `path` with every symbolic link of its last component followed (a chain of at most 40, like
// the kernel's): the file a write to `path` would reach. A dangling link gives the path it names.
fs::path resolve_links(const std::string& path) {
  fs::path p(path);
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    if (hops >= 40) throw Error(ErrorCode::io, path, "", "too many levels of symbolic links");
    std::error_code ec;
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) throw Error(ErrorCode::io, path, "", "cannot read the symbolic link: " + ec.message());
    p = next.is_absolute() ? next : (p.has_parent_path() ? p.parent_path() : fs::path(".")) / next;
  }
}

// Streams `content` into an existing non-regular file (a device, a FIFO) or stdout: such a target
// cannot be replaced by a rename, and replacing it would turn /dev/null into a regular file.
void write_stream(int fd, bool close_it, const std::string& path, std::string_view content) {
  const bool wrote = write_all(fd, content);
  const std::string why = wrote ? "" : errno_text();
  const bool closed = !close_it || ::close(fd) == 0;
  if (!wrote) throw Error(ErrorCode::io, path, "", "write failed: " + why);
  if (!closed) throw Error(ErrorCode::io, path, "", "close failed: " + errno_text());
}

// Removes the temporary files that runs killed mid-write (SIGKILL, a power cut) left in `dir`:
// ".<name>.tmp.<pid>.<n>" owned by this user, whose process no longer exists, untouched for a
// minute (a run in another PID namespace may be writing one). Once per folder per process, so a
// batch writing 10^5 files into one folder lists it once.
void clean_stale_temporaries(const fs::path& dir) {
  static std::mutex mutex;
  static std::set<std::string> cleaned;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (!cleaned.insert(dir.string()).second) return;
  }
  const auto now = std::chrono::system_clock::now();
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() < 8 || name[0] != '.') continue;
    // .<target>.tmp.<pid>.<counter>
    const auto last = name.rfind('.');
    if (last == std::string::npos || last + 1 == name.size()) continue;
    const auto mid = name.rfind('.', last - 1);
    if (mid == std::string::npos || mid < 5 || name.compare(mid - 4, 4, ".tmp") != 0) continue;
    const std::string_view pid_text = std::string_view(name).substr(mid + 1, last - mid - 1);
    const std::string_view n_text = std::string_view(name).substr(last + 1);
    long pid = 0;
    unsigned long n = 0;
    if (std::from_chars(pid_text.data(), pid_text.data() + pid_text.size(), pid).ptr != pid_text.end() ||
        std::from_chars(n_text.data(), n_text.data() + n_text.size(), n).ptr != n_text.end() || pid <= 0 ||
        pid == ::getpid())
      continue;
    struct stat st {};
    if (::lstat(e.path().c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != ::getuid()) continue;
    if (now - std::chrono::system_clock::from_time_t(st.st_mtime) < std::chrono::minutes(1)) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    ::unlink(e.path().c_str());
  }
}

}  // namespace

namespace {
constexpr std::size_t kStreamBuffer = std::size_t(1) << 20;
std::atomic<unsigned> temp_counter{0};
}  // namespace

AtomicStream::AtomicStream(std::string path) : path_(std::move(path)) {
  if (path_ == "-") {
    // stdout: whatever buffered text the tool printed before goes first.
    if (std::fflush(stdout) != 0) throw Error(ErrorCode::io, "stdout", "", "write failed: " + errno_text());
    fd_ = STDOUT_FILENO;
    through_ = true;
    return;
  }
  if (path_.empty()) throw Error(ErrorCode::io, path_, "", "empty output path");
  // A symbolic link is followed, never replaced: the file it names is written (atomically).
  const fs::path target = resolve_links(path_);
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw Error(ErrorCode::io, path_, "", "is a folder, not a file");
    if (!S_ISREG(st.st_mode)) {
      fd_ = ::open(target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
      if (fd_ < 0) throw Error(ErrorCode::io, path_, "", "cannot open for writing: " + errno_text());
      through_ = true;
      own_fd_ = true;
      return;
    }
  }
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  clean_stale_temporaries(dir);
  // Same folder as the target so that rename() never crosses a file system.
  std::string name = ".";
  name += target.filename().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  name += '.';
  name += std::to_string(temp_counter.fetch_add(1));
  target_ = target.string();
  temp_ = (dir / name).string();
  fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(ErrorCode::io, path_, "", "cannot create a temporary file next to it: " + errno_text());
  own_fd_ = true;
}

AtomicStream::~AtomicStream() {
  if (own_fd_ && fd_ >= 0) ::close(fd_);
  if (!committed_ && !temp_.empty()) ::unlink(temp_.c_str());
}

void AtomicStream::write_out(std::string_view s) {
  if (!write_all(fd_, s)) {
    const std::string why = errno_text();
    throw Error(ErrorCode::io, path_, "", "write failed: " + why);
  }
  written_ += s.size();
}

void AtomicStream::append(std::string_view s) {
  if (committed_) throw Error(ErrorCode::io, path_, "", "appended to after commit()");
  if (buf_.size() + s.size() <= kStreamBuffer) {
    buf_.append(s);
    return;
  }
  write_out(buf_);
  buf_.clear();
  if (s.size() >= kStreamBuffer)
    write_out(s);
  else
    buf_.assign(s);
}

void AtomicStream::truncate(std::uint64_t size) {
  if (size >= written_) {
    if (size - written_ < buf_.size()) buf_.resize(static_cast<std::size_t>(size - written_));
    return;
  }
  if (through_) throw Error(ErrorCode::io, path_, "", "cannot take back output already written to a stream or device");
  buf_.clear();
  if (::ftruncate(fd_, static_cast<off_t>(size)) != 0 || ::lseek(fd_, static_cast<off_t>(size), SEEK_SET) < 0)
    throw Error(ErrorCode::io, path_, "", "cannot truncate the temporary file: " + errno_text());
  written_ = size;
}

void AtomicStream::commit() {
  if (committed_) return;
  write_out(buf_);
  buf_.clear();
  if (through_) {
    committed_ = true;
    if (own_fd_) {
      own_fd_ = false;
      if (::close(fd_) != 0) throw Error(ErrorCode::io, path_, "", "close failed: " + errno_text());
    }
    return;
  }
  const bool synced = ::fsync(fd_) == 0;
  const std::string sync_error = synced ? "" : errno_text();
  own_fd_ = false;
  const bool closed = ::close(fd_) == 0;
  if (!synced || !closed) {
    const std::string why = synced ? errno_text() : sync_error;
    throw Error(ErrorCode::io, path_, "", "flush failed: " + why);  // the destructor removes the temporary
  }
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    const std::string why = errno_text();
    throw Error(ErrorCode::io, path_, "", "cannot rename the temporary file into place: " + why);
  }
  committed_ = true;
}

void write_file_atomic(const std::string& path, std::string_view content) {
  AtomicStream out(path);
  out.append(content);
  out.commit();
}

}  // namespace csg::io
