#pragma once
// The options of csg-build, their checks, and the work on one input: each scene's graph, the
// scene and graph files asked for, and the summary lines.

#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>
#include <vector>

#include "common/batch.hpp"
#include "common/graph_summary.hpp"
#include "common/options.hpp"
#include "common/scenes.hpp"
#include "common/shard.hpp"

namespace csg::tools {

/// Everything csg-build takes besides the common options and --shard.
struct BuildToolOptions {
  std::vector<std::string> inputs;
  std::string output, graph_out, summary = "text", to = "csg-scene";
  SceneInputOptions input;
  SceneRuleOptions rule;
  SceneOptions scene;
};
void add_build_options(CLI::App& app, BuildToolOptions& o);
/// Error(usage) naming the option for a bad value; completes `o.input.load` and `o.rule.rule`.
void check_build_options(BuildToolOptions& o);

/// Input `i` (`file`) of a run_items() batch: builds the graph of every scene of it that `shard`
/// keeps, writes its -o / --graph files through `claims`, adds its counts to `total` and returns
/// its --summary lines. Error(invalid) for a scene without a stationary item.
std::string build_input(const BuildToolOptions& o, const Shard& shard, OutputClaims& claims, const std::string& file,
    std::size_t i, bool fail_fast, io::GraphSummary& total);

}  // namespace csg::tools
