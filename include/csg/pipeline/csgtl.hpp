#pragma once
/// @file pipeline/csgtl.hpp
/// CSG-TL as an ItemScorer: features from the knowledge base and word vectors, then the model
/// (paper Eq. 2). Loads a weights file together with the knowledge it was trained with.

#include <memory>
#include <string>
#include <vector>

#include "csg/limits.hpp"
#include "csg/model/features.hpp"
#include "csg/model/weights_file.hpp"
#include "csg/pipeline/scorer.hpp"
#include "csg/text/bundle.hpp"

namespace csg {

/// CSG-TL scorer. The feature configuration is read from the weights file.
class CsgTlScorer final : public ItemScorer {
 public:
  /// Loads and verifies `weights_path`; `limits.max_work_bytes` bounds the memory of scoring
  /// one scene (score() throws Error(limit) before allocating for a graph that needs more).
  static std::unique_ptr<CsgTlScorer> load(std::shared_ptr<const text::KnowledgeBundle> knowledge,
      const std::string& weights_path, std::string name = "csg-tl", const Limits& limits = {});

  /// What load() reads from the weights file alone: the model and its feature options (the
  /// pair-prior tables among them). It needs no knowledge, so a caller can read it while the
  /// knowledge loads (Localizer::load and the tools do, on a second thread).
  struct Weights {
    model::LoadedModel model;
    model::FeatureOptions features;
    std::string path;  ///< what errors name
    /// The word vectors the model was trained with (the features' "vectors" file name and
    /// "vectors_digest"); empty when the weights file does not record them.
    std::string vectors, vectors_digest;
  };
  /// Loads `weights_path` with Verify::integrity and parses its features; errors name the file.
  static Weights read_weights(const std::string& weights_path, const Limits& limits = {});
  /// load() of weights already read.
  static std::unique_ptr<CsgTlScorer> load(std::shared_ptr<const text::KnowledgeBundle> knowledge, Weights weights,
      std::string name = "csg-tl", const Limits& limits = {});

  std::string name() const override { return name_; }
  std::vector<double> score(const Scene& scene, const SceneGraph& graph, const TargetQuery& target) const override;
  std::vector<std::vector<double>> score_many(
      const Scene& scene, const SceneGraph& graph, const std::vector<TargetQuery>& targets) const override;
  /// True for a scene_cacheable() model (its scene states are computed once per scene). A
  /// both_ways model's grouped passes are cheaper only in the model's own products, not end to
  /// end: 30 targets in csg-localize took 99.7 ms one by one, 105.6 ms grouped (their workspaces).
  bool shares_scene_work() const noexcept override { return model_.model.config().scene_cacheable(); }
  /// True when the weights' features have the node-type input (model::FeatureOptions::known_nodes;
  /// docs/method.md §1.1): known movable nodes are then context of the scores. Otherwise a graph
  /// with known movable nodes is scored as its stationary part, bit for bit as without them.
  bool reads_known_nodes() const noexcept override { return features_->options().known_nodes; }
  /// Keeps one model workspace for the scene, so that scoring allocates only the features.
  std::unique_ptr<SceneScorer> prepare(std::shared_ptr<const Scene> scene, const SceneGraph& graph) const override;

  const model::Model& model() const noexcept { return model_.model; }
  const model::FeatureBuilder& features() const noexcept { return *features_; }
  const text::KnowledgeBundle& knowledge() const noexcept { return *knowledge_; }

  /// Estimated bytes of one forward pass over `graph` (edges times the model's per-edge width
  /// of features and activations, plus the nodes'); what max_work_bytes is compared with.
  double work_bytes(const SceneGraph& graph) const noexcept;

 private:
  CsgTlScorer(std::shared_ptr<const text::KnowledgeBundle> knowledge, Weights weights, std::string name);
  void check_widths() const;
  /// Error(invalid) when the word vectors know fewer than half of the words of the knowledge
  /// base's names (a vector file the model was not trained with).
  void check_vocabulary(const Weights& weights) const;
  void check_work(const Scene& scene, const SceneGraph& graph) const;
  Limits limits_;
  std::shared_ptr<const text::KnowledgeBundle> knowledge_;
  model::LoadedModel model_;
  std::unique_ptr<model::FeatureBuilder> features_;
  std::string name_;
};

}  // namespace csg
