#pragma once
// The options of csg-eval links, their checks, and what they load: the test datasets and the
// methods to score them with.

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "common/options.hpp"
#include "csg/eval/links.hpp"
#include "csg/io/ithor.hpp"
#include "csg/io/load.hpp"
#include "csg/model/cooccurrence.hpp"

namespace csg::tools {

/// Everything csg-eval links takes besides the common options.
struct EvalToolOptions {
  std::vector<std::string> train, tests;
  std::string train_rooms = "1-20", test_rooms = "26-30", cooccurrence, save_cooccurrence, receptacles, model,
              model_nocs, json_out, unseen_text = "marginal";
  SceneRuleOptions rule;
  DataOptions data;
  io::LoadOptions load;
  eval::LinkEvalOptions links;
  model::Unseen unseen = model::Unseen::marginal;  ///< --unseen, parsed by check_eval_options()
  io::IthorRoomRange train_range, test_range;      ///< --train-rooms, --test-rooms, parsed by check_eval_options()
};
/// Adds the subcommand `links` (one subcommand is required) and its options to `app`.
void add_eval_options(CLI::App& app, EvalToolOptions& o);
/// Error(usage) naming the option for a bad value, conflicting options or no method at all;
/// parses --unseen and the room ranges and completes `o.rule.rule`.
void check_eval_options(EvalToolOptions& o);

/// Error(usage) when --json or --save-cooccurrence would overwrite an input of the run (a test or
/// training scene, a count, prior, model, vector or knowledge file; through links too) or both
/// name one file.
void check_eval_files(const EvalToolOptions& o);

/// The datasets of --test with the rooms of --test-rooms; Error(usage) for two datasets of one
/// name or one left without scenes.
std::vector<eval::LinkDataset> load_test_datasets(const EvalToolOptions& o);
/// The methods asked for, in the order of the results table: statistical (--train or
/// --cooccurrence; --save-cooccurrence writes the counts), receptacles, csg-tl-nocs, csg-tl.
/// `knowledge` is the bundle the CSG-TL methods share, null without them.
std::vector<std::unique_ptr<eval::TimedScorer>> load_link_scorers(EvalToolOptions& o,
    const std::vector<eval::LinkDataset>& datasets, std::shared_ptr<const text::KnowledgeBundle>& knowledge);
/// The options of evaluate_links(): the Eq. 1 rule, --threshold, `threads`, and, with a
/// knowledge bundle, the targets as the CSG-TL methods resolve them.
eval::LinkEvalOptions link_eval_options(
    const EvalToolOptions& o, unsigned threads, const std::shared_ptr<const text::KnowledgeBundle>& knowledge);

}  // namespace csg::tools
