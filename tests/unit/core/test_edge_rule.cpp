// Eq. (1) against an independent O(N^2) implementation on random scenes, and hand-worked
// cases for each of its three clauses.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "csg/edge_rule.hpp"
#include "csg/error.hpp"
#include "csg/room_kind.hpp"

namespace {

using namespace csg;

Object make(const std::string& id, Role role, Vec3 c, Vec3 size = Vec3(0.2, 0.2, 0.2)) {
  Object o;
  o.id = id;
  o.category = "thing";
  o.role = role;
  o.box = Box{c, size};
  o.position = c;
  return o;
}

Scene scene_of(std::vector<Object> objs) {
  Scene s;
  s.id = "test";
  s.objects = std::move(objs);
  s.reindex();
  return s;
}

double brute_distance(const Box& a, const Box& b, DistanceMetric m) {
  // Written out per axis rather than through Box helpers, to be independent of them.
  if (m == DistanceMetric::center_3d) {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += (a.center[k] - b.center[k]) * (a.center[k] - b.center[k]);
    return std::sqrt(s);
  }
  if (m == DistanceMetric::center_floor) {
    double s = 0;
    for (int k = 0; k < 2; ++k) s += (a.center[k] - b.center[k]) * (a.center[k] - b.center[k]);
    return std::sqrt(s);
  }
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double lo = std::max(a.center[k] - a.size[k] / 2, b.center[k] - b.size[k] / 2);
    const double hi = std::min(a.center[k] + a.size[k] / 2, b.center[k] + b.size[k] / 2);
    const double gap = std::max(0.0, lo - hi);
    s += gap * gap;
  }
  return std::sqrt(s);
}

// Brute-force Eq. (1): map (i, j) node pair (i < j) -> reasons.
std::map<std::pair<int, int>, int> brute_edges(const Scene& s, const EdgeRuleOptions& o) {
  std::vector<std::size_t> nodes;
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].role == Role::stationary) nodes.push_back(i);
  const int n = static_cast<int>(nodes.size());
  std::map<std::pair<int, int>, int> e;
  std::vector<bool> has(n, false);
  auto node_of_id = [&](const std::string& id) {
    for (int k = 0; k < n; ++k)
      if (s.objects[nodes[k]].id == id) return k;
    return -1;
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      int r = 0;
      if (brute_distance(s.objects[nodes[i]].box, s.objects[nodes[j]].box, o.metric) < o.d_thre) r |= kReasonDistance;
      if (node_of_id(s.objects[nodes[i]].parent) == j || node_of_id(s.objects[nodes[j]].parent) == i)
        r |= kReasonReceptacle;
      if (r) {
        has[i] = true;
        e[{std::min(i, j), std::max(i, j)}] |= r;
      }
    }
  for (int i = 0; i < n && o.nearest_fallback; ++i) {
    if (has[i]) continue;
    int best = -1;
    double bd = 1e300;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double d = brute_distance(s.objects[nodes[i]].box, s.objects[nodes[j]].box, o.metric);
      if (d < bd) {
        bd = d;
        best = j;
      }
    }
    if (best >= 0) e[{std::min(i, best), std::max(i, best)}] |= kReasonNearest;
  }
  return e;
}

Scene random_scene(std::mt19937& rng, int n, double extent, bool parents) {
  std::uniform_real_distribution<double> pos(0, extent), size(0.05, 1.5), z(0, 2);
  std::vector<Object> objs;
  for (int i = 0; i < n; ++i) {
    objs.push_back(make("o" + std::to_string(i), (i % 4 == 3) ? Role::movable : Role::stationary,
        Vec3(pos(rng), pos(rng), z(rng)), Vec3(size(rng), size(rng), size(rng))));
  }
  if (parents) {
    // Stationary-on-stationary parents pointing to lower indices (never a cycle).
    std::uniform_int_distribution<int> pick(0, 9);
    for (int i = 1; i < n; ++i) {
      if (objs[i].role != Role::stationary || pick(rng) != 0) continue;
      const int p = std::uniform_int_distribution<int>(0, i - 1)(rng);
      if (objs[p].role != Role::stationary) continue;
      objs[i].parent = objs[p].id;
      objs[i].relation = Relation::on;
    }
  }
  return scene_of(std::move(objs));
}

