#pragma once
/// @file train/training_run.hpp
/// One CSG-TL training run from scenes to a trained model (docs/method.md §4): named sources of
/// training and validation scenes, the map-attribute statistics, the prior tables (one per source
/// that counts, each scene's own counts left out of its graphs' priors), the examples, the
/// training loop and the feature configuration to store with the weights.

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "csg/model/features.hpp"
#include "csg/model/trainer.hpp"
#include "csg/train/dataset.hpp"

namespace csg::train {

/// A named set of training (and validation) scenes.
struct TrainingSource {
  std::string name;
  std::vector<Scene> train, val;
  float weight = 1.0f;       ///< TrainingExample::weight of its graphs
  bool count_priors = true;  ///< its training scenes make one prior table (when priors are on)
  /// The prior table whose counts of a scene's base room its graphs leave out (default: its
  /// own), e.g. "ithor" for rearrangement placements of iTHOR rooms.
  std::string exclude_from;
  bool deduplicate = true;  ///< ExampleOptions::deduplicate
  /// Labels of its graphs: Eq. 1 links, or the objects' acceptable sets (Housekeep's placements,
  /// the human votes); a placement source counts no prior table.
  Labels labels = Labels::links;
};

/// What to train.
struct TrainingSpec {
  std::vector<TrainingSource> sources;
  model::FeatureOptions features;  ///< mode, numeric, text scale, attributes; statistics and priors are filled in
  bool priors = false;             ///< pair priors from the counting sources
  double prior_smoothing = 2.0;
  model::ModelConfig model;  ///< architecture; the widths are filled in from the features
  model::TrainOptions train;
  std::uint64_t init_seed = 1;
  EdgeRuleOptions edges;
  int threads = 1;  ///< example building and counting
  /// The resolver of the targets' categories (ExampleOptions::resolver); null = the knowledge base's.
  const text::Resolver* resolver = nullptr;
  /// Target categories (knowledge-base keys) to train on; false = held out: no training graph
  /// and no prior count has them (docs/method.md §4.1). Empty = every category.
  std::function<bool(std::string_view)> keep_target;
  /// Known movable objects as context in the training and validation graphs (ExampleOptions::
  /// known_context; the features get known_nodes).
  bool known_context = false;
  double known_none = 0.25;  ///< ExampleOptions::known_none
  /// Build the examples (and call on_examples), then return without training: the outcome has no model.
  bool examples_only = false;
  /// Called with the examples once they are built, before training (csg-train --dump).
  std::function<void(const std::vector<model::TrainingExample>& train, const std::vector<model::TrainingExample>& val)>
      on_examples;
};

/// What a run produced.
struct TrainingOutcome {
  std::unique_ptr<model::Model> model;
  model::FeatureOptions features;  ///< as trained (statistics and prior tables included)
  model::TrainResult result;
  std::size_t train_graphs = 0, val_graphs = 0, train_scenes = 0, val_scenes = 0;
  nlohmann::ordered_json sources;             ///< per source: scenes and graphs (for the weights file's provenance)
  std::vector<model::GraphInput> self_tests;  ///< a few validation graphs, stored as the file's test cases
};

/// Runs the whole pipeline. Throws Error(invalid) when there is no training graph.
TrainingOutcome run_training(
    const text::KnowledgeBase& kb, const text::SentenceEncoder& encoder, const TrainingSpec& spec);

/// The source called `name` of `spec`, added (with default settings) if it has none yet; sources
/// keep the order in which they were first named.
TrainingSource& source(TrainingSpec& spec, const std::string& name);

/// Adds training scenes to `source` by iTHOR's standard split (io::ithor_split): rooms x01-x20
/// and every scene that is not iTHOR's go to training, x21-x25 to validation, x26-x30 are left
/// out (the test rooms). With `train_only`, only the training rooms are kept (rearrangement
/// placements: their validation and test rooms are never trained on). Returns how many scenes
/// were added.
std::size_t add_split_scenes(TrainingSource& source, std::vector<Scene> scenes, bool train_only = false);

/// The weights file's "features" record of a run: the feature options as trained, the word
/// vectors (file name and width) and the "training" provenance (tool, sources, epochs, best
/// epoch, seeds, selection criterion, validation figures, seconds).
nlohmann::ordered_json weights_metadata(const TrainingOutcome& outcome, const TrainingSpec& spec,
    const std::string& vectors_path, int vectors_dim, const std::string& tool);

/// One line for the user: the best epoch, its criterion, the calibration and the run time.
std::string summary_line(const TrainingOutcome& outcome, const TrainingSpec& spec, const std::string& output);

}  // namespace csg::train
