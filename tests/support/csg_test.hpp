#pragma once
// Shared helpers for libcsg's tests: where data lives, skipping when ../shared is absent,
// running the command-line tools, and scratch folders.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "csg/error.hpp"

namespace csg::test {

namespace fs = std::filesystem;

/// The public data folder: $CSG_DATA_DIR if set, else the CMake default (../shared/data).
fs::path data_dir();
/// The project's source tree (for data/ and tests/data/).
fs::path source_dir();
/// Path of a built tool, e.g. tool("csg-build").
fs::path tool(const std::string& name);

/// Result of running a command.
struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
/// Runs `cmd` through /bin/sh, capturing stdout and stderr.
RunResult run(const std::string& cmd);

/// A fresh empty folder, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

/// Writes `text` to `path`.
void write_text(const fs::path& path, const std::string& text);
std::string read_text(const fs::path& path);

/// Shell-quotes one argument.
std::string quote(const std::string& s);

/// Runs `f` and returns the csg::Error it throws; records a test failure if it throws none.
template <class F>
csg::Error catch_error(F&& f) {
  try {
    f();
  } catch (const csg::Error& e) {
    return e;
  }
  ADD_FAILURE() << "no csg::Error thrown";
  return csg::Error(csg::ErrorCode::usage, "", "", "none");
}

}  // namespace csg::test

/// Skips the current test, with a message naming the missing folder, unless
/// data_dir()/SUB exists. Use at the top of tests that need the public data.
#define CSG_REQUIRE_DATA(SUB)                                                                   \
  do {                                                                                          \
    if (!std::filesystem::exists(::csg::test::data_dir() / (SUB)))                              \
      GTEST_SKIP() << "public data not found at " << (::csg::test::data_dir() / (SUB)).string() \
                   << "; run scripts/fetch-data.sh or set CSG_DATA_DIR";                        \
  } while (0)
