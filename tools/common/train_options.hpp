#pragma once
// csg-train's options: the training sources, the feature options, the architecture and the
// optimiser of a training run (docs/method.md §3-4), declared on a CLI11 app and checked into a
// TrainingSpec; and the sources' scenes they name.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "common/options.hpp"
#include "csg/train/training_run.hpp"

namespace csg::tools {

/// The flags that are names or switches until apply_training_options() checks them.
struct TrainingFlags {
  std::string mode = "commonsense", numeric = "geometry", flow = "both_ways", attributes = "none";
  std::string prior_use = "none", schedule = "cosine", knowledge = "none";
  float text_scale = 10.0f;
  bool priors = false;
};

/// Adds the feature, architecture and optimiser options to `app`, writing into `spec` and `flags`.
void add_training_options(CLI::App& app, train::TrainingSpec& spec, TrainingFlags& flags);

/// Parses `flags` into `spec` (feature mode, numeric edges, attributes, flow, prior use, schedule,
/// priors); Error(usage) naming the option for an unknown value or --priors without --prior-use.
void apply_training_options(const TrainingFlags& flags, train::TrainingSpec& spec);

/// Everything csg-train takes besides the common options.
struct TrainToolOptions {
  std::vector<std::string> train, val, source_weights, rearrangement, placement_sources;
  std::string out, ithor_rooms, log, curve, plot, rearrangement_of = "ithor";
  int episodes = 1;
  float rearrangement_weight = 0.0f;
  /// Housekeep's human votes as a source of synthetic-room graphs (eval/orr.hpp): its objects of
  /// `orm_split` (training) and `orm_val_split` (validation, empty = none).
  std::string orm_votes, orm_split = "train", orm_val_split;
  float orm_weight = 1.0f;
  int orm_threshold = 6;
  std::string exclude_targets;  ///< a file of target categories held out from training
  std::string dump;             ///< a folder for the examples' pairwise features (the PyTorch prototype)
  train::TrainingSpec spec;
  TrainingFlags flags;
  DataOptions data;
};
/// Adds the sources, the outputs, the data options and add_training_options() to `app`.
void add_train_options(CLI::App& app, TrainToolOptions& o);
/// --plot: writes the learning curve of that past --log to --curve; Error(usage) without --curve.
void plot_training_log(const TrainToolOptions& o);
/// Error(usage) for a missing --output or training scenes, or a bad training option
/// (apply_training_options()); completes `o.spec` with `threads` worker threads.
void check_train_options(TrainToolOptions& o, unsigned threads);
/// Error(usage) when -o, --log or --curve would overwrite an input of the run (a training or
/// validation scene, a rearrangement file, the vectors or knowledge, --plot's log; through links
/// too) or two of them name one file.
void check_train_files(const TrainToolOptions& o);
/// Loads the scenes of --train, --val and --rearrangement into the sources of `o.spec`, marks the
/// --placement sources, adds the --orm-votes source and applies --source-weight; Error(usage) for
/// a weight of a source that has no scenes or a placement source no --train names.
void load_training_sources(TrainToolOptions& o);
/// The held-out categories of --exclude-targets as `spec.keep_target` (names resolved to
/// knowledge-base keys by `kb`).
void apply_exclusions(TrainToolOptions& o, const text::KnowledgeBase& kb);

}  // namespace csg::tools
