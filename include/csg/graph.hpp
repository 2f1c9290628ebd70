#pragma once
/// @file graph.hpp
/// The commonsense scene graph's structure: stationary items as nodes (and known
/// movable objects after them), Eq. (1) edges stored in both directions with why each exists and
/// its geometry.
///
/// Thread-safety: immutable after construction; concurrent reads are safe.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "csg/geometry.hpp"
#include "csg/scene.hpp"

namespace csg {

/// Why an edge of Eq. (1) exists; a bit set, since one pair can meet several clauses.
enum EdgeReason : std::uint8_t {
  kReasonNone = 0,
  kReasonDistance = 1,    ///< clause 1: distance below d_thre
  kReasonReceptacle = 2,  ///< clause 2: one rests on / in the other
  kReasonNearest = 4,     ///< clause 3: fallback to the nearest stationary item
};

/// The receptacle relation of an edge's source to its destination.
enum class EdgeRelation : std::uint8_t {
  none,
  on,        ///< src rests on dst
  in,        ///< src is inside dst
  supports,  ///< dst rests on src
  contains,  ///< dst is inside src
};

const char* to_string(EdgeRelation r) noexcept;
/// "distance+receptacle" style names of a reason set.
std::string reasons_to_string(std::uint8_t reasons);

/// What a node stands for (docs/method.md "Known movable objects").
enum class NodeType : std::uint8_t {
  stationary,     ///< a stationary item: a candidate answer, scored
  known_movable,  ///< a movable object already seen or given in the map (Object::known): context, never an answer
};

const char* to_string(NodeType t) noexcept;

/// A node: one stationary item, or one known movable object.
struct GraphNode {
  std::size_t object = 0;  ///< index into Scene::objects
  std::string id;
  std::string category;
  Vec3 center = Vec3::Zero();  ///< box centre, the point Eq. (1) measures from
  NodeType type = NodeType::stationary;
};

/// A directed edge; the graph stores (i, j) and (j, i) for every Eq. (1) pair.
struct GraphEdge {
  std::int32_t src = 0;
  std::int32_t dst = 0;
  std::uint8_t reasons = kReasonNone;  ///< EdgeReason bits
  EdgeRelation relation = EdgeRelation::none;
  float distance = 0;  ///< the pair's distance under the rule's metric (m)
  float dz = 0;        ///< vertical offset: dst centre z minus src centre z (m)
};

/// Counts of edges per reason (undirected pairs), for summaries.
struct ReasonCounts {
  std::size_t distance = 0, receptacle = 0, nearest = 0;
};

/// The graph. Edges are sorted by (dst, src), so the incoming edges of a node are contiguous
/// (what message passing aggregates over).
///
/// The stationary nodes come first (nodes 0 .. num_stationary() - 1), the known movable nodes
/// after them, so a stationary item has the same node index with or without known objects, and
/// scores (one per stationary node) index the first num_stationary() nodes.
class SceneGraph {
 public:
  SceneGraph() = default;
  /// Error(invalid) if a stationary node follows a known movable one.
  SceneGraph(std::vector<GraphNode> nodes, std::vector<GraphEdge> edges);

  std::size_t num_nodes() const noexcept { return nodes_.size(); }
  /// Stationary nodes: the items that are scored and ranked.
  std::size_t num_stationary() const noexcept { return num_stationary_; }
  /// Known movable nodes: context only.
  std::size_t num_known() const noexcept { return nodes_.size() - num_stationary_; }
  /// The graph without its known movable nodes and their edges: the stationary nodes and the
  /// edges between them, in the same order (equal to build_graph() of the same scene). A copy.
  SceneGraph stationary_part() const;
  /// Directed edges (twice the number of Eq. (1) pairs).
  std::size_t num_edges() const noexcept { return edges_.size(); }
  const std::vector<GraphNode>& nodes() const noexcept { return nodes_; }
  const std::vector<GraphEdge>& edges() const noexcept { return edges_; }
  /// Edges whose dst is `node`.
  std::span<const GraphEdge> in_edges(std::size_t node) const noexcept {
    return {edges_.data() + offsets_[node], edges_.data() + offsets_[node + 1]};
  }

  bool has_node(std::string_view object_id) const;
  const GraphNode* find_node(std::string_view object_id) const;
  /// Throws csg::Error(invalid) if the object is not a node.
  const GraphNode& get_node(std::string_view object_id) const;
  /// Node index of an object id, or -1.
  std::ptrdiff_t node_index(std::string_view object_id) const;

  bool has_edge(std::size_t src, std::size_t dst) const { return find_edge(src, dst) != nullptr; }
  const GraphEdge* find_edge(std::size_t src, std::size_t dst) const;
  /// Throws csg::Error(invalid) if there is no such edge.
  const GraphEdge& get_edge(std::size_t src, std::size_t dst) const;

  ReasonCounts reason_counts() const;

 private:
  std::vector<GraphNode> nodes_;
  std::vector<GraphEdge> edges_;
  std::vector<std::size_t> offsets_{0};
  std::unordered_map<std::string, std::size_t> index_;
  std::size_t num_stationary_ = 0;
};

}  // namespace csg
