#pragma once
/// @file edge_rule.hpp
/// The paper's edge rule, Eq. (1), for stationary–stationary edges and, through the same code,
/// the ground-truth links GT[t, i] of a movable target t (method.md §1).
///
/// E(i, j) = 1 iff (1) dist(i, j) < d_thre, or (2) one is the receptacle of the other, or
/// (3) i has neither and j is the stationary item nearest to i.

#include <cstdint>
#include <vector>

#include "csg/graph.hpp"
#include "csg/limits.hpp"
#include "csg/scene.hpp"

namespace csg {

/// Which distance clause (1) and the nearest-item fallback (3) measure.
enum class DistanceMetric : std::uint8_t {
  center_3d,     ///< between 3-D box centres (the paper's literal reading; default)
  center_floor,  ///< between box centres projected on the floor plane
  box_gap,       ///< the gap between the two boxes (0 when they touch)
};

const char* to_string(DistanceMetric m) noexcept;
bool parse_distance_metric(std::string_view s, DistanceMetric& out) noexcept;

/// Parameters of Eq. (1).
struct EdgeRuleOptions {
  double d_thre = 1.0;  ///< metres; the paper's and ZSOS's value
  DistanceMetric metric = DistanceMetric::center_3d;
  bool nearest_fallback = true;  ///< clause (3)
};

/// Distance between two boxes under `metric`.
double rule_distance(const Box& a, const Box& b, DistanceMetric metric) noexcept;

/// The stationary item an object is held by for clause (2): its parent, or, when the parent is
/// itself movable (an apple in a bowl on a counter), the first stationary ancestor. -1 if none.
std::ptrdiff_t supporting_item(const Scene& scene, std::size_t object);

/// Builds the CSG of a scene: a node per stationary object (scene order) and the Eq. (1) edges.
/// Runs in O(N log N)-ish time with a uniform grid (10,000 items well under a second; see
/// bench/bench_graph.cpp). Throws csg::Error(limit) past Limits::max_edges.
/// `scene` must be indexed (Scene::reindex; the loaders do it).
SceneGraph build_graph(const Scene& scene, const EdgeRuleOptions& opts = {}, const Limits& limits = {});

/// The CSG with the scene's known movable objects (Object::known; docs/method.md
/// "Known movable objects"): build_graph()'s nodes and edges, unchanged and first, then one node
/// of type NodeType::known_movable per known movable object (scene order) with its Eq. (1) edges:
///  - to each stationary item i, the links GT[m, i] of ground_truth_links() (the rule a target's
///    links follow: distance, receptacle through movable ancestors, nearest-item fallback);
///  - to each other known movable object, clause (1) distance and clause (2) a direct parent;
///    clause (3) never links two movable objects.
/// A known movable never takes the place of a stationary item's nearest-item fallback, so the
/// stationary part (SceneGraph::stationary_part()) equals build_graph() of the same scene.
/// Throws csg::Error(limit) past Limits::max_edges.
SceneGraph build_graph_with_known(const Scene& scene, const EdgeRuleOptions& opts = {}, const Limits& limits = {});

/// GT[t, i] for one target: the EdgeReason bits of (t, node i) for every node (0 = not linked).
struct TargetLinks {
  std::size_t target = 0;             ///< index into Scene::objects
  std::vector<std::uint8_t> reasons;  ///< one per graph node
  std::size_t num_linked() const noexcept;
};

/// Eq. (1) between a movable target and every node of `graph` (built from the same scene with the
/// same options): the ground truth that link prediction learns and is evaluated on. A graph with
/// known movable nodes is read as its stationary part: `reasons` has one entry per stationary node.
TargetLinks ground_truth_links(
    const Scene& scene, const SceneGraph& graph, std::size_t target, const EdgeRuleOptions& opts = {});

/// ground_truth_links for every movable object of the scene, in scene order.
std::vector<TargetLinks> ground_truth_all(
    const Scene& scene, const SceneGraph& graph, const EdgeRuleOptions& opts = {});

}  // namespace csg
