// Known movable objects as CSG nodes: the Eq. (1) edges of a hand-worked scene, the
// stationary part equal to build_graph(), and the ground truth read on the stationary part.
#include <gtest/gtest.h>

#include <cmath>

#include "csg/edge_rule.hpp"
#include "csg/error.hpp"

namespace {

using namespace csg;

Object make(const std::string& id, Role role, Vec3 c, Vec3 size, bool known = false) {
  Object o;
  o.id = id;
  o.category = id;
  o.role = role;
  o.box = Box{c, size};
  o.position = c;
  o.known = known;
  return o;
}

void rest(Object& o, const std::string& parent, Relation r) {
  o.parent = parent;
  o.relation = r;
}

// A table and a sofa 3 m apart; a known cup and a known plate on the table, a known apple in the
// plate, a known book 2.5 m beyond the sofa, and an unknown mug on the table.
Scene hand_worked() {
  const Vec3 big(1, 1, 0.8), small(0.1, 0.1, 0.1);
  Scene s;
  s.id = "hand";
  s.objects.push_back(make("table", Role::stationary, {0, 0, 0.4}, big));
  s.objects.push_back(make("cup", Role::movable, {0.2, 0, 0.85}, small, true));
  rest(s.objects.back(), "table", Relation::on);
  s.objects.push_back(make("mug", Role::movable, {0, 0, 0.9}, small));  // not known: no node
  rest(s.objects.back(), "table", Relation::on);
  s.objects.push_back(make("sofa", Role::stationary, {3, 0, 0.4}, big));
  s.objects.push_back(make("plate", Role::movable, {0.6, 0.3, 0.85}, small, true));
  rest(s.objects.back(), "table", Relation::on);
  s.objects.push_back(make("apple", Role::movable, {0.6, 0.3, 0.9}, small, true));
  rest(s.objects.back(), "plate", Relation::in);
  s.objects.push_back(make("book", Role::movable, {5.5, 0, 0.5}, small, true));
  s.reindex();
  return s;
}

void expect_pair(const SceneGraph& g, const std::string& a, const std::string& b, std::uint8_t reasons,
    EdgeRelation rel_ab, EdgeRelation rel_ba, double dist) {
  const auto i = g.node_index(a), j = g.node_index(b);
  ASSERT_GE(i, 0) << a;
  ASSERT_GE(j, 0) << b;
  const GraphEdge* ab = g.find_edge(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
  const GraphEdge* ba = g.find_edge(static_cast<std::size_t>(j), static_cast<std::size_t>(i));
  ASSERT_TRUE(ab && ba) << a << " -- " << b;
  EXPECT_EQ(ab->reasons, reasons) << a << " -- " << b << ": " << reasons_to_string(ab->reasons);
  EXPECT_EQ(ba->reasons, reasons) << a << " -- " << b;
  EXPECT_EQ(ab->relation, rel_ab) << a << " -> " << b << ": " << to_string(ab->relation);
  EXPECT_EQ(ba->relation, rel_ba) << b << " -> " << a << ": " << to_string(ba->relation);
  EXPECT_NEAR(ab->distance, dist, 1e-5) << a << " -- " << b;
  EXPECT_FLOAT_EQ(ab->dz, -ba->dz);
}

}  // namespace

TEST(KnownGraph, HandWorkedEdgesOfEq1) {
  const Scene s = hand_worked();
  const SceneGraph g = build_graph_with_known(s);
  // Stationary nodes first (scene order), then the known movable ones; the unknown mug is absent.
  ASSERT_EQ(g.num_nodes(), 6u);
  EXPECT_EQ(g.num_stationary(), 2u);
  EXPECT_EQ(g.num_known(), 4u);
  const std::vector<std::string> ids = {"table", "sofa", "cup", "plate", "apple", "book"};
  for (std::size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(g.nodes()[i].id, ids[i]);
    EXPECT_EQ(g.nodes()[i].type, i < 2 ? NodeType::stationary : NodeType::known_movable) << ids[i];
    EXPECT_EQ(g.nodes()[i].center, s.get_object(ids[i]).box.center);
  }
  EXPECT_FALSE(g.has_node("mug"));
  EXPECT_STREQ(to_string(NodeType::known_movable), "known_movable");

  const auto N = EdgeRelation::none, on = EdgeRelation::on, in = EdgeRelation::in;
  const auto sup = EdgeRelation::supports, con = EdgeRelation::contains;
  const std::uint8_t dr = kReasonDistance | kReasonReceptacle;
  // table -- sofa: 3 m apart, neither has a neighbour within 1 m: clause (3) both ways, one pair.
  expect_pair(g, "table", "sofa", kReasonNearest, N, N, 3.0);
  // cup on the table: |(0.2, 0, 0.45)| = 0.4924 < 1, and its receptacle.
  expect_pair(g, "cup", "table", dr, on, sup, std::sqrt(0.2425));
  // plate on the table: |(0.6, 0.3, 0.45)| = 0.8078.
  expect_pair(g, "plate", "table", dr, on, sup, std::sqrt(0.6525));
  // apple in the plate on the table: the table is its supporting item (through the plate, which
  // rests *on* it), |(0.6, 0.3, 0.5)| = 0.8367.
  expect_pair(g, "apple", "table", dr, on, sup, std::sqrt(0.7));
  // book: 2.502 m from the sofa, 5.5 from the table, no parent: the nearest stationary item.
  expect_pair(g, "book", "sofa", kReasonNearest, N, N, std::sqrt(6.26));
  // Movable -- movable: clause (1) and a direct parent only.
  expect_pair(g, "cup", "plate", kReasonDistance, N, N, 0.5);                // |(0.4, 0.3, 0)|
  expect_pair(g, "cup", "apple", kReasonDistance, N, N, std::sqrt(0.2525));  // |(0.4, 0.3, 0.05)|
  expect_pair(g, "plate", "apple", dr, con, in, 0.05);                       // the apple is in it
  // Nothing else: 8 pairs, 16 directed edges (no book -- table, no movable fallback pairs).
  EXPECT_EQ(g.num_edges(), 16u);
  EXPECT_FALSE(
      g.has_edge(static_cast<std::size_t>(g.node_index("book")), static_cast<std::size_t>(g.node_index("table"))));
  EXPECT_FALSE(
      g.has_edge(static_cast<std::size_t>(g.node_index("cup")), static_cast<std::size_t>(g.node_index("sofa"))));
  // dz is destination minus source.
  EXPECT_FLOAT_EQ(
      g.get_edge(static_cast<std::size_t>(g.node_index("table")), static_cast<std::size_t>(g.node_index("cup"))).dz,
      0.45f);
}

TEST(KnownGraph, StationaryPartIsTheGraphWithoutKnownObjects) {
  Scene s = hand_worked();
  const SceneGraph with = build_graph_with_known(s);
  const SceneGraph base = build_graph(s);  // build_graph() never takes known objects
  EXPECT_EQ(base.num_known(), 0u);
  const SceneGraph part = with.stationary_part();
  ASSERT_EQ(part.num_nodes(), base.num_nodes());
  ASSERT_EQ(part.num_edges(), base.num_edges());
  for (std::size_t i = 0; i < base.num_nodes(); ++i) EXPECT_EQ(part.nodes()[i].id, base.nodes()[i].id);
  for (std::size_t k = 0; k < base.num_edges(); ++k) {
    const GraphEdge &a = part.edges()[k], &b = base.edges()[k];
    EXPECT_EQ(a.src, b.src);
    EXPECT_EQ(a.dst, b.dst);
    EXPECT_EQ(a.reasons, b.reasons);
    EXPECT_EQ(a.relation, b.relation);
    EXPECT_EQ(a.distance, b.distance);
    EXPECT_EQ(a.dz, b.dz);
  }
  // A scene with no known object: the same graph as build_graph().
  for (Object& o : s.objects) o.known = false;
  const SceneGraph none = build_graph_with_known(s);
  EXPECT_EQ(none.num_nodes(), base.num_nodes());
  EXPECT_EQ(none.num_edges(), base.num_edges());
  EXPECT_EQ(none.num_known(), 0u);
}

TEST(KnownGraph, GroundTruthReadsTheStationaryPart) {
  const Scene s = hand_worked();
  const SceneGraph with = build_graph_with_known(s);
  const SceneGraph base = build_graph(s);
  const auto mug = static_cast<std::size_t>(s.object_index("mug"));
  const TargetLinks a = ground_truth_links(s, with, mug);
  const TargetLinks b = ground_truth_links(s, base, mug);
  EXPECT_EQ(a.reasons.size(), 2u);
  EXPECT_EQ(a.reasons, b.reasons);
  const auto all_a = ground_truth_all(s, with), all_b = ground_truth_all(s, base);
  ASSERT_EQ(all_a.size(), all_b.size());
  for (std::size_t k = 0; k < all_a.size(); ++k) EXPECT_EQ(all_a[k].reasons, all_b[k].reasons);
}

TEST(KnownGraph, StationaryNodesMustComeFirst) {
  std::vector<GraphNode> nodes(2);
  nodes[0].id = "cup";
  nodes[0].type = NodeType::known_movable;
  nodes[1].id = "table";
  EXPECT_THROW(SceneGraph(nodes, {}), Error);
}

TEST(KnownGraph, EdgeLimitCountsTheKnownEdges) {
  const Scene s = hand_worked();
  Limits lim;
  lim.max_edges = 4;  // the stationary part has 2 directed edges, the known objects add 14
  EXPECT_NO_THROW(build_graph(s, {}, lim));
  try {
    build_graph_with_known(s, {}, lim);
    FAIL() << "the known edges must count against max_edges";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::limit);
  }
}
