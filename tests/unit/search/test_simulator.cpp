// Simulator: motion rules, field of view, visibility distance, line of sight, closed
// receptacles, miss probability and seeding.
#include <gtest/gtest.h>

#include <cmath>

#include "csg/search/simulator.hpp"
#include "test_support_search.hpp"

using namespace csg;
using namespace csg::search;
using namespace csg::search::testing;

namespace {

// Robot at cell (10, 40): centre (0.525, 2.025), facing +x.
const GridPose kRobot{{10, 40}, 0};

Scene one_object(double x, double y) {
  Scene s;
  s.id = "t";
  s.objects.push_back(movable("a", "Apple", x, y));
  s.reindex();
  return s;
}

bool sees(const Scene& s, const nav::OccupancyGrid& g, const GridPose& pose, bool fov = true) {
  const Visibility vis(s, g);
  return vis.visible(pose, static_cast<std::size_t>(s.object_index("a")), SensorOptions{}, fov);
}

}  // namespace

TEST(SearchMotion, MoveAheadOffsetsAndRotations) {
  const MotionModel m;
  // 0.25 m / 0.05 m = 5 cells on an axis; 0.25 / (0.05·√2) = 3.54 -> 4 cells each way on a diagonal.
  EXPECT_EQ(m.offset(0.05, 0), (nav::Cell{5, 0}));
  EXPECT_EQ(m.offset(0.05, 2), (nav::Cell{0, 5}));
  EXPECT_EQ(m.offset(0.05, 4), (nav::Cell{-5, 0}));
  EXPECT_EQ(m.offset(0.05, 1), (nav::Cell{4, 4}));
  EXPECT_EQ(m.offset(0.05, 7), (nav::Cell{4, -4}));
  const nav::OccupancyGrid g = open_grid(60, 60);
  bool moved = false;
  GridPose p = m.apply(g, GridPose{{20, 20}, 0}, Action::move_ahead, &moved);
  EXPECT_TRUE(moved);
  EXPECT_EQ(p, (GridPose{{25, 20}, 0}));
  p = m.apply(g, p, Action::rotate_left, &moved);
  EXPECT_FALSE(moved);
  EXPECT_EQ(p, (GridPose{{25, 20}, 1}));
  p = m.apply(g, p, Action::move_ahead);
  EXPECT_EQ(p.cell, (nav::Cell{29, 24}));
  p = m.apply(g, p, Action::rotate_right);
  p = m.apply(g, p, Action::rotate_right);
  EXPECT_EQ(p.heading, 7);
  EXPECT_NEAR(heading_yaw(1), M_PI / 4, 1e-12);
  EXPECT_EQ(yaw_heading(-M_PI / 2), 6);
  EXPECT_EQ(yaw_heading(3 * M_PI), 4);
}

TEST(SearchMotion, BlockedMoveStaysAndStillCountsAsAStep) {
  nav::OccupancyGrid g = open_grid(60, 60);
  g.set_free({23, 20}, false);  // on the segment from (20,20) to (25,20)
  const Scene empty;
  Simulator sim(empty, g, GridPose{{20, 20}, 0});
  EXPECT_FALSE(sim.execute(Action::move_ahead));
  EXPECT_EQ(sim.grid_pose().cell, (nav::Cell{20, 20}));
  // Facing away, the move is clear.
  sim.execute(Action::rotate_left);
  sim.execute(Action::rotate_left);
  EXPECT_TRUE(sim.execute(Action::move_ahead));
  EXPECT_EQ(sim.grid_pose().cell, (nav::Cell{20, 25}));
  // A diagonal move whose segment clips a blocked cell is blocked too: from (20,25) heading 1
  // the segment to (24,29) passes through (22,27).
  g.set_free({22, 27}, false);
  Simulator sim2(empty, g, GridPose{{20, 25}, 1});
  EXPECT_FALSE(sim2.execute(Action::move_ahead));
}