TEST(EdgeRule, MatchesBruteForceOnRandomScenes) {
  std::mt19937 rng(1234);
  const DistanceMetric metrics[] = {DistanceMetric::center_3d, DistanceMetric::center_floor, DistanceMetric::box_gap};
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 2 + trial * 3;
    const double extent = (trial % 3 == 0) ? 3.0 : (trial % 3 == 1 ? 10.0 : 40.0);  // dense .. sparse
    const Scene s = random_scene(rng, n, extent, trial % 2 == 0);
    for (DistanceMetric m : metrics) {
      EdgeRuleOptions o;
      o.metric = m;
      o.d_thre = (trial % 5 == 0) ? 0.5 : 1.0;
      o.nearest_fallback = trial % 7 != 0;
      const SceneGraph g = build_graph(s, o);
      const auto expect = brute_edges(s, o);
      ASSERT_EQ(g.num_edges(), 2 * expect.size()) << "trial " << trial << " metric " << to_string(m);
      for (const auto& [ij, r] : expect) {
        const GraphEdge* e = g.find_edge(static_cast<std::size_t>(ij.first), static_cast<std::size_t>(ij.second));
        const GraphEdge* back = g.find_edge(static_cast<std::size_t>(ij.second), static_cast<std::size_t>(ij.first));
        ASSERT_TRUE(e && back) << "missing edge " << ij.first << "-" << ij.second << " trial " << trial;
        EXPECT_EQ(e->reasons, r) << "trial " << trial << " " << ij.first << "-" << ij.second;
        EXPECT_EQ(back->reasons, r);
      }
    }
  }
}

TEST(EdgeRule, GroundTruthMatchesBruteForce) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 40; ++trial) {
    const Scene s = random_scene(rng, 5 + trial * 2, trial % 2 ? 4.0 : 20.0, false);
    EdgeRuleOptions o;
    o.metric = trial % 3 == 0 ? DistanceMetric::box_gap : DistanceMetric::center_3d;
    const SceneGraph g = build_graph(s, o);
    for (const TargetLinks& t : ground_truth_all(s, g, o)) {
      const Box& tb = s.objects[t.target].box;
      std::vector<std::uint8_t> expect(g.num_nodes(), 0);
      bool any = false;
      for (std::size_t j = 0; j < g.num_nodes(); ++j)
        if (brute_distance(tb, s.objects[g.nodes()[j].object].box, o.metric) < o.d_thre) {
          expect[j] |= kReasonDistance;
          any = true;
        }
      if (!any) {
        std::size_t best = 0;
        double bd = 1e300;
        for (std::size_t j = 0; j < g.num_nodes(); ++j) {
          const double d = brute_distance(tb, s.objects[g.nodes()[j].object].box, o.metric);
          if (d < bd) {
            bd = d;
            best = j;
          }
        }
        if (g.num_nodes()) expect[best] |= kReasonNearest;
      }
      ASSERT_EQ(t.reasons, expect) << "trial " << trial << " target " << s.objects[t.target].id;
    }
  }
}

// Hand-worked: three stationary items on a line at x = 0, 0.9, 5 (3-D centres, d = 1).
// Clause (1): 0-1 are 0.9 m apart -> edge. Item 2 is 4.1 m from item 1 and has no receptacle,
// so clause (3) links it to its nearest item, 1.
TEST(EdgeRule, HandWorkedDistanceAndNearest) {
  const Scene s = scene_of({make("a", Role::stationary, {0, 0, 0}), make("b", Role::stationary, {0.9, 0, 0}),
      make("c", Role::stationary, {5, 0, 0})});
  const SceneGraph g = build_graph(s);
  ASSERT_EQ(g.num_edges(), 4u);
  EXPECT_EQ(g.get_edge(0, 1).reasons, kReasonDistance);
  EXPECT_NEAR(g.get_edge(0, 1).distance, 0.9, 1e-6);
  EXPECT_EQ(g.get_edge(2, 1).reasons, kReasonNearest);
  EXPECT_NEAR(g.get_edge(1, 2).distance, 4.1, 1e-6);
  EXPECT_FALSE(g.has_edge(0, 2));
  // Without the fallback, c is isolated.
  EdgeRuleOptions o;
  o.nearest_fallback = false;
  EXPECT_EQ(build_graph(s, o).num_edges(), 2u);
  // Exactly d_thre apart is not "< d_thre".
  const Scene s2 = scene_of({make("a", Role::stationary, {0, 0, 0}), make("b", Role::stationary, {1.0, 0, 0})});
  EXPECT_EQ(build_graph(s2).get_edge(0, 1).reasons, kReasonNearest);
}

