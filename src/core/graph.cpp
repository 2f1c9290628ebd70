#include "csg/graph.hpp"

#include <algorithm>

#include "csg/error.hpp"

namespace csg {

const char* to_string(EdgeRelation r) noexcept {
  switch (r) {
    case EdgeRelation::on: return "on";
    case EdgeRelation::in: return "in";
    case EdgeRelation::supports: return "supports";
    case EdgeRelation::contains: return "contains";
    case EdgeRelation::none: break;
  }
  return "none";
}

const char* to_string(NodeType t) noexcept { return t == NodeType::known_movable ? "known_movable" : "stationary"; }

std::string reasons_to_string(std::uint8_t reasons) {
  std::string s;
  auto add = [&](std::uint8_t bit, const char* name) {
    if (!(reasons & bit)) return;
    if (!s.empty()) s += '+';
    s += name;
  };
  add(kReasonDistance, "distance");
  add(kReasonReceptacle, "receptacle");
  add(kReasonNearest, "nearest");
  return s.empty() ? "none" : s;
}

SceneGraph::SceneGraph(std::vector<GraphNode> nodes, std::vector<GraphEdge> edges)
    : nodes_(std::move(nodes)), edges_(std::move(edges)) {
  while (num_stationary_ < nodes_.size() && nodes_[num_stationary_].type == NodeType::stationary) ++num_stationary_;
  for (std::size_t i = num_stationary_; i < nodes_.size(); ++i)
    if (nodes_[i].type == NodeType::stationary)
      throw Error(ErrorCode::invalid, "", "nodes",
          "stationary item '" + nodes_[i].id + "' follows a known movable node; stationary nodes come first");
  std::sort(edges_.begin(), edges_.end(),
      [](const GraphEdge& a, const GraphEdge& b) { return a.dst != b.dst ? a.dst < b.dst : a.src < b.src; });
  offsets_.assign(nodes_.size() + 1, 0);
  for (const GraphEdge& e : edges_) ++offsets_[static_cast<std::size_t>(e.dst) + 1];
  for (std::size_t i = 0; i < nodes_.size(); ++i) offsets_[i + 1] += offsets_[i];
  index_.reserve(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) index_.emplace(nodes_[i].id, i);
}

SceneGraph SceneGraph::stationary_part() const {
  if (num_known() == 0) return *this;
  std::vector<GraphNode> nodes(nodes_.begin(), nodes_.begin() + static_cast<std::ptrdiff_t>(num_stationary_));
  std::vector<GraphEdge> edges;
  edges.reserve(edges_.size());
  const auto s = static_cast<std::int32_t>(num_stationary_);
  for (const GraphEdge& e : edges_)
    if (e.src < s && e.dst < s) edges.push_back(e);
  return SceneGraph(std::move(nodes), std::move(edges));
}

std::ptrdiff_t SceneGraph::node_index(std::string_view object_id) const {
  const auto it = index_.find(std::string(object_id));
  return it == index_.end() ? -1 : static_cast<std::ptrdiff_t>(it->second);
}

bool SceneGraph::has_node(std::string_view object_id) const { return node_index(object_id) >= 0; }

const GraphNode* SceneGraph::find_node(std::string_view object_id) const {
  const auto i = node_index(object_id);
  return i < 0 ? nullptr : &nodes_[static_cast<std::size_t>(i)];
}

const GraphNode& SceneGraph::get_node(std::string_view object_id) const {
  if (const GraphNode* n = find_node(object_id)) return *n;
  throw Error(ErrorCode::invalid, "", "node", "'" + std::string(object_id) + "' is not a node of the graph");
}

const GraphEdge* SceneGraph::find_edge(std::size_t src, std::size_t dst) const {
  if (dst >= nodes_.size()) return nullptr;
  const auto in = in_edges(dst);
  const auto it = std::lower_bound(in.begin(), in.end(), static_cast<std::int32_t>(src),
      [](const GraphEdge& e, std::int32_t s) { return e.src < s; });
  return (it != in.end() && it->src == static_cast<std::int32_t>(src)) ? &*it : nullptr;
}

const GraphEdge& SceneGraph::get_edge(std::size_t src, std::size_t dst) const {
  if (const GraphEdge* e = find_edge(src, dst)) return *e;
  throw Error(ErrorCode::invalid, "", "edge",
      "no edge " + std::to_string(src) + " -> " + std::to_string(dst) + " in the graph");
}

ReasonCounts SceneGraph::reason_counts() const {
  ReasonCounts c;
  for (const GraphEdge& e : edges_) {
    if (e.src > e.dst) continue;  // count each undirected pair once
    c.distance += (e.reasons & kReasonDistance) != 0;
    c.receptacle += (e.reasons & kReasonReceptacle) != 0;
    c.nearest += (e.reasons & kReasonNearest) != 0;
  }
  return c;
}

}  // namespace csg
