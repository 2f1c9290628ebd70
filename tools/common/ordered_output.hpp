#pragma once
// The outputs of run_items' items streamed into one file in input order while they are
// produced: the lowest unfinished item writes through, later items keep theirs until their turn.
// So one JSON Lines input of any size (ProcTHOR-10K) takes the memory of its current record, and
// many inputs the memory of the outputs finished out of order.

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "csg/io/atomic_file.hpp"

namespace csg::tools {

class OrderedOutput {
 public:
  /// Writes into `path` atomically (io::AtomicStream) once commit() is called.
  OrderedOutput(const std::string& path, std::size_t items);

  /// Item `item`'s next text. Thread-safe.
  void append(std::size_t item, std::string_view text);
  /// Item `item` is done; a failed item's text is dropped (also what it had written through).
  /// Thread-safe.
  void finish(std::size_t item, bool ok);
  /// Replaces the file with everything kept; without commit() the file stays as it was.
  void commit();

 private:
  void advance();  // under mutex_: writes the finished items after the current one
  std::mutex mutex_;
  io::AtomicStream out_;
  std::size_t current_ = 0;           // the lowest unfinished item: its text goes straight out
  std::uint64_t current_start_ = 0;   // where its text began in the file
  std::vector<std::string> pending_;  // text of later items
  std::vector<std::optional<bool>> done_;
};

}  // namespace csg::tools
