#pragma once
// The options of csg-eval's subcommands (links, placements, orr), their checks, and what they
// load: the datasets and the methods to score them with. The three share one method group
// (--methods, --train / --cooccurrence, --receptacles, --model-nocs, --model, the data paths and
// the Eq. 1 rule), so a method means the same in each.

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "common/options.hpp"
#include "csg/eval/links.hpp"
#include "csg/eval/orr.hpp"
#include "csg/eval/placements.hpp"
#include "csg/io/ithor.hpp"
#include "csg/io/load.hpp"
#include "csg/model/cooccurrence.hpp"

namespace csg::tools {

/// The methods csg-eval knows, in the order of its tables.
inline const std::vector<std::string> kEvalMethods = {"statistical", "receptacles", "csg-tl-nocs", "csg-tl"};

/// Everything csg-eval takes besides the common options.
struct EvalToolOptions {
  std::vector<std::string> train, tests;
  std::string train_rooms = "1-20", test_rooms = "26-30", cooccurrence, save_cooccurrence, receptacles, model,
              model_nocs, json_out, unseen_text = "marginal";
  std::vector<std::string> methods;  ///< --methods: names of kEvalMethods
  SceneRuleOptions rule;
  DataOptions data;
  io::LoadOptions load;
  eval::LinkEvalOptions links;
  model::Unseen unseen = model::Unseen::marginal;  ///< --unseen, parsed by check_eval_options()
  io::IthorRoomRange train_range, test_range;      ///< --train-rooms, --test-rooms, parsed by check_eval_options()
  // placements
  std::vector<std::string> scenes;       ///< [NAME=]PATH inputs; one NAME pools its inputs
  std::string categories;                ///< --categories FILE
  std::string targets, exclude_targets;  ///< links: --targets FILE, --exclude-targets FILE
  // orr
  std::string votes, split = "val";
  int votes_threshold = 6;
  // which subcommand ran
  CLI::App* links_cmd = nullptr;
  CLI::App* placements_cmd = nullptr;
  CLI::App* orr_cmd = nullptr;
};
/// Adds the subcommands `links`, `placements` and `orr` (one is required) and their options to `app`.
void add_eval_options(CLI::App& app, EvalToolOptions& o);
/// Error(usage) naming the option for a bad value, conflicting options or (links) no method at
/// all; parses --unseen and the room ranges, completes `o.rule.rule`, and fills the files of the
/// methods named by --methods with the shipped ones (placements and orr without any method
/// option: statistical, csg-tl-nocs and csg-tl with the shipped files).
void check_eval_options(EvalToolOptions& o);

/// Error(usage) when --json or --save-cooccurrence would overwrite an input of the run (a test or
/// training scene, a count, prior, model, vector or knowledge file; through links too) or both
/// name one file.
void check_eval_files(const EvalToolOptions& o);

/// The datasets of --test with the rooms of --test-rooms; Error(usage) for two datasets of one
/// name or one left without scenes.
std::vector<eval::LinkDataset> load_test_datasets(const EvalToolOptions& o);
/// The datasets of `placements SCENES...`: one per NAME (default: the file or folder name without
/// .json / .json.gz), inputs of the same NAME pooled in order; Error(usage) for a dataset
/// without scenes.
std::vector<eval::LinkDataset> load_placement_datasets(const EvalToolOptions& o);
/// The methods asked for, in the order of the results table: statistical (--train or
/// --cooccurrence; --save-cooccurrence writes the counts), receptacles, csg-tl-nocs, csg-tl.
/// `knowledge` is the bundle the CSG-TL methods share, null without them.
std::vector<std::unique_ptr<eval::TimedScorer>> load_link_scorers(EvalToolOptions& o,
    const std::vector<eval::LinkDataset>& datasets, std::shared_ptr<const text::KnowledgeBundle>& knowledge);
/// The options of evaluate_links(): the Eq. 1 rule, --threshold, `threads`, and, with a
/// knowledge bundle, the targets as the CSG-TL methods resolve them.
eval::LinkEvalOptions link_eval_options(
    const EvalToolOptions& o, unsigned threads, const std::shared_ptr<const text::KnowledgeBundle>& knowledge);
/// The same for evaluate_placements(), with the names of --categories.
eval::PlacementEvalOptions placement_eval_options(
    const EvalToolOptions& o, unsigned threads, const std::shared_ptr<const text::KnowledgeBundle>& knowledge);
/// The same for evaluate_orr(), with --split and --votes-threshold.
eval::OrrOptions orr_eval_options(
    const EvalToolOptions& o, unsigned threads, const std::shared_ptr<const text::KnowledgeBundle>& knowledge);

}  // namespace csg::tools
