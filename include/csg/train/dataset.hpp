#pragma once
/// @file train/dataset.hpp
/// Link-prediction examples (paper Sec. IV-A, method.md §4): one graph per (scene, movable
/// object) — the scene's stationary items plus that target — labelled by Eq. 1, and the iTHOR
/// room splits.

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "csg/edge_rule.hpp"
#include "csg/io/ithor.hpp"
#include "csg/model/features.hpp"
#include "csg/model/priors.hpp"
#include "csg/model/trainer.hpp"
#include "csg/scene.hpp"

namespace csg::train {

/// Options of make_examples().
struct ExampleOptions {
  EdgeRuleOptions edges;
  /// Skip a target whose placement (base scene, object id, centre rounded to 1 cm, support)
  /// was already used: rearrangement scenes repeat most objects of their base room, and
  /// duplicates would weigh some placements many times.
  bool deduplicate = true;
  /// Skip targets with no Eq. 1 link at all (nothing to learn; cannot happen with the nearest
  /// fallback on).
  bool skip_unlinked = true;
  float weight = 1.0f;  ///< TrainingExample::weight of every example
  /// Resolves each target's category exactly as csg-eval and csg-localize do (the same
  /// resolver, with WordNet and word vectors); null = a resolver of the knowledge base alone.
  const text::Resolver* resolver = nullptr;
  /// The prior counts a scene's graphs leave out of their pair priors (one entry per prior
  /// table, see FeatureBuilder::add_target); empty = none.
  std::function<std::vector<const model::CooccurrenceTable*>(const Scene&)> exclude;
  int threads = 1;
};

/// One example per kept (scene, movable object), in scene order then object order; names
/// "<scene id>/<object id>". Deterministic for any `threads`.
std::vector<model::TrainingExample> make_examples(
    const std::vector<Scene>& scenes, const model::FeatureBuilder& features, const ExampleOptions& opts = {});

/// Prior tables counted on named sets of training scenes, one table per set, keyed by the
/// knowledge-base keys of FeatureBuilder::category_key. Each scene's own counts are kept, so
/// that the training graphs of that scene (and of placements in it, "FloorPlan1/ep0/start" for
/// "FloorPlan1") can leave them out: a training graph then sees the priors an unseen scene would.
class PriorCounter {
 public:
  PriorCounter(const model::FeatureBuilder& keys, EdgeRuleOptions edges = {});
  /// Counts `scenes` into the table `table` (created on first use; tables keep their first-use order).
  void add(const std::string& table, const std::vector<Scene>& scenes, int threads = 1);
  /// The tables counted so far.
  model::PriorTables tables(double smoothing = 2.0) const;
  /// For a scene of source `table`: one entry per table, its own counts in `table` (by the id up
  /// to the first '/') or null.
  std::vector<const model::CooccurrenceTable*> exclusion(const std::string& table, const Scene& scene) const;

 private:
  struct Source {
    std::string name;
    model::CooccurrenceTable all;
    std::unordered_map<std::string, model::CooccurrenceTable> own;  // by base scene id
  };
  const model::FeatureBuilder* keys_;
  EdgeRuleOptions edges_;
  std::vector<Source> sources_;
};

}  // namespace csg::train