// Hand-worked clause (2): a TV 3 m above a stand (far in 3-D) but resting on it.
TEST(EdgeRule, HandWorkedReceptacle) {
  Object stand = make("stand", Role::stationary, {0, 0, 0.3});
  Object tv = make("tv", Role::stationary, {0, 0, 3.3});
  tv.parent = "stand";
  tv.relation = Relation::on;
  Object far = make("far", Role::stationary, {10, 0, 0});
  const Scene s = scene_of({stand, tv, far});
  const SceneGraph g = build_graph(s);
  const GraphEdge& e = g.get_edge(1, 0);
  EXPECT_EQ(e.reasons, kReasonReceptacle);
  EXPECT_EQ(e.relation, EdgeRelation::on);
  EXPECT_EQ(g.get_edge(0, 1).relation, EdgeRelation::supports);
  EXPECT_NEAR(e.dz, -3.0, 1e-6);
  // "far" has nothing within 1 m: nearest is the stand (10 m) rather than the TV (~10.4 m).
  EXPECT_EQ(g.get_edge(2, 0).reasons, kReasonNearest);
  EXPECT_FALSE(g.has_edge(2, 1));
}

// Ground truth for a target: an apple in a bowl (movable) on a counter links to the counter by
// clause (2) through the bowl; a remote far from everything falls back to the nearest item.
TEST(EdgeRule, HandWorkedTargetLinks) {
  Object counter = make("counter", Role::stationary, {0, 0, 0.9}, {2, 0.6, 0.05});
  Object sofa = make("sofa", Role::stationary, {6, 0, 0.4});
  Object bowl = make("bowl", Role::movable, {0.5, 0, 0.95});
  bowl.parent = "counter";
  bowl.relation = Relation::on;
  Object apple = make("apple", Role::movable, {0.5, 0, 1.0});
  apple.parent = "bowl";
  apple.relation = Relation::in;
  Object remote = make("remote", Role::movable, {3.5, 3, 0.5});
  const Scene s = scene_of({counter, sofa, bowl, apple, remote});
  EdgeRuleOptions o;
  o.d_thre = 0.3;  // so the apple is linked only through its receptacle chain
  const SceneGraph g = build_graph(s, o);
  const TargetLinks a = ground_truth_links(s, g, 3, o);
  EXPECT_EQ(a.reasons[0], kReasonReceptacle);
  EXPECT_EQ(a.reasons[1], 0);
  // remote: distances to counter sqrt(3.5^2+9+0.16)=4.63, to sofa sqrt(6.25+9+0.01)=3.91.
  const TargetLinks r = ground_truth_links(s, g, 4, o);
  EXPECT_EQ(r.reasons[0], 0);
  EXPECT_EQ(r.reasons[1], kReasonNearest);
  EXPECT_EQ(r.num_linked(), 1u);
}

TEST(EdgeRule, BoxGapMetricUsesExtents) {
  // Two 3 m wide counters whose centres are 3.5 m apart but whose boxes are 0.5 m apart.
  const Scene s = scene_of({make("a", Role::stationary, {0, 0, 0.45}, {3, 0.6, 0.9}),
      make("b", Role::stationary, {3.5, 0, 0.45}, {3, 0.6, 0.9})});
  EdgeRuleOptions o;
  o.metric = DistanceMetric::box_gap;
  o.nearest_fallback = false;
  const SceneGraph g = build_graph(s, o);
  ASSERT_TRUE(g.has_edge(0, 1));
  EXPECT_NEAR(g.get_edge(0, 1).distance, 0.5, 1e-6);
  o.metric = DistanceMetric::center_3d;
  EXPECT_EQ(build_graph(s, o).num_edges(), 0u);
}

