// The search loop: lattice planning, exploration map, success / approach, termination and
// determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "csg/search/loop.hpp"
#include "csg/search/policies.hpp"
#include "test_support_search.hpp"

using namespace csg;
using namespace csg::search;
using namespace csg::search::testing;

namespace {

class StopPolicy final : public Policy {
 public:
  std::string name() const override { return "stop"; }
  Decision decide(const SearchState&) override { return Decision::stop(); }
};

// Always sends the robot to the same cell (which may be unreachable).
class FixedGoalPolicy final : public Policy {
 public:
  explicit FixedGoalPolicy(nav::Cell c) : c_(c) {}
  std::string name() const override { return "fixed"; }
  Decision decide(const SearchState&) override { return Decision::navigate(c_, "fixed", false); }

 private:
  nav::Cell c_;
};

TargetQuery query(const std::string& category) {
  TargetQuery t;
  t.request = category;
  t.category = category;
  return t;
}

Scene scene_with(const std::vector<Object>& objects) {
  Scene s;
  s.id = "t";
  s.objects = objects;
  s.reindex();
  return s;
}

}  // namespace

TEST(SearchPlanner, StraightAndTurningPlans) {
  const nav::OccupancyGrid g = open_grid(80, 80);
  const MotionModel m;
  // 1 m east of (10,10) is (30,10): four 5-cell moves.
  auto at = [&](nav::Cell goal) { return [goal](nav::Cell c) { return c == goal; }; };
  auto plan = plan_actions(g, m, GridPose{{10, 10}, 0}, at({30, 10}), g.cell_center({30, 10}), 0.0, 1'000'000);
  ASSERT_TRUE(plan);
  EXPECT_EQ(*plan, std::vector<Action>(4, Action::move_ahead));
  // 1 m north while facing east: two left turns then four moves (6 steps is the minimum: no
  // move sequence without turning reaches it).
  plan = plan_actions(g, m, GridPose{{10, 10}, 0}, at({10, 30}), g.cell_center({10, 30}), 0.0, 1'000'000);
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->size(), 6u);
  EXPECT_EQ(std::count(plan->begin(), plan->end(), Action::rotate_left), 2);
  // Already there: an empty plan.
  plan = plan_actions(g, m, GridPose{{10, 10}, 3}, at({10, 10}), g.cell_center({10, 10}), 0.0, 1000);
  ASSERT_TRUE(plan);
  EXPECT_TRUE(plan->empty());
  // Executing the plan lands on the goal.
  plan = plan_actions(g, m, GridPose{{10, 10}, 5}, at({42, 26}), g.cell_center({42, 26}), 0.0, 1'000'000);
  ASSERT_TRUE(plan);
  GridPose p{{10, 10}, 5};
  for (Action a : *plan) p = m.apply(g, p, a);
  EXPECT_EQ(p.cell, (nav::Cell{42, 26}));
}

TEST(SearchPlanner, WalledOffGoalHasNoPlan) {
  nav::OccupancyGrid g = open_grid(80, 80);
  block(g, 2.0, 0.0, 2.1, 4.0);  // a full-height wall at x = 2 m
  const auto plan = plan_actions(
      g, MotionModel{}, GridPose{{10, 10}, 0}, [](nav::Cell c) { return c.x > 50; }, Vec2(3.0, 0.5), 0.0, 1'000'000);
  EXPECT_FALSE(plan);
}

TEST(SearchExploration, MarksTheViewSectorOnly) {
  nav::OccupancyGrid g = open_grid(80, 80);
  block(g, 1.0, 1.5, 1.05, 2.5);  // a thin wall 0.5 m ahead, column 20
  ExplorationMap map(g);
  const std::size_t n = map.mark_view(GridPose{{10, 40}, 0}, SensorOptions{});
  EXPECT_GT(n, 0u);
  EXPECT_TRUE(map.seen({15, 40}));                                       // ahead, in front of the wall
  EXPECT_TRUE(map.seen({20, 40}));                                       // the wall cell itself
  EXPECT_FALSE(map.seen({25, 40}));                                      // behind the wall
  EXPECT_FALSE(map.seen({5, 40}));                                       // behind the robot
  EXPECT_FALSE(map.seen({10, 60}));                                      // 1 m to the left: outside ±45°
  EXPECT_TRUE(map.seen({18, 32}));                                       // 45° right, 0.57 m
  EXPECT_FALSE(map.seen({45, 40}));                                      // 1.75 m: beyond the visibility distance
  EXPECT_EQ(map.mark_view(GridPose{{10, 40}, 0}, SensorOptions{}), 0u);  // nothing new
  EXPECT_EQ(map.seen_count(), n);
}

