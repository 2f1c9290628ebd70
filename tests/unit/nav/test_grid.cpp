// Occupancy grid construction on hand-made scenes; expected cells worked out by hand from the
// documented rule: free iff not an obstacle cell and >= robot_radius + c/2 from every obstacle
// cell centre (with c = 0.05, r = 0.2: >= 0.225 m).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "csg/error.hpp"
#include "csg/nav/grid.hpp"

using csg::Box;
using csg::Object;
using csg::Role;
using csg::Scene;
using csg::Vec2;
using csg::Vec3;
using namespace csg::nav;

namespace {

Object make(const std::string& id, const std::string& cat, Vec3 center, Vec3 size, Role role = Role::stationary,
    const std::string& parent = {}) {
  Object o;
  o.id = id;
  o.category = cat;
  o.position = center;
  o.box = Box{center, size};
  o.role = role;
  o.parent = parent;
  o.relation = parent.empty() ? csg::Relation::none : csg::Relation::on;
  o.room = "r0";
  return o;
}

// Room [0, 4] x [0, 3]; a table on the floor with x in [1.5, 2.5], y in [1.2, 1.8].
Scene hand_scene() {
  Scene s;
  s.id = "hand";
  s.rooms.push_back({"r0", "kitchen", {Vec2(0, 0), Vec2(4, 0), Vec2(4, 3), Vec2(0, 3)}});
  s.objects.push_back(make("floor", "Floor", Vec3(2, 1.5, -0.05), Vec3(4, 3, 0.1)));
  s.objects.push_back(make("table", "DiningTable", Vec3(2, 1.5, 0.4), Vec3(1.0, 0.6, 0.8)));
  // Resting on the table (so not an obstacle even though its box is low and away from it).
  s.objects.push_back(make("box_on_table", "Box", Vec3(3.0, 0.6, 0.1), Vec3(0.2, 0.2, 0.2), Role::stationary, "table"));
  // Wall-mounted: bottom at 1.2 m.
  s.objects.push_back(make("painting", "Painting", Vec3(0.5, 2.5, 1.5), Vec3(0.4, 0.4, 0.6)));
  // Movable things never block.
  s.objects.push_back(make("ball", "BasketBall", Vec3(3.3, 2.3, 0.1), Vec3(0.2, 0.2, 0.2), Role::movable));
  // Parent is the floor: stands on the floor.
  s.objects.push_back(make("stool", "Stool", Vec3(1.0, 2.4, 0.3), Vec3(0.3, 0.3, 0.6), Role::stationary, "floor"));
  s.reindex();
  return s;
}

bool free_at(const OccupancyGrid& g, double x, double y) { return g.free(g.world_to_cell(Vec2(x, y))); }

}  // namespace

TEST(NavGrid, CellCentresOnMultiplesOfCellSize) {
  const OccupancyGrid g = OccupancyGrid::from_scene(hand_scene());
  EXPECT_DOUBLE_EQ(g.cell_size(), 0.05);
  for (double x : {0.0, 0.25, 1.0, 3.75}) {
    const Cell c = g.world_to_cell(Vec2(x, 1.5));
    EXPECT_NEAR(g.cell_center(c).x(), x, 1e-9);
    EXPECT_NEAR(g.cell_center(c).y(), 1.5, 1e-9);
  }
  for (int i = 0; i < 50; ++i) {
    const Cell c{i, i / 2};
    EXPECT_EQ(g.world_to_cell(g.cell_center(c)), c);
  }
  // Room [0,4] x [0,3] plus one margin cell each side: centres -0.05 .. 4.05 (83), -0.05 .. 3.05 (63).
  EXPECT_EQ(g.width(), 83);
  EXPECT_EQ(g.height(), 63);
}

