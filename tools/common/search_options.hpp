#pragma once
// The options of csg-search, their checks, the scorers they load, and the batch's outputs.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "common/batch.hpp"
#include "common/localize_options.hpp"
#include "common/scenes.hpp"
#include "csg/io/load.hpp"
#include "csg/search/runner.hpp"

namespace csg::tools {

/// Everything csg-search takes besides the common options.
struct SearchToolOptions {
  std::vector<std::string> inputs;
  std::vector<std::string> summarize;  ///< --summarize: episode files to merge instead of a run
  std::string format = "auto", policies = "csg-os,csg-os-nocs,statistical,frontier,random";
  std::string model, model_nocs, stat_prior, out, summary, summary_json, svg, svg_scene, svg_policy;
  DataOptions files;  ///< --vectors, --knowledge, --wordnet
  io::LoadOptions load;
  SceneOptions scene;
  search::RunOptions run;
  int svg_episode = 0;
  bool quiet = false;
  std::vector<search::PolicyKind> kinds;  ///< --policies, parsed by check_search_options()
  search::PolicyKind svg_kind = search::PolicyKind::csg_os;
};
void add_search_options(CLI::App& app, SearchToolOptions& o);
/// Error(usage) naming the option for a bad value or a policy without its file; parses
/// --format, --policies and --svg-policy.
void check_search_options(SearchToolOptions& o);
/// The scorers of the policies asked for (csg-os: --model, csg-os-nocs: --model-nocs,
/// statistical: --stat-prior), and the knowledge they share (null when no policy needs it).
search::PolicyScorers load_scorers(const SearchToolOptions& o, std::shared_ptr<const text::KnowledgeBundle>& knowledge);

/// Error(usage) when --out, --summary, --summary-json or --svg would overwrite an input of the run
/// (a scene of `files`, a model, the prior, vectors, knowledge, WordNet, label or asset files;
/// through links too) or two of them name one file (RunFiles::check()).
void check_search_files(const SearchToolOptions& o, const std::vector<std::string>& files);

/// --summarize: prints (and writes --summary / --summary-json) the table of the episode files
/// that csg-search --out wrote, for instance the --shard runs of one search; returns the exit code.
int summarize_search(const SearchToolOptions& o);

/// What one input of csg-search produced.
struct SearchInputOutput {
  std::vector<search::EpisodeRow> rows;
  std::string svg;
};
/// Prints the summary table, writes --out, --summary, --summary-json and --svg (only when the
/// run produced episodes), and returns the exit code.
int finish_search(const SearchToolOptions& o, const std::vector<ItemResult>& results,
    const std::vector<SearchInputOutput>& outputs, bool fail_fast);

}  // namespace csg::tools