TEST(SearchVisibility, FieldOfViewBoundaries) {
  const nav::OccupancyGrid g = open_grid(80, 80);
  // Robot in the middle of the 4 m × 4 m grid: cell (40, 40), centre (2.025, 2.025), facing +x.
  const GridPose robot{{40, 40}, 0};
  const Vec2 r(2.025, 2.025);
  // 1 m straight ahead.
  EXPECT_TRUE(sees(one_object(r.x() + 1.0, r.y()), g, robot));
  // 1 m at 44° and 46° off the heading (±45° is the half field of view).
  for (const double deg : {44.0, -44.0}) {
    const double a = deg * M_PI / 180;
    EXPECT_TRUE(sees(one_object(r.x() + std::cos(a), r.y() + std::sin(a)), g, robot)) << deg;
  }
  for (const double deg : {46.0, -46.0, 90.0, 180.0}) {
    const double a = deg * M_PI / 180;
    const Scene s = one_object(r.x() + std::cos(a), r.y() + std::sin(a));
    EXPECT_FALSE(sees(s, g, robot)) << deg;
    EXPECT_TRUE(sees(s, g, robot, /*fov=*/false)) << deg;
  }
  // Facing +y (heading 2), the object at 90° is straight ahead.
  EXPECT_TRUE(sees(one_object(r.x(), r.y() + 1.0), g, GridPose{robot.cell, 2}));
}

TEST(SearchVisibility, VisibilityDistance) {
  const nav::OccupancyGrid g = open_grid(80, 80);
  const Vec2 r(0.525, 2.025);
  EXPECT_TRUE(sees(one_object(r.x() + 1.49, r.y()), g, kRobot));
  EXPECT_FALSE(sees(one_object(r.x() + 1.51, r.y()), g, kRobot));
  const Scene s = one_object(r.x() + 1.2, r.y());
  const Visibility vis(s, g);
  SensorOptions near;
  near.visibility = 1.0;
  EXPECT_FALSE(vis.visible(kRobot, 0, near));
  EXPECT_TRUE(vis.detectable_from(kRobot.cell, 0, 1.5));
  EXPECT_FALSE(vis.detectable_from(kRobot.cell, 0, 1.0));
}

TEST(SearchVisibility, ObstaclesBlockButTheSupportingItemDoesNot) {
  nav::OccupancyGrid g = open_grid(80, 80);
  // A table under the apple at 1.2 m ahead: footprint [1.5, 1.9] × [1.8, 2.3].
  block(g, 1.5, 1.8, 1.9, 2.3);
  Scene s;
  s.id = "t";
  s.objects.push_back(furniture("table", "DiningTable", 1.5, 1.8, 1.9, 2.3));
  Object apple = movable("a", "Apple", 1.8, 2.025);
  apple.parent = "table";
  apple.relation = Relation::on;
  s.objects.push_back(apple);
  s.reindex();
  EXPECT_TRUE(sees(s, g, kRobot));
  // An item the apple does not rest on, between the robot and the table, blocks.
  s.objects.push_back(furniture("box", "Box", 1.0, 1.9, 1.1, 2.2));
  s.reindex();
  block(g, 1.0, 1.9, 1.1, 2.2);
  EXPECT_FALSE(sees(s, g, kRobot));
  // A cell outside the room (raw obstacle from the room border) blocks too.
  nav::OccupancyGrid g2 = open_grid(80, 80);
  g2.set_obstacle({20, 40}, true);
  EXPECT_FALSE(sees(one_object(1.525, 2.025), g2, kRobot));
  // An inflated-only (non-free but not obstacle) cell does not block sight.
  nav::OccupancyGrid g3 = open_grid(80, 80);
  g3.set_free({20, 40}, false);
  EXPECT_TRUE(sees(one_object(1.525, 2.025), g3, kRobot));
}

TEST(SearchVisibility, ItemsUnderTheObjectDoNotBlock) {
  // An apple on a counter top slab (not a floor obstacle) above a base cabinet (an obstacle):
  // the cabinet contains the apple's floor point, so it does not block.
  nav::OccupancyGrid g = open_grid(80, 80);
  block(g, 1.4, 1.7, 2.0, 2.4);
  Scene s;
  s.id = "t";
  s.objects.push_back(furniture("cab", "Cabinet", 1.4, 1.7, 2.0, 2.4));
  Object top = furniture("top", "CounterTop", 1.4, 1.7, 2.0, 2.4);
  top.box.center.z() = 0.9;
  top.box.size.z() = 0.05;
  s.objects.push_back(top);
  Object apple = movable("a", "Apple", 1.8, 2.025);
  apple.parent = "top";
  apple.relation = Relation::on;
  s.objects.push_back(apple);
  s.reindex();
  EXPECT_TRUE(sees(s, g, kRobot));
}