TEST(NavGrid, WallsAndTableInflatedByRobotRadius) {
  const OccupancyGrid g = OccupancyGrid::from_scene(hand_scene());
  // Outside cells begin at x = -0.05; 0.2 is 0.25 m away (free), 0.15 is 0.2 m (blocked).
  EXPECT_TRUE(free_at(g, 0.2, 0.6));
  EXPECT_FALSE(free_at(g, 0.15, 0.6));
  EXPECT_TRUE(free_at(g, 3.8, 0.6));
  EXPECT_FALSE(free_at(g, 3.85, 0.6));
  EXPECT_FALSE(free_at(g, -1.0, 0.6));
  // Table obstacle cells have centres x in [1.5, 2.5], y in [1.2, 1.8].
  EXPECT_FALSE(free_at(g, 2.0, 1.5));
  EXPECT_TRUE(g.obstacle(g.world_to_cell(Vec2(2.0, 1.5))));
  EXPECT_TRUE(free_at(g, 1.25, 1.5));  // 0.25 from x = 1.5
  EXPECT_FALSE(free_at(g, 1.3, 1.5));  // 0.20
  EXPECT_TRUE(free_at(g, 2.75, 1.5));
  EXPECT_FALSE(free_at(g, 2.7, 1.5));
  EXPECT_TRUE(free_at(g, 2.0, 0.95));  // 0.25 from y = 1.2
  EXPECT_FALSE(free_at(g, 2.0, 1.0));
  // Near the corner (1.5, 1.2): (1.35, 1.05) is 0.212 m away, (1.35, 1.0) is 0.25 m.
  EXPECT_FALSE(free_at(g, 1.35, 1.05));
  EXPECT_TRUE(free_at(g, 1.35, 1.0));
  // Not obstacles: the item on the table, the painting, the ball.
  EXPECT_FALSE(g.obstacle(g.world_to_cell(Vec2(3.0, 0.6))));
  EXPECT_TRUE(free_at(g, 3.0, 0.6));
  EXPECT_TRUE(free_at(g, 0.5, 2.5));
  EXPECT_TRUE(free_at(g, 3.3, 2.3));
  // The stool (parent: the floor) blocks.
  EXPECT_TRUE(g.obstacle(g.world_to_cell(Vec2(1.0, 2.4))));
  EXPECT_FALSE(free_at(g, 1.0, 2.4));
}

TEST(NavGrid, InflationMatchesBruteForce) {
  const Scene s = hand_scene();
  GridOptions opt;
  opt.robot_radius = 0.3;
  const OccupancyGrid g = OccupancyGrid::from_scene(s, opt);
  // Independent check of the rule over every cell: free iff no obstacle cell centre is
  // closer than r + c/2 (brute force over all obstacle cells).
  std::vector<Vec2> obstacles;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.obstacle(Cell{x, y})) obstacles.push_back(g.cell_center(Cell{x, y}));
  for (int y = 0; y < g.height(); y += 3)
    for (int x = 0; x < g.width(); x += 2) {
      const Vec2 p = g.cell_center(Cell{x, y});
      double best = 1e300;
      for (const Vec2& o : obstacles) best = std::min(best, (o - p).norm());
      EXPECT_EQ(g.free(Cell{x, y}), best >= 0.3 + 0.025 - 1e-12) << p.transpose();
    }
}

TEST(NavGrid, ZeroRadiusKeepsEveryNonObstacleCell) {
  GridOptions opt;
  opt.robot_radius = 0.0;
  const OccupancyGrid g = OccupancyGrid::from_scene(hand_scene(), opt);
  EXPECT_TRUE(free_at(g, 0.0, 0.6));  // on the room's edge: inside
  EXPECT_FALSE(free_at(g, -0.05, 0.6));
  EXPECT_TRUE(free_at(g, 1.45, 1.5));
  EXPECT_FALSE(free_at(g, 1.5, 1.5));
  std::size_t nonobstacle = 0;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) nonobstacle += g.obstacle(Cell{x, y}) ? 0 : 1;
  EXPECT_EQ(g.free_count(), nonobstacle);
}

TEST(NavGrid, FloorObstacleRule) {
  const Scene s = hand_scene();
  EXPECT_FALSE(is_floor_obstacle(s, s.get_object("floor"), 0.15));
  EXPECT_TRUE(is_floor_obstacle(s, s.get_object("table"), 0.15));
  EXPECT_FALSE(is_floor_obstacle(s, s.get_object("box_on_table"), 0.15));
  EXPECT_FALSE(is_floor_obstacle(s, s.get_object("painting"), 0.15));
  EXPECT_TRUE(is_floor_obstacle(s, s.get_object("painting"), 1.3));
  EXPECT_FALSE(is_floor_obstacle(s, s.get_object("ball"), 0.15));
  EXPECT_TRUE(is_floor_obstacle(s, s.get_object("stool"), 0.15));
}

TEST(NavGrid, RoomWithoutPolygonUsesObjectBoundsAndRoomsUnite) {
  Scene s;
  // Room a: polygon [0,2] x [0,2]; room b shares the border x = 2: [2,4] x [0,2].
  s.rooms.push_back({"a", "bedroom", {Vec2(0, 0), Vec2(2, 0), Vec2(2, 2), Vec2(0, 2)}});
  s.rooms.push_back({"b", "bathroom", {Vec2(2, 0), Vec2(4, 0), Vec2(4, 2), Vec2(2, 2)}});
  // Room c has no polygon: bounds of its objects' footprints, x in [5, 7], y in [0, 1].
  s.rooms.push_back({"c", "kitchen", {}});
  Object o1 = make("o1", "Apple", Vec3(5.1, 0.1, 0.9), Vec3(0.2, 0.2, 0.2), Role::movable);
  Object o2 = make("o2", "Mug", Vec3(6.9, 0.9, 0.9), Vec3(0.2, 0.2, 0.2), Role::movable);
  o1.room = o2.room = "c";
  s.objects = {o1, o2};
  s.reindex();
  const OccupancyGrid g = OccupancyGrid::from_scene(s);
  EXPECT_TRUE(free_at(g, 2.0, 1.0));  // the shared border is not a wall
  EXPECT_TRUE(free_at(g, 1.0, 1.0));
  EXPECT_TRUE(free_at(g, 3.0, 1.0));
  EXPECT_TRUE(free_at(g, 6.0, 0.5));
  EXPECT_FALSE(free_at(g, 4.5, 0.5));   // between b and c
  EXPECT_FALSE(free_at(g, 6.0, 0.85));  // 0.15 from c's edge y = 1
}

