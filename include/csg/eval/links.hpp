#pragma once
/// @file eval/links.hpp
/// The link-prediction evaluation (paper Table I; method.md §7): every method scores the
/// stationary items of a scene for a movable target, and is compared with the target's Eq. (1)
/// ground truth (ground_truth_links). One graph = one (scene, target object) pair.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "csg/edge_rule.hpp"
#include "csg/eval/metrics.hpp"
#include "csg/limits.hpp"
#include "csg/pipeline/scorer.hpp"
#include "csg/scene.hpp"

namespace csg::eval {

/// One graph of a dataset: a target object of one of its scenes.
struct LinkCase {
  std::size_t scene = 0;   ///< index into LinkDataset::scenes
  std::size_t target = 0;  ///< index into that scene's objects; must be movable
};

/// A named set of scenes and the targets to evaluate in them.
struct LinkDataset {
  std::string name;
  std::vector<Scene> scenes;
  std::vector<LinkCase> cases;  ///< empty: every movable object of every scene, in scene order
  /// Instead of `scenes`: calls its argument with each scene, in order (a JSON Lines file of any
  /// size read line by line); evaluate_links holds LinkEvalOptions::stream_batch scenes at a time.
  /// The results equal those of the same scenes in `scenes`. Takes no `cases`.
  std::function<void(const std::function<void(Scene&&)>&)> source;
};

/// How a target object becomes the query the scorers see.
using QueryFn = std::function<TargetQuery(const Scene&, const Object&)>;

/// The query of a plain category without a knowledge base: request = the source name,
/// category = its normalised form, the name standing in for both texts.
TargetQuery plain_query(const Scene& scene, const Object& target);

/// The group a case is reported under: the canonical room type of a single-room scene,
/// "house" for a scene with several rooms, "scene" for one without rooms.
std::string link_group(const Scene& scene);

/// Options of evaluate_links().
struct LinkEvalOptions {
  EdgeRuleOptions edges;              ///< Eq. (1) for the graphs and the ground truth
  double threshold = kLinkThreshold;  ///< the paper's H
  unsigned threads = 1;               ///< worker threads over scenes (0 = all cores)
  std::size_t stream_batch = 256;     ///< scenes of a streamed dataset (LinkDataset::source) held at a time
  Limits limits;
  QueryFn query;  ///< empty: plain_query
  /// Which movable objects are targets (datasets without explicit cases); empty = all. csg-eval's
  /// --targets / --exclude-targets (categories held out from training, docs/eval.md).
  std::function<bool(const Object&)> keep_target;
  /// Evaluation with context (docs/eval.md): for each fraction f, each graph gets round(f · M) of
  /// the M other movable objects of its scene (known_candidates) as known nodes, drawn by
  /// mark_known_fraction() with known_seed(known_seed, scene id, target id). A scorer that
  /// reads_known_nodes() sees them; the others score the stationary items as at 0. The ground
  /// truth does not change. Empty: none known, and no "known" column.
  std::vector<double> known_fractions;
  std::uint64_t known_seed = 1;
};

/// The metrics of one method on one group of one dataset.
struct LinkGroupResult {
  std::string method;
  std::string dataset;
  std::string group;  ///< a room type, "house", "scene", or "all" (the whole dataset)
  double known = 0;   ///< the known fraction (LinkEvalOptions::known_fractions)
  LinkSummary summary;
};

/// What evaluate_links() returns.
struct LinkEvaluation {
  std::vector<std::string> methods;
  std::vector<LinkGroupResult> results;  ///< per dataset (input order), group (sorted, "all" last), method
  EdgeRuleOptions edges;
  double threshold = kLinkThreshold;
  std::vector<double> known_fractions;  ///< as asked (empty: none known, no "known" column)

  /// The result or nullptr (at known fraction `known`).
  const LinkGroupResult* find(
      const std::string& method, const std::string& dataset, const std::string& group, double known = 0) const;
  /// The "csg-eval-links" v1 document (docs/eval.md).
  nlohmann::ordered_json to_json() const;
  /// A Markdown table: dataset, group, (known,) method, graphs, recall@0.5, precision, F1, AUROC, top-1, top-3.
  std::string to_markdown() const;
};

/// Evaluates every scorer on every case of every dataset. A dataset with more than one group also
/// gets the group "all". Results do not depend on `threads` (per-graph metrics are summed in case
/// order). Throws Error(invalid) naming the method, scene and target when a scorer returns the
/// wrong number of likelihoods or one outside [0, 1], Error(invalid) for a case that is out of
/// range or not movable, Error(usage) for duplicate method names or no method.
LinkEvaluation evaluate_links(const std::vector<LinkDataset>& datasets, const std::vector<const ItemScorer*>& scorers,
    const LinkEvalOptions& opts = {});

/// Refuses an evaluation that would score a method on scenes it was counted on: Error(usage)
/// naming the first scene of `train` that is also a scene (same id and source) of a test
/// dataset, with `field` as the field (e.g. the option that gave the training scenes).
void check_disjoint(
    const std::vector<Scene>& train, const std::vector<LinkDataset>& tests, const std::string& field = "train");

/// Forwards to a scorer and adds up the wall time spent in it, for timing reports. Thread-safe
/// as the scorer it wraps.
class TimedScorer final : public ItemScorer {
 public:
  explicit TimedScorer(std::unique_ptr<ItemScorer> inner);
  std::string name() const override { return inner_->name(); }
  bool reads_known_nodes() const noexcept override { return inner_->reads_known_nodes(); }
  bool shares_scene_work() const noexcept override { return inner_->shares_scene_work(); }
  std::vector<double> score(const Scene& scene, const SceneGraph& graph, const TargetQuery& t) const override;
  std::vector<std::vector<double>> score_many(
      const Scene& scene, const SceneGraph& graph, const std::vector<TargetQuery>& targets) const override;
  /// Seconds spent scoring, summed over threads.
  double seconds() const noexcept { return static_cast<double>(ns_.load()) * 1e-9; }
  /// Graphs (targets) scored.
  std::size_t graphs() const noexcept { return graphs_.load(); }
  /// "NAME: N graphs scored in S s (U us per graph, summed over threads)".
  std::string report() const;

 private:
  void add(std::chrono::steady_clock::time_point t0, std::size_t n) const;
  std::unique_ptr<ItemScorer> inner_;
  mutable std::atomic<std::uint64_t> ns_{0};
  mutable std::atomic<std::size_t> graphs_{0};
};

}  // namespace csg::eval
