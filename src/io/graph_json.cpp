#include "csg/io/graph_json.hpp"

namespace csg::io {

namespace {
ordered_json reason_list(std::uint8_t r) {
  ordered_json a = ordered_json::array();
  if (r & kReasonDistance) a.push_back("distance");
  if (r & kReasonReceptacle) a.push_back("receptacle");
  if (r & kReasonNearest) a.push_back("nearest");
  return a;
}
}  // namespace

ordered_json edge_rule_to_json(const EdgeRuleOptions& rule) {
  return {{"d_thre", rule.d_thre}, {"metric", to_string(rule.metric)}, {"nearest_fallback", rule.nearest_fallback}};
}

ordered_json graph_to_json(const Scene& scene, const SceneGraph& graph, const std::vector<TargetLinks>& targets,
    const EdgeRuleOptions& rule, const Limits& limits) {
  // An ordered_json object of an edge (5-6 members, a reason array) takes about 700 bytes.
  constexpr double kBytesPerEdge = 700.0;
  const double need = kBytesPerEdge * static_cast<double>(graph.num_edges() / 2);
  if (need > static_cast<double>(limits.max_work_bytes))
    throw Error(ErrorCode::limit, scene.id, "edges",
        "the graph's " + std::to_string(graph.num_edges() / 2) + " edges need about " +
            std::to_string(static_cast<long long>(need / (1 << 20))) + " MiB as JSON, more than max_work_bytes (" +
            std::to_string(limits.max_work_bytes >> 20) + " MiB); items this close together (" +
            std::to_string(graph.num_nodes()) + " stationary items) make every pair an edge");
  ordered_json doc;
  doc["header"] = {{"format", kGraphFormat}, {"version", kGraphFormatVersion}};
  doc["scene"] = scene.id;
  doc["edge_rule"] = edge_rule_to_json(rule);
  ordered_json nodes = ordered_json::array();
  for (const GraphNode& n : graph.nodes()) {
    ordered_json j = {{"id", n.id}, {"category", n.category}, {"center", to_json_array(n.center)}};
    if (n.type == NodeType::known_movable) j["type"] = "known_movable";
    nodes.push_back(std::move(j));
  }
  doc["nodes"] = std::move(nodes);
  ordered_json edges = ordered_json::array();
  for (const GraphEdge& e : graph.edges()) {
    if (e.src > e.dst) continue;
    ordered_json j = {
        {"src", e.src}, {"dst", e.dst}, {"reasons", reason_list(e.reasons)}, {"distance", e.distance}, {"dz", e.dz}};
    if (e.relation != EdgeRelation::none) j["relation"] = to_string(e.relation);
    edges.push_back(std::move(j));
  }
  doc["edges"] = std::move(edges);
  ordered_json tj = ordered_json::array();
  for (const TargetLinks& t : targets) {
    const Object& o = scene.objects[t.target];
    ordered_json links = ordered_json::array();
    for (std::size_t i = 0; i < t.reasons.size(); ++i)
      if (t.reasons[i]) links.push_back({{"node", i}, {"reasons", reason_list(t.reasons[i])}});
    tj.push_back({{"id", o.id}, {"category", o.category}, {"links", std::move(links)}});
  }
  doc["targets"] = std::move(tj);
  return doc;
}

}  // namespace csg::io
