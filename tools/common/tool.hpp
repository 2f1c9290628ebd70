#pragma once
// What every csg-* tool shares: common options, logging set-up, and the single place where
// exceptions become exit codes (README.md, "Exit codes").

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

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

}  // namespace csg::tools
