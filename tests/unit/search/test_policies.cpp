// The CSG-OS ranking policy with a fake scorer, visited-square suppression, and the baselines.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "csg/edge_rule.hpp"
#include "csg/search/episodes.hpp"
#include "csg/search/policies.hpp"
#include "test_support_search.hpp"

using namespace csg;
using namespace csg::search;
using namespace csg::search::testing;

namespace {

// Likelihood 1 for the items of one category, 0 for the others.
class CategoryScorer final : public ItemScorer {
 public:
  explicit CategoryScorer(std::string category) : category_(std::move(category)) {}
  std::string name() const override { return "fake"; }
  std::vector<double> score(const Scene&, const SceneGraph& graph, const TargetQuery&) const override {
    std::vector<double> p;
    for (const GraphNode& n : graph.nodes()) p.push_back(same_category(n.category, category_) ? 1.0 : 0.0);
    return p;
  }

 private:
  std::string category_;
};

// CategoryScorer's likelihoods, counting how often the items were scored.
class CountingScorer final : public ItemScorer {
 public:
  explicit CountingScorer(std::string category) : inner_(std::move(category)) {}
  std::string name() const override { return "counting"; }
  std::vector<double> score(const Scene& s, const SceneGraph& graph, const TargetQuery& t) const override {
    ++calls;
    return inner_.score(s, graph, t);
  }
  mutable std::atomic<int> calls{0};

 private:
  CategoryScorer inner_;
};

TargetQuery query(const std::string& category) {
  TargetQuery t;
  t.request = category;
  t.category = category;
  return t;
}

// A 6 m × 4 m kitchen: a table at the far right, a sofa at the far left, an apple on the table.
Scene kitchen() {
  Scene s = room_scene();
  s.objects.push_back(furniture("table", "DiningTable", 5.0, 1.5, 5.6, 2.5, 0.75));
  s.objects.push_back(furniture("sofa", "Sofa", 0.3, 0.3, 1.3, 0.9, 0.8));
  Object apple = movable("apple", "Apple", 5.3, 2.0, 0.8);
  apple.parent = "table";
  apple.relation = Relation::on;
  apple.room = "room0";
  s.objects.push_back(apple);
  for (Object& o : s.objects) o.room = "room0";
  s.reindex();
  validate(s);
  return s;
}

SearchState state_at(const Scene& known, const nav::OccupancyGrid& g, const TargetQuery& t, const ExplorationMap& e,
    nav::Cell c, Rng& rng) {
  SearchState st;
  st.known = &known;
  st.grid = &g;
  st.target = &t;
  st.pose = GridPose{c, 0};
  st.position = g.cell_center(c);
  st.explored = &e;
  st.rng = &rng;
  st.max_steps = 100;
  return st;
}

}  // namespace

TEST(SearchRanking, FirstGoalIsAtTheLikelyItemAndVisitedSquaresAreSkipped) {
  const Scene truth = kitchen();
  const nav::OccupancyGrid g = nav::OccupancyGrid::from_scene(truth);
  const Scene known = known_map(truth);
  const TargetQuery t = query("Apple");
  const ExplorationMap e(g);
  Rng rng(1);
  const nav::Cell start = *g.nearest_free(Vec2(2.0, 2.0));
  SearchState st = state_at(known, g, t, e, start, rng);

  const CategoryScorer scorer("DiningTable");
  LocalizeOptions opts;
  RankingPolicy policy(&scorer, "csg-os", opts);
  const Decision d1 = policy.decide(st);
  ASSERT_EQ(d1.kind, Decision::Kind::navigate);
  // Only the table has h >= 0.5, so M > 0 only within r = 0.75 m of its centre (5.3, 2.0):
  // the goal's square must contain such cells, i.e. lie within r + a square diagonal of it.
  const Vec2 p1 = g.cell_center(d1.goal);
  EXPECT_LT((p1 - Vec2(5.3, 2.0)).norm(), 0.75 + 1.5 * std::sqrt(2.0)) << p1.transpose();
  EXPECT_GT(p1.x(), 3.0);
  ASSERT_TRUE(policy.last());
  EXPECT_EQ(policy.last()->items.front().id, "table");

  // Once that square is visited the policy moves on to another square.
  st.visited.push_back(VisitedGoal{d1.goal, d1.tag, true});
  const Decision d2 = policy.decide(st);
  ASSERT_EQ(d2.kind, Decision::Kind::navigate);
  EXPECT_NE(d2.tag, d1.tag);
  // With every square of the map visited it falls back to frontier exploration, which first
  // looks around.
  for (const nav::Region& r : policy.last()->localization.regions)
    st.visited.push_back(VisitedGoal{r.point, RankingPolicy::square_tag(r), true});
  const Decision d3 = policy.decide(st);
  EXPECT_EQ(d3.kind, Decision::Kind::look_around);
}