TEST(EdgeRule, LookupTriad) {
  const Scene s = scene_of({make("a", Role::stationary, {0, 0, 0}), make("m", Role::movable, {0.1, 0, 0})});
  const SceneGraph g = build_graph(s);
  EXPECT_TRUE(g.has_node("a"));
  EXPECT_FALSE(g.has_node("m"));  // movable objects are not nodes
  EXPECT_EQ(g.find_node("m"), nullptr);
  EXPECT_THROW(g.get_node("m"), csg::Error);
  EXPECT_EQ(g.get_node("a").object, 0u);
  EXPECT_THROW(g.get_edge(0, 0), csg::Error);
}

TEST(EdgeRule, EdgeLimitIsAnError) {
  std::vector<Object> objs;
  for (int i = 0; i < 30; ++i) objs.push_back(make("o" + std::to_string(i), Role::stationary, {0.01 * i, 0, 0}));
  const Scene s = scene_of(objs);
  Limits lim;
  lim.max_edges = 100;  // 30 items all within 1 m: 870 directed edges
  try {
    build_graph(s, {}, lim);
    FAIL() << "expected a limit error";
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::limit);
    EXPECT_NE(std::string(e.what()).find("edges"), std::string::npos);
  }
}

TEST(EdgeRule, StaleIndexIsAnError) {
  Scene s = scene_of({make("a", Role::stationary, {0, 0, 0})});
  s.objects.insert(s.objects.begin(), make("b", Role::stationary, {1, 0, 0}));  // no reindex()
  EXPECT_THROW(build_graph(s), csg::Error);
  s.reindex();
  EXPECT_EQ(build_graph(s).num_nodes(), 2u);
}

TEST(EdgeRule, EmptyAndSingleItemScenes) {
  EXPECT_EQ(build_graph(scene_of({})).num_nodes(), 0u);
  const Scene one = scene_of({make("a", Role::stationary, {0, 0, 0}), make("m", Role::movable, {5, 0, 0})});
  const SceneGraph g = build_graph(one);
  EXPECT_EQ(g.num_edges(), 0u);
  const auto gt = ground_truth_all(one, g);
  ASSERT_EQ(gt.size(), 1u);
  EXPECT_EQ(gt[0].reasons[0], kReasonNearest);
}

}  // namespace

TEST(RoomKind, NamesOfRoomsBecomeKinds) {
  using csg::room_kind;
  EXPECT_EQ(csg::room_kinds().size(), 19u);
  EXPECT_EQ(room_kind("LivingRoom"), "living_room");
  EXPECT_EQ(room_kind("living_room_0"), "living_room");
  EXPECT_EQ(room_kind("Living room / Lounge"), "living_room");
  EXPECT_EQ(room_kind("bedroom_2"), "bedroom");
  EXPECT_EQ(room_kind("Bedroom / Hotel"), "bedroom");
  EXPECT_EQ(room_kind("laundry"), "utility_room");
  EXPECT_EQ(room_kind("Laundry Room"), "utility_room");
  EXPECT_EQ(room_kind("hallway"), "corridor");
  EXPECT_EQ(room_kind("foyer"), "lobby");
  EXPECT_EQ(room_kind("childs_room_0"), "childs_room");
  EXPECT_EQ(room_kind("nursery"), "childs_room");
  EXPECT_EQ(room_kind("Storage/Basement/Garage"), "storage_room");
  EXPECT_EQ(room_kind("Misc / Garage"), "garage");  // the first known name
  EXPECT_EQ(room_kind("unknown"), "");
  EXPECT_EQ(room_kind(""), "");
  EXPECT_EQ(csg::room_kind_index("garden"), 18);
  EXPECT_EQ(csg::room_kind_index("attic"), -1);  // a name of storage_room, not a kind
}