TEST(SearchVisibility, ClosedReceptaclesHide) {
  const nav::OccupancyGrid g = open_grid(80, 80);
  auto scene = [](bool openable, bool open, Relation rel, bool nested) {
    Scene s;
    s.id = "t";
    Object fridge = furniture("fridge", "Fridge", 1.2, 1.8, 1.6, 2.3, 1.8);
    fridge.openable = openable;
    fridge.is_open = open;
    s.objects.push_back(fridge);
    if (nested) {
      Object bowl = movable("bowl", "Bowl", 1.4, 2.025);
      bowl.parent = "fridge";
      bowl.relation = rel;
      s.objects.push_back(bowl);
    }
    Object apple = movable("a", "Apple", 1.4, 2.025);
    apple.parent = nested ? "bowl" : "fridge";
    apple.relation = nested ? Relation::in : rel;
    s.objects.push_back(apple);
    s.reindex();
    return s;
  };
  EXPECT_FALSE(sees(scene(true, false, Relation::in, false), g, kRobot));
  EXPECT_TRUE(sees(scene(true, true, Relation::in, false), g, kRobot));
  EXPECT_TRUE(sees(scene(true, false, Relation::on, false), g, kRobot));   // on top of a closed fridge
  EXPECT_TRUE(sees(scene(false, false, Relation::in, false), g, kRobot));  // in a shelf that cannot close
  EXPECT_FALSE(sees(scene(true, false, Relation::in, true), g, kRobot));   // in a bowl in a closed fridge
  const Scene s = scene(true, false, Relation::in, false);
  EXPECT_TRUE(Visibility(s, g).hidden(static_cast<std::size_t>(s.object_index("a"))));
}

TEST(SearchSimulator, LookReportsVisibleMovablesOnly) {
  const nav::OccupancyGrid g = open_grid(80, 80);
  Scene s;
  s.id = "t";
  s.objects.push_back(movable("ahead", "Apple", 1.3, 2.025));
  s.objects.push_back(movable("behind", "Mug", 0.1, 2.025));
  s.objects.push_back(furniture("table", "Table", 1.0, 1.5, 1.2, 1.6, 0.0));
  s.reindex();
  Simulator sim(s, g, kRobot);
  const auto d = sim.look();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].id, "ahead");
  EXPECT_EQ(d[0].category, "Apple");
  EXPECT_NEAR(d[0].position.x(), 1.3, 1e-12);
  const RobotPose p = sim.pose();
  EXPECT_NEAR(p.position.x(), 0.525, 1e-12);
  EXPECT_NEAR(p.position.y(), 2.025, 1e-12);
}

TEST(SearchSimulator, MissProbabilityIsSeededAndCalibrated) {
  const nav::OccupancyGrid g = open_grid(80, 80);
  const Scene s = one_object(1.3, 2.025);
  SensorOptions always_miss;
  always_miss.miss_probability = 1.0;
  Simulator never(s, g, kRobot, always_miss);
  EXPECT_TRUE(never.look().empty());
  SensorOptions half;
  half.miss_probability = 0.5;
  Simulator a(s, g, kRobot, half, {}, 42), b(s, g, kRobot, half, {}, 42), c(s, g, kRobot, half, {}, 43);
  int hits = 0, same = 0, same_other_seed = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const bool ha = !a.look().empty(), hb = !b.look().empty(), hc = !c.look().empty();
    hits += ha;
    same += ha == hb;
    same_other_seed += ha == hc;
  }
  EXPECT_EQ(same, n);
  EXPECT_LT(same_other_seed, n);
  // Binomial(4000, 0.5): sd ≈ 32; ±150 is more than 4.7 sd.
  EXPECT_NEAR(hits, n / 2, 150);
}

TEST(SearchRng, DeterministicAndInRange) {
  Rng a(7), b(7);
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.below(13);
    EXPECT_EQ(x, b.below(13));
    EXPECT_LT(x, 13u);
    const double u = a.uniform();
    EXPECT_EQ(u, b.uniform());
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
  EXPECT_NE(mix_seed(1, 2), mix_seed(2, 1));
  EXPECT_EQ(hash_string("FloorPlan1"), hash_string("FloorPlan1"));
}