TEST(SearchRanking, GoodScorerFindsTheApple) {
  const Scene truth = kitchen();
  const nav::OccupancyGrid g = nav::OccupancyGrid::from_scene(truth);
  const CategoryScorer good("DiningTable"), bad("Sofa");
  auto run = [&](const ItemScorer& scorer) {
    Simulator sim(truth, g, GridPose{*g.nearest_free(Vec2(1.5, 3.0)), 0});
    SearchLoop loop(known_map(truth), g);
    RankingPolicy policy(&scorer, scorer.name(), LocalizeOptions{});
    return loop.run(sim, sim, policy, query("Apple"));
  };
  const SearchResult r_good = run(good);
  EXPECT_TRUE(r_good.success) << to_string(r_good.end);
  EXPECT_EQ(r_good.found_id, "apple");
  const SearchResult r_bad = run(bad);
  // Misled to the sofa first, the robot needs more steps if it succeeds at all.
  if (r_bad.success) {
    EXPECT_GT(r_bad.steps, r_good.steps);
  }
  EXPECT_LE(r_bad.steps, 100);
}

TEST(SearchRandomWalk, NeverPicksAMoveTheMapBlocks) {
  nav::OccupancyGrid g = open_grid(40, 40);
  block(g, 1.1, 0.0, 2.0, 2.0);  // right next to the robot on its heading
  const Scene known;
  const TargetQuery t = query("Apple");
  const ExplorationMap e(g);
  Rng rng(3);
  SearchState st = state_at(known, g, t, e, nav::Cell{20, 20}, rng);
  RandomWalkPolicy walk;
  int moves = 0, lefts = 0;
  for (int k = 0; k < 2000; ++k) {
    const Decision d = walk.decide(st);
    ASSERT_EQ(d.kind, Decision::Kind::act);
    EXPECT_NE(d.action, Action::move_ahead);
    lefts += d.action == Action::rotate_left;
  }
  // Blocked, every draw is a turn; left and right equally likely.
  EXPECT_NEAR(lefts, 1000, 120);
  st.pose.heading = 4;  // facing the open side: about half the decisions are moves
  for (int k = 0; k < 2000; ++k) moves += walk.decide(st).action == Action::move_ahead;
  EXPECT_NEAR(moves, 1000, 120);
}

TEST(SearchFrontier, GoesToTheNearestFrontier) {
  const nav::OccupancyGrid g = open_grid(80, 40);
  ExplorationMap e(g);
  e.mark_view(GridPose{{10, 20}, 0}, SensorOptions{});
  const Scene known;
  const TargetQuery t = query("Apple");
  Rng rng(1);
  SearchState st = state_at(known, g, t, e, nav::Cell{10, 20}, rng);
  FrontierPolicy f;
  EXPECT_EQ(f.decide(st).kind, Decision::Kind::look_around);
  st.look_arounds = 1;
  const Decision d = f.decide(st);
  ASSERT_EQ(d.kind, Decision::Kind::navigate);
  // Brute force: the nearest (by path length; here the grid is open, so octile distance) free
  // unseen cell that touches a seen cell and is at least 0.3 m away.
  double best = 1e9;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 80; ++x) {
      if (e.seen({x, y})) continue;
      bool touches = e.seen({x + 1, y}) || e.seen({x - 1, y}) || e.seen({x, y + 1}) || e.seen({x, y - 1});
      if (!touches) continue;
      const int dx = std::abs(x - 10), dy = std::abs(y - 20);
      const double oct = 0.05 * (std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy));
      if (oct >= 0.3) best = std::min(best, oct);
    }
  const int dx = std::abs(d.goal.x - 10), dy = std::abs(d.goal.y - 20);
  EXPECT_NEAR(0.05 * (std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy)), best, 1e-9);
}

// The items are scored once per episode: the objects seen on the way are movable, so the scene
// state the likelihoods depend on never changes, and every later decision reuses them.
TEST(SearchRanking, ScoresOncePerEpisode) {
  const Scene truth = kitchen();
  const nav::OccupancyGrid g = nav::OccupancyGrid::from_scene(truth);
  const CountingScorer scorer("Sofa");  // misleads: the robot must decide many times
  Simulator sim(truth, g, GridPose{*g.nearest_free(Vec2(1.5, 3.0)), 0});
  SearchLoop loop(known_map(truth), g);
  RankingPolicy policy(&scorer, "csg-os", LocalizeOptions{});
  const SearchResult r = loop.run(sim, sim, policy, query("Apple"));
  EXPECT_GT(r.decisions, 2u);
  EXPECT_GT(r.objects_added, 0u);
  EXPECT_EQ(scorer.calls.load(), 1);
  ASSERT_NE(policy.localizer(), nullptr);
  EXPECT_EQ(policy.localizer()->scorer_calls(), 1u);
}
