#pragma once
/// @file pipeline/scorer.hpp
/// Where link likelihoods come from: the interface every method of the link-prediction
/// evaluation and every search policy scores items through (CSG-TL, its no-commonsense
/// ablation, the statistical baselines).

#include <memory>
#include <string>
#include <vector>

#include "csg/graph.hpp"
#include "csg/pipeline/query.hpp"
#include "csg/scene.hpp"

namespace csg {

/// Scores how likely a target is linked to (on or near) each stationary item of a scene.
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
  virtual std::vector<std::vector<double>> score_many(const Scene& scene, const SceneGraph& graph,
                                                      const std::vector<TargetQuery>& targets) const;
};

}  // namespace csg
