#pragma once
// --shard K/N for schedulers without Python (Slurm arrays, GNU parallel): N runs of a tool with the
// same inputs and K = 1..N split the scenes between them, each scene to exactly one run.

#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>

namespace csg::tools {

/// Scene `scene` (0-based, in the input's order) of input `input` (0-based, after folder
/// expansion) belongs to shard K of N iff (input + scene) mod N = K - 1: whole files are dealt
/// round-robin when each holds one scene, and the houses of one big JSON Lines file too.
struct Shard {
  std::size_t index = 0;  ///< K - 1
  std::size_t count = 1;  ///< N
  bool keeps(std::size_t input, std::size_t scene) const noexcept { return (input + scene) % count == index; }
};

/// Adds --shard K/N to `app`, parsed into `shard` (Error(usage) for anything but 1 <= K <= N).
void add_shard_option(CLI::App& app, Shard& shard);

}  // namespace csg::tools
