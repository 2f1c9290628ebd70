#pragma once
// Batch processing shared by the tools: every input is tried, a bad one is reported and counted,
// and the run's exit code says what happened (README.md, "Exit codes").

#include <functional>
#include <string>
#include <vector>

#include "csg/error.hpp"

namespace csg::tools {

/// A part of an input that failed while the rest of it went on (a bad line of a JSON Lines file).
struct PartFailure {
  int code = 0;         ///< csg::ErrorCode value
  std::string message;  ///< the error message
};

/// Outcome of one input.
struct ItemResult {
  bool ok = false;
  int code = 0;         ///< exit code of the failure (csg::ErrorCode value) when !ok
  std::string message;  ///< the error message when !ok
  std::string output;   ///< what the item wants printed on stdout, in input order
  std::size_t parts = 0;  ///< inputs inside this one (lines of a JSON Lines file) counted by record_part; 0 = none
  std::vector<PartFailure> part_failures;  ///< those of them that failed; the item's output is kept
};

/// Runs `work(i)` for i in [0, n) on `threads` workers (0 = all cores). Each call's csg::Error
/// (or other exception) is caught into its ItemResult; with `fail_fast` the remaining items are
/// skipped after the first failure. Results come back in input order.
std::vector<ItemResult> run_items(std::size_t n, unsigned threads, bool fail_fast,
                                  const std::function<std::string(std::size_t)>& work);

/// Inside `work` of run_items: counts one part of the running item (a line of a JSON Lines input)
/// and, when `error` is given, records that part as failed. report_items reports a failed part
/// like a failed input; the item's other parts and its output stay.
void record_part(const csg::Error* error = nullptr);

/// Prints the items' outputs (stdout) and errors (stderr, prefixed with the tool name) in order,
/// and returns the exit code: 0 if all succeeded; the failure's own code if there was a single
/// input or --fail-fast stopped the run; 1 if some of several inputs failed. An item with parts
/// counts as that many inputs, and each failed part as a failed input.
int report_items(const std::string& tool, const std::vector<ItemResult>& results, bool fail_fast);

/// A file name made from a scene id ("FloorPlan1/ep3/start" -> "FloorPlan1_ep3_start").
std::string file_stem(const std::string& id);

}  // namespace csg::tools
