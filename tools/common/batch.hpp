#pragma once
// Batch processing shared by the tools: every input is tried, a bad one is reported and counted,
// and the run's exit code says what happened (docs/tools.md, "Exit codes").

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "csg/error.hpp"
#include "csg/io/files.hpp"

namespace csg::tools {

/// A part of an input that failed while the rest of it went on (a bad line of a JSON Lines file).
struct PartFailure {
  int code = 0;         ///< csg::ErrorCode value
  std::string message;  ///< the error message
};

/// The failed parts of one input whose messages are kept (the first ones, in order); the others
/// are only counted, so that a file of 5 M bad lines costs no memory per line.
inline constexpr std::size_t kKeptPartFailures = 100;

/// Outcome of one input.
struct ItemResult {
  bool ok = false;
  int code = 0;           ///< exit code of the failure (csg::ErrorCode value) when !ok
  std::string message;    ///< the error message when !ok
  std::string output;     ///< what the item wants printed on stdout, in input order
  std::size_t parts = 0;  ///< inputs inside this one (lines of a JSON Lines file) counted by record_part; 0 = none
  std::size_t failed_parts = 0;            ///< those of them that failed; the item's output is kept
  std::vector<PartFailure> part_failures;  ///< the first kKeptPartFailures of the failed parts
};

/// Runs `work(i)` for i in [0, n) on `threads` workers (0 = all cores). Each call's csg::Error
/// (or other exception) is caught into its ItemResult; with `fail_fast` the remaining items are
/// skipped after the first failure. Results come back in input order.
std::vector<ItemResult> run_items(
    std::size_t n, unsigned threads, bool fail_fast, const std::function<std::string(std::size_t)>& work);

/// Inside `work` of run_items: counts one part of the running item (a line of a JSON Lines input)
/// and, when `error` is given, records that part as failed. report_items reports a failed part
/// like a failed input; the item's other parts and its output stay.
void record_part(const csg::Error* error = nullptr);

/// Prints the items' outputs (stdout) and errors (stderr, prefixed with the tool name) in order,
/// and returns the exit code: 0 if all succeeded; the failure's own code if there was a single
/// input or --fail-fast stopped the run; 1 if some of several inputs failed. An item with parts
/// counts as that many inputs, and each failed part as a failed input.
int report_items(const std::string& tool, const std::vector<ItemResult>& results, bool fail_fast);

/// report_items() without the outputs: prints the errors (the kept part failures, then how many
/// more there were), "N of M inputs failed", and returns the same exit code.
int report_failures(const std::string& tool, const std::vector<ItemResult>& results, bool fail_fast);

/// A file name made from a scene id ("FloorPlan1/ep3/start" -> "FloorPlan1_ep3_start").
std::string file_name_for_id(const std::string& id);

/// Whether a run's combined outputs (csg-localize -o, csg-search --out / --summary) may be
/// written: some input succeeded and --fail-fast did not stop the run. A run in which every
/// input failed leaves the previous output as it was.
bool batch_output_wanted(const std::vector<ItemResult>& results, bool fail_fast);

/// io::expand_inputs() that warns (spdlog) about the folder entries it skipped (FIFOs, devices).
std::vector<std::string> expand_inputs_noted(const std::string& tool, const std::string& path);

/// `s` with control characters (ANSI escapes, newlines, NUL, DEL) shown as \xNN, so that an id
/// or message from an input cannot drive the terminal; valid UTF-8 text stays as it is.
std::string printable(std::string_view s);

/// The output files of a batch, claimed before each is written, so that two scenes whose ids
/// give the same file name (room/1, room_1, room?1), two inputs with the same id, or an output
/// that is one of the inputs are reported instead of silently overwriting each other. Which
/// scene keeps the file does not depend on --threads: the first in input order (input index,
/// then scene within the input); every other claimant is reported by report().
class OutputClaims {
 public:
  /// Marks `path` as an input: claiming it fails (an output would overwrite its input), also
  /// through a symbolic or hard link (the same device and inode).
  void add_input(const std::string& path);
  /// Claims `path` for scene `id` of input `input` at input-order position (`item`, `scene`)
  /// and, if the caller is the earliest claimant so far, calls `write` (serialised with other
  /// writes of the same path) and returns true. False: an earlier scene owns it, or it is an
  /// input; the collision is recorded and nothing is written.
  bool write(const std::string& path, std::size_t item, std::size_t scene, const std::string& id,
      const std::string& input, const std::function<void()>& write);
  /// Claims `path` for a scene that another --shard run writes: nothing is written here, but the
  /// name is taken in input order like any other claim, so that a scene of this run whose output
  /// name collides with an earlier scene of another run is reported and not written (the runs
  /// would overwrite each other's files, each exiting 0). A collision in which the reserved
  /// scene is the later one is that other run's to report.
  void reserve(
      const std::string& path, std::size_t item, std::size_t scene, const std::string& id, const std::string& input);
  /// Prints every collision ("<tool>: error: ...") in input order and returns how many there were.
  std::size_t report(const std::string& tool) const;

 private:
  struct Claim {
    std::size_t item, scene;
    std::string id, input;
    std::shared_ptr<std::mutex> writing;
    bool reserved = false;  ///< another --shard run's scene: never written here
  };
  bool claim(const std::string& path, std::size_t item, std::size_t scene, const std::string& id,
      const std::string& input, bool reserved, const std::function<void()>* write);
  struct Collision {
    std::size_t item, scene;
    std::string message;
  };
  mutable std::mutex mutex_;
  std::map<std::string, Claim> claims_;
  std::map<std::string, std::string> inputs_;
  std::map<io::FileId, std::string> input_ids_;
  std::vector<Collision> collisions_;
};

}  // namespace csg::tools
