#pragma once
/// @file pipeline/scorer.hpp
/// Where link likelihoods come from: the interface every method of the link-prediction
/// evaluation and every search policy scores items through (CSG-TL, its no-commonsense
/// ablation, the statistical baselines).

#include <memory>
#include <string>
#include <vector>

#include "csg/graph.hpp"
#include "csg/scene.hpp"
#include "csg/text/query.hpp"

namespace csg {

/// One scene's scores for any number of targets (ItemScorer::prepare()): the scorer's per-scene
/// work and scratch memory (model workspaces) are kept between calls. Not thread-safe: one per
/// thread, like csg::Localizer, which holds one.
class SceneScorer {
 public:
  virtual ~SceneScorer() = default;
  /// p_i in [0, 1] for every node of the prepared graph, in node order, written into `out`
  /// (resized to the node count; equal to ItemScorer::score() on the same scene and target).
  virtual void score(const TargetQuery& target, std::vector<double>& out) = 0;
};

/// Scores how likely a target is linked to (on or near) each stationary item of a scene.
///
/// `graph` below has stationary nodes only, unless reads_known_nodes() (then known movable nodes
/// may follow them); scores are always one per stationary node.
///
/// Implementations are immutable after construction and thread-safe: score() may be called
/// concurrently.
class ItemScorer {
 public:
  virtual ~ItemScorer() = default;
  /// A short name for tables ("csg-tl", "statistical", ...).
  virtual std::string name() const = 0;
  /// p_i in [0, 1] for every node i of `graph` (the scene's stationary items, built by
  /// build_graph() from `scene`), in node order.
  virtual std::vector<double> score(const Scene& scene, const SceneGraph& graph, const TargetQuery& target) const = 0;
  /// Many targets of one scene; the default calls score() per target. Implementations that
  /// can share per-scene work (CSG-TL with TargetFlow::into_target) override it.
  virtual std::vector<std::vector<double>> score_many(
      const Scene& scene, const SceneGraph& graph, const std::vector<TargetQuery>& targets) const;
  /// Whether score_many() does per-scene work once for all targets, so that several targets cost
  /// much less together than one by one (what Localizer::score_targets asks). Default false.
  virtual bool shares_scene_work() const noexcept { return false; }
  /// The extension point for known movable objects (docs/method.md §1.1): whether this scorer
  /// reads the known movable nodes of a graph (NodeType::known_movable) as context. Default false
  /// (the statistical baselines, CSG-TL weights without the node-type input): callers then give it the
  /// graph's stationary part (PreparedScene::scoring_graph), so that its scores with known
  /// objects are exactly its scores without them. A scorer that returns true is given the whole
  /// graph, stationary nodes first, and still returns one score per stationary node
  /// (graph.num_stationary()): a known movable object is never an answer.
  virtual bool reads_known_nodes() const noexcept { return false; }
  /// A SceneScorer for `scene` and its graph; `graph` must outlive it, and may only change by
  /// building a new SceneScorer. The default calls score() per target; CSG-TL reuses its model
  /// workspace.
  virtual std::unique_ptr<SceneScorer> prepare(std::shared_ptr<const Scene> scene, const SceneGraph& graph) const;
};

}  // namespace csg
