#pragma once
// What every csg-* tool shares: common options, logging set-up, and the single place where
// exceptions become exit codes (docs/tools.md, "Exit codes").

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace csg::tools {

/// Options every tool has.
struct CommonOptions {
  std::string log_level = "warn";  ///< trace, debug, info, warn, error, off
  unsigned threads = 1;            ///< worker threads where a tool runs batches
  bool fail_fast = false;          ///< stop at the first bad input in a batch
};

/// Adds --version, --log-level to `app` (and --threads / --fail-fast when `batch`).
void add_common_options(CLI::App& app, CommonOptions& opts, bool batch = false);

/// Parses the command line, sets up logging and runs `body`, mapping every failure to its
/// exit code: csg::Error -> its ErrorCode, CLI errors -> 2, anything else -> 70. Messages go to
/// stderr as "<tool>: error: <file>: <field>: <problem>".
int run_tool(CLI::App& app, int argc, char** argv, const CommonOptions& opts, const std::function<int()>& body);

/// Moves `value` to storage that lives until the process exits and is never destroyed. What a
/// tool loads once and uses to its end (model, knowledge base, word vectors) is some 10^5
/// allocations whose one-by-one release took several milliseconds of every run; at exit the OS
/// reclaims the pages at once. The object stays reachable from a static, so leak checkers do not
/// report it.
template <class T>
T& keep_until_exit(T value) {
  static auto* kept = new std::vector<const void*>();  // never freed, on purpose
  T* p = new T(std::move(value));
  kept->push_back(p);
  return *p;
}

}  // namespace csg::tools