TEST(SearchLoopTest, SuccessAtTheStartCostsNoStep) {
  const nav::OccupancyGrid g = open_grid(80, 80);
  const Scene truth = scene_with({movable("a", "Apple", 1.0, 2.025)});
  Simulator sim(truth, g, GridPose{{10, 40}, 0});
  SearchLoop loop(known_map(truth), g);
  StopPolicy stop;
  const SearchResult r = loop.run(sim, sim, stop, query("apple"));
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.steps, 0);
  EXPECT_EQ(r.found_id, "a");
  EXPECT_EQ(r.end, EndReason::success);
}

TEST(SearchLoopTest, ApproachesATargetSeenBeyondTheSuccessDistance) {
  // Apple 1.3 m ahead: seen (< 1.5 m) but too far (> 1.0 m). One move leaves 1.05 m, two
  // leave 0.80 m: success after exactly two MoveAhead, 0.5 m travelled, for any policy.
  const nav::OccupancyGrid g = open_grid(80, 80);
  const Scene truth = scene_with({movable("a", "Apple", 0.525 + 1.3, 2.025)});
  Simulator sim(truth, g, GridPose{{10, 40}, 0});
  SearchLoop loop(known_map(truth), g);
  StopPolicy stop;
  const SearchResult r = loop.run(sim, sim, stop, query("Apple"));
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.steps, 2);
  EXPECT_NEAR(r.path_length, 0.5, 1e-12);
  ASSERT_EQ(r.trajectory.size(), 3u);
  EXPECT_EQ(r.trajectory.back().cell, (nav::Cell{20, 40}));
}

TEST(SearchLoopTest, AddsSeenMovablesToTheKnownScene) {
  const nav::OccupancyGrid g = open_grid(80, 80);
  const Scene truth = scene_with({movable("m", "Mug", 1.2, 2.025), movable("a", "Apple", 3.5, 3.5)});
  Simulator sim(truth, g, GridPose{{10, 40}, 0});
  SearchOptions three;
  three.max_steps = 3;
  SearchLoop loop(known_map(truth), g, three);
  EXPECT_FALSE(loop.known().has_object("m"));
  RandomWalkPolicy walk;
  const SearchResult r = loop.run(sim, sim, walk, query("Apple"));
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.steps, 3);
  EXPECT_EQ(r.end, EndReason::step_limit);
  EXPECT_TRUE(loop.known().has_object("m"));
  EXPECT_GE(r.objects_added, 1u);
}

TEST(SearchLoopTest, TerminatesOnStopStuckAndStepLimit) {
  nav::OccupancyGrid g = open_grid(80, 80);
  block(g, 2.0, 0.0, 2.1, 4.0);
  const Scene truth = scene_with({movable("a", "Apple", 3.5, 2.0)});
  {
    Simulator sim(truth, g, GridPose{{10, 40}, 2});
    SearchLoop loop(known_map(truth), g);
    StopPolicy stop;
    const SearchResult r = loop.run(sim, sim, stop, query("Apple"));
    EXPECT_EQ(r.end, EndReason::policy_stop);
    EXPECT_EQ(r.steps, 0);
  }
  {
    // Behind the wall: never reachable, every decision costs no step.
    Simulator sim(truth, g, GridPose{{10, 40}, 2});
    SearchOptions o;
    o.max_idle_decisions = 5;
    SearchLoop loop(known_map(truth), g, o);
    FixedGoalPolicy fixed({60, 40});
    const SearchResult r = loop.run(sim, sim, fixed, query("Apple"));
    EXPECT_EQ(r.end, EndReason::stuck);
    EXPECT_EQ(r.decisions, 6u);
  }
  {
    Simulator sim(truth, g, GridPose{{10, 40}, 2});
    SearchOptions o;
    o.max_steps = 40;
    SearchLoop loop(known_map(truth), g, o);
    FrontierPolicy frontier;
    const SearchResult r = loop.run(sim, sim, frontier, query("Apple"));
    EXPECT_FALSE(r.success);
    EXPECT_LE(r.steps, 40);
    EXPECT_TRUE(r.end == EndReason::step_limit || r.end == EndReason::policy_stop) << to_string(r.end);
  }
}

