#pragma once
// Shared by the libFuzzer harnesses: a csg::Error is the expected way for a parser to refuse an
// input; anything else (another exception, a sanitizer report, a trap) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

#include "csg/error.hpp"

namespace csg::fuzz {

inline std::string_view bytes(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Stops the run with a message: libFuzzer records the input as a crash.
[[noreturn]] inline void finding(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "FINDING: %s %s\n", what, detail.c_str());
  std::abort();
}

/// Runs `f`; csg::Error is a rejection and must say where (file) and what (problem).
template <class F>
int guarded(F&& f) {
  try {
    f();
  } catch (const csg::Error& e) {
    // The contract of every loader: the message names the file and the problem.
    if (e.file().empty() || e.problem().empty()) finding("csg::Error without file or problem:", e.what());
  }
  return 0;
}

/// A scratch folder private to this process, for parsers that only take a path.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path base =
        std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    auto p = base / ("csg-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return p;
  }();
  return dir;
}

inline void write_file(const std::filesystem::path& path, std::string_view data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  if (!out) finding("cannot write scratch file", path.string());
}

inline std::string read_source_file(const std::string& relative) {
  std::ifstream in(std::string(CSG_FUZZ_SOURCE_DIR) + "/" + relative, std::ios::binary);
  if (!in) finding("missing fixture", relative);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace csg::fuzz
