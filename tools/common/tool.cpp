#include "common/tool.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "common/batch.hpp"

#include "csg/error.hpp"
#include "csg/model/cpu.hpp"
#include "csg/version.hpp"

namespace csg::tools {

namespace {

// What was printed must have arrived: a full disk or a closed pipe behind stdout is an I/O
// failure, not a success (stdio reports it at the flush). Returns the exit code to use.
int check_stdout(const std::string& name, int code) {
  std::cout.flush();
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int err = errno;
  if (!flushed || std::ferror(stdout) || !std::cout.good()) {
    std::cerr << name << ": error: stdout: write failed"
              << (err != 0 ? std::string(": ") + std::strerror(err) : std::string()) << '\n';
    std::clearerr(stdout);
    std::cout.clear();
    if (code == 0 || code == 1) code = static_cast<int>(csg::ErrorCode::io);
  }
  return code;
}

// A tool's start-up allocates and frees tens of MB (the JSON parsers' buffers, the knowledge
// base's tree, the weights): every fresh page is a page fault, about 4 µs on a virtual machine,
// and glibc hands large freed blocks straight back to the kernel. Blocks up to 32 MB therefore
// come from the heap, where the next allocation reuses them, the heap grows in steps of 64 MB of
// address space (pages are only faulted when written), and up to 512 MB of free heap is kept.
// docs/performance.md "Start-up" has the measurement; a tool's peak memory grows by 1–3 MB.
void tune_allocator() noexcept {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
}

}  // namespace

void add_common_options(CLI::App& app, CommonOptions& opts, bool batch) {
  // The kernel variant belongs in the version: it is what a latency figure was measured with.
  app.set_version_flag("--version", std::string(app.get_name()) + " (libcsg) " + csg::version_string() +
                                        ", model kernels: " + csg::model::to_string(csg::model::active_cpu_level()));
  app.add_option("--log-level", opts.log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  if (batch) {
    app.add_option("--threads", opts.threads, "worker threads (0 = all cores)")->capture_default_str();
    app.add_flag("--fail-fast", opts.fail_fast, "stop at the first bad input instead of going on");
  }
}

int run_tool(CLI::App& app, int argc, char** argv, const CommonOptions& opts, const std::function<int()>& body) {
  tune_allocator();
  const std::string name = app.get_name();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return check_stdout(name, app.exit(e) == 0 ? 0 : static_cast<int>(csg::ErrorCode::usage));
  }
  try {
    auto logger = spdlog::stderr_color_st(name);
    spdlog::set_default_logger(logger);
    spdlog::set_level(spdlog::level::from_str(opts.log_level));
    spdlog::set_pattern("%^%l%$: %v");
  } catch (const std::exception&) {
    // A second logger of the same name (in tests that call run_tool twice) is harmless.
  }
  int code = 0;
  try {
    code = body();
  } catch (const csg::Error& e) {
    std::cerr << name << ": error: " << printable(e.what()) << '\n';
    code = static_cast<int>(e.code());
  } catch (const std::bad_alloc&) {
    std::cerr << name << ": error: out of memory (the input needs more memory than is available)\n";
    code = static_cast<int>(csg::ErrorCode::limit);
  } catch (const std::exception& e) {
    std::cerr << name << ": internal error: " << printable(e.what()) << '\n';
    code = 70;
  }
  return check_stdout(name, code);
}

}  // namespace csg::tools
