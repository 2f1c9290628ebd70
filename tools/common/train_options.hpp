#pragma once
// csg-train's option group: the feature options, the architecture and the optimiser of a
// training run (docs/method.md §3-4), declared on a CLI11 app and checked into a TrainingSpec.

#include <CLI/CLI.hpp>
#include <string>

#include "csg/train/training_run.hpp"

namespace csg::tools {

/// The flags that are names or switches until apply_training_options() checks them.
struct TrainingFlags {
  std::string mode = "commonsense", numeric = "geometry", flow = "both_ways", attributes = "none";
  std::string prior_use = "none", schedule = "cosine";
  float text_scale = 10.0f;
  bool priors = false;
};

/// Adds the feature, architecture and optimiser options to `app`, writing into `spec` and `flags`.
void add_training_options(CLI::App& app, train::TrainingSpec& spec, TrainingFlags& flags);

/// Parses `flags` into `spec` (feature mode, numeric edges, attributes, flow, prior use, schedule,
/// priors); Error(usage) naming the option for an unknown value or --priors without --prior-use.
void apply_training_options(const TrainingFlags& flags, train::TrainingSpec& spec);

}  // namespace csg::tools
