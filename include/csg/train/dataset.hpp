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

/// What a training graph's labels are.
enum class Labels : std::uint8_t {
  links,      ///< GT[t, i] of Eq. 1 (docs/method.md §1)
  placement,  ///< 1 for the items of the target's acceptable set (Object::acceptable): where it belongs
};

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
  /// The labels. With `placement`, only targets with an acceptable set make graphs, and a target
  /// is a duplicate when its base scene and category were used already (the acceptable set is a
  /// category's, whatever the episode).
  Labels labels = Labels::links;
  /// Also store each example's blurred target (TrainingExample::blurred, for category dropout).
  bool blurred = false;
  /// Targets whose knowledge-base key (FeatureBuilder::category_key) this returns false for make
  /// no graph (categories held out from training); empty = every target.
  std::function<bool(std::string_view)> keep_target;
  /// Resolves each target's category exactly as csg-eval and csg-localize do (the same
  /// resolver, with WordNet and word vectors); null = a resolver of the knowledge base alone.
  const text::Resolver* resolver = nullptr;
  /// The prior counts a scene's graphs leave out of their pair priors (one entry per prior
  /// table, see FeatureBuilder::add_target); empty = none.
  std::function<std::vector<const model::CooccurrenceTable*>(const Scene&)> exclude;
  /// Known movable objects as context (docs/method.md §1.1): each graph gets a fraction of the
  /// scene's other movable objects (known_candidates) as known nodes: none in a share
  /// `known_none` of the graphs, else a fraction uniform in (0, 1]; drawn from
  /// known_seed(known_seed, scene id, target id). Needs features with known_nodes.
  bool known_context = false;
  double known_none = 0.25;
  std::uint64_t known_seed = 1;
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
  /// `keep_target`: as ExampleOptions::keep_target, for the targets counted (held-out categories
  /// then look unseen to the tables); empty = every target.
  PriorCounter(const model::FeatureBuilder& keys, EdgeRuleOptions edges = {},
      std::function<bool(std::string_view)> keep_target = {});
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
  std::function<bool(std::string_view)> keep_target_;
  std::vector<Source> sources_;
};

}  // namespace csg::train