TEST(SearchLoopTest, FrontierExplorationFindsAnObjectInAnOpenRoom) {
  const nav::OccupancyGrid g = open_grid(80, 60);  // 4 m × 3 m
  const Scene truth = scene_with({movable("a", "Apple", 3.6, 2.6)});
  Simulator sim(truth, g, GridPose{{5, 5}, 0});
  SearchLoop loop(known_map(truth), g);
  FrontierPolicy frontier;
  const SearchResult r = loop.run(sim, sim, frontier, query("Apple"));
  EXPECT_TRUE(r.success) << to_string(r.end) << " after " << r.steps;
  EXPECT_LE(r.steps, 100);
  // Every recorded pose follows from the previous one by one action.
  const MotionModel m;
  for (std::size_t k = 1; k < r.trajectory.size(); ++k) {
    const GridPose& a = r.trajectory[k - 1];
    bool ok = false;
    for (Action act : {Action::move_ahead, Action::rotate_left, Action::rotate_right})
      ok = ok || m.apply(g, a, act) == r.trajectory[k];
    EXPECT_TRUE(ok || a == r.trajectory[k]) << k;
  }
}

TEST(SearchLoopTest, DeterministicForASeed) {
  const nav::OccupancyGrid g = open_grid(80, 80);
  const Scene truth = scene_with({movable("a", "Apple", 3.5, 3.5), movable("m", "Mug", 1.0, 1.0)});
  SensorOptions noisy;
  noisy.miss_probability = 0.3;
  auto once = [&](std::uint64_t seed) {
    Simulator sim(truth, g, GridPose{{40, 40}, 0}, noisy, {}, seed);
    SearchOptions o;
    o.max_steps = 60;
    SearchLoop loop(known_map(truth), g, o);
    RandomWalkPolicy walk;
    return loop.run(sim, sim, walk, query("Apple"), seed);
  };
  const SearchResult a = once(5), b = once(5), c = once(6);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.path_length, b.path_length);
  EXPECT_EQ(a.trajectory, b.trajectory);
  EXPECT_NE(a.trajectory, c.trajectory);
}

TEST(SearchLoopTest, SameCategoryIgnoresCaseAndSeparators) {
  EXPECT_TRUE(same_category("AlarmClock", "alarm clock"));
  EXPECT_TRUE(same_category("alarm_clock", "Alarm-Clock"));
  EXPECT_FALSE(same_category("Apple", "Apples"));
  EXPECT_FALSE(same_category("", ""));
}

TEST(SearchLoopTest, KnownMapKeepsOnlyStationaryItems) {
  Scene s;
  s.id = "t";
  s.objects.push_back(furniture("table", "Table", 0, 0, 1, 1));
  s.objects.push_back(movable("bowl", "Bowl", 0.5, 0.5));
  Object lamp = furniture("lamp", "Lamp", 0.4, 0.4, 0.6, 0.6);
  lamp.parent = "bowl";  // odd but valid: a stationary item on a movable one
  lamp.relation = Relation::on;
  s.objects.push_back(lamp);
  s.reindex();
  const Scene k = known_map(s);
  ASSERT_EQ(k.objects.size(), 2u);
  EXPECT_FALSE(k.has_object("bowl"));
  EXPECT_TRUE(k.get_object("lamp").parent.empty());
  EXPECT_NO_THROW(validate(k));
}
