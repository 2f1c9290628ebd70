#pragma once
/// @file io/graph_json.hpp
/// The csg-graph output of csg-build: nodes, Eq. (1) edges with their reasons and geometry, and
/// the ground-truth links of every movable object (docs/graph-format.md).

#include <vector>

#include "csg/edge_rule.hpp"
#include "csg/graph.hpp"
#include "csg/io/json.hpp"
#include "csg/scene.hpp"

namespace csg::io {

inline constexpr std::string_view kGraphFormat = "csg-graph";
inline constexpr int kGraphFormatVersion = 1;

/// The edge rule's parameters as every document that records them writes them
/// (`{"d_thre", "metric", "nearest_fallback"}`).
ordered_json edge_rule_to_json(const EdgeRuleOptions& rule);

/// Serialises a graph (each undirected pair once, src < dst) and the targets' links. Throws
/// Error(limit) before building anything when the document's estimated memory (about 700 bytes
/// per edge in the JSON tree) exceeds `limits.max_work_bytes`.
ordered_json graph_to_json(const Scene& scene, const SceneGraph& graph, const std::vector<TargetLinks>& targets,
    const EdgeRuleOptions& rule, const Limits& limits = {});

}  // namespace csg::io