TEST(NavGrid, ConcavePolygonMatchesPointInPolygon) {
  Scene s;
  // An L: [0,3] x [0,1] plus [0,1] x [1,3].
  s.rooms.push_back({"l", "living_room", {Vec2(0, 0), Vec2(3, 0), Vec2(3, 1), Vec2(1, 1), Vec2(1, 3), Vec2(0, 3)}});
  s.reindex();
  GridOptions opt;
  opt.robot_radius = 0.0;
  opt.cell_size = 0.07;  // centres not on the polygon's edges
  const OccupancyGrid g = OccupancyGrid::from_scene(s, opt);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const Vec2 p = g.cell_center(Cell{x, y});
      EXPECT_EQ(g.free(Cell{x, y}), csg::polygon_contains(s.rooms[0].polygon, p, 1e-9)) << p.transpose();
    }
}

TEST(NavGrid, NearestFreeMatchesBruteForce) {
  const OccupancyGrid g = OccupancyGrid::from_scene(hand_scene());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-1.0, 5.0), uy(-1.0, 4.0);
  for (int t = 0; t < 40; ++t) {
    const Vec2 p(ux(rng), uy(rng));
    double best = 1e300;
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x)
        if (g.free(Cell{x, y})) best = std::min(best, (g.cell_center(Cell{x, y}) - p).norm());
    const auto c = g.nearest_free(p);
    ASSERT_TRUE(c.has_value());
    EXPECT_TRUE(g.free(*c));
    EXPECT_NEAR((g.cell_center(*c) - p).norm(), best, 1e-12) << p.transpose();
  }
  // The table centre: the nearest free cells are 0.55 m away below and above; lower row wins.
  const auto c = g.nearest_free(Vec2(2.0, 1.5));
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(g.cell_center(*c).x(), 2.0, 1e-9);
  EXPECT_NEAR(g.cell_center(*c).y(), 0.95, 1e-9);
  EXPECT_FALSE(g.nearest_free(Vec2(2.0, 1.5), 0.5).has_value());
  EXPECT_FALSE(g.nearest_free(Vec2(std::nan(""), 1.0)).has_value());
  EXPECT_TRUE(g.nearest_free(Vec2(1e12, -1e12)).has_value());
}

TEST(NavGrid, BadInputIsAnError) {
  GridOptions opt;
  opt.cell_size = 0.0;
  try {
    (void)OccupancyGrid::from_scene(hand_scene(), opt, "hand.json");
    FAIL();
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), csg::ErrorCode::invalid);
    EXPECT_EQ(e.file(), "hand.json");
    EXPECT_EQ(e.field(), "options.cell_size");
  }
  opt = GridOptions{};
  opt.limits.max_map_cells = 1000;
  try {
    (void)OccupancyGrid::from_scene(hand_scene(), opt, "hand.json");
    FAIL();
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), csg::ErrorCode::limit);
    EXPECT_EQ(e.file(), "hand.json");
  }
  // A huge room must hit the limit, not allocate.
  Scene big;
  big.rooms.push_back({"r", "x", {Vec2(0, 0), Vec2(1e9, 0), Vec2(1e9, 1e9), Vec2(0, 1e9)}});
  big.reindex();
  try {
    (void)OccupancyGrid::from_scene(big);
    FAIL();
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), csg::ErrorCode::limit);
  }
  Scene empty;
  try {
    (void)OccupancyGrid::from_scene(empty, {}, "e.json");
    FAIL();
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), csg::ErrorCode::invalid);
    EXPECT_EQ(e.field(), "rooms");
  }
  Scene nan_room;
  nan_room.rooms.push_back({"r", "x", {Vec2(0, 0), Vec2(std::nan(""), 0), Vec2(1, 1)}});
  nan_room.reindex();
  try {
    (void)OccupancyGrid::from_scene(nan_room, {}, "n.json");
    FAIL();
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.field(), "rooms[0].polygon[1]");
  }
  EXPECT_THROW(OccupancyGrid(100000, 100000, 0.05, Vec2::Zero()), csg::Error);
  EXPECT_THROW(OccupancyGrid(10, 10, -1.0, Vec2::Zero()), csg::Error);
}
