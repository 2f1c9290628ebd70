// Episodes, ℓ, SR / SPL and room types.
#include <gtest/gtest.h>

#include <cmath>

#include "csg/search/episodes.hpp"
#include "test_support_search.hpp"

using namespace csg;
using namespace csg::search;
using namespace csg::search::testing;

TEST(SearchMetrics, SplOnHandMadeTrajectories) {
  // ℓ = 2 m, travelled 4 m: 2 / 4.
  EXPECT_DOUBLE_EQ(spl_term(true, 2.0, 4.0), 0.5);
  // Travelled less than ℓ (the lattice can cut a corner of the 8-connected path): capped at 1.
  EXPECT_DOUBLE_EQ(spl_term(true, 2.0, 1.5), 1.0);
  EXPECT_DOUBLE_EQ(spl_term(false, 2.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(spl_term(true, 0.0, 0.0), 1.0);
  // Three episodes: (S, ℓ 2, p 4), (F, ℓ 3, p 3), (S, ℓ 1.5, p 2.5):
  // SR = 2/3, SPL = (0.5 + 0 + 0.6) / 3.
  MetricsAccumulator acc;
  acc.add(true, 2.0, 4.0);
  acc.add(false, 3.0, 3.0);
  acc.add(true, 1.5, 2.5);
  const Metrics m = acc.result();
  EXPECT_EQ(m.episodes, 3u);
  EXPECT_EQ(m.successes, 2u);
  EXPECT_NEAR(m.sr, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.spl, 1.1 / 3.0, 1e-12);
  EXPECT_EQ(MetricsAccumulator{}.result().episodes, 0u);
}

TEST(SearchMetrics, SplOfASimulatedRunMatchesItsMoves) {
  // A robot that walks 8 × 0.25 m east and one diagonal move (4 + 4 cells = 0.2828 m) travels
  // 2 + 0.2 √2 m; with ℓ = 1.5 m its SPL term is 1.5 / that.
  const nav::OccupancyGrid g = open_grid(100, 100);
  const Scene empty;
  Simulator sim(empty, g, GridPose{{10, 10}, 0});
  double path = 0.0;
  Vec2 prev = sim.pose().position;
  for (int k = 0; k < 8; ++k) {
    sim.execute(Action::move_ahead);
    path += (sim.pose().position - prev).norm();
    prev = sim.pose().position;
  }
  sim.execute(Action::rotate_left);
  sim.execute(Action::move_ahead);
  path += (sim.pose().position - prev).norm();
  EXPECT_NEAR(path, 2.0 + 0.2 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(spl_term(true, 1.5, path), 1.5 / (2.0 + 0.2 * std::sqrt(2.0)), 1e-12);
}

TEST(SearchEpisodes, RoomTypes) {
  auto type = [](const std::string& id, const std::string& source = "ithor", int rooms = 1) {
    Scene s;
    s.id = id;
    s.source = source;
    for (int i = 0; i < rooms; ++i) s.rooms.push_back(Room{"r" + std::to_string(i), "Kitchen", {}});
    return room_type_of(s);
  };
  EXPECT_EQ(type("FloorPlan1"), "kitchen");
  EXPECT_EQ(type("FloorPlan30"), "kitchen");
  EXPECT_EQ(type("FloorPlan201"), "living_room");
  EXPECT_EQ(type("FloorPlan227"), "living_room");
  EXPECT_EQ(type("FloorPlan305"), "bedroom");
  EXPECT_EQ(type("FloorPlan430"), "bathroom");
  EXPECT_EQ(type("FloorPlan26_physics"), "kitchen");
  EXPECT_EQ(type("FloorPlan231"), "kitchen");  // out of the numbered ranges: the room's own type
  EXPECT_EQ(type("house_7", "procthor", 4), "house");
  EXPECT_EQ(type("apartment", "csg-scene", 3), "house");
  EXPECT_EQ(type("x", "csg-scene", 0), "other");
}

TEST(SearchEpisodes, ShortestPathToTheNearestDetectionCell) {
  const nav::OccupancyGrid g = open_grid(60, 60);
  // From (10,10): (30,10) is 20 straight cells = 1.0 m, (20,20) is 10 diagonal cells = 0.5 √2 m.
  EXPECT_NEAR(*shortest_path_to(g, {10, 10}, {g.index({30, 10})}), 1.0, 1e-9);
  EXPECT_NEAR(*shortest_path_to(g, {10, 10}, {g.index({30, 10}), g.index({20, 20})}), 0.5 * std::sqrt(2.0), 1e-9);
  EXPECT_FALSE(shortest_path_to(g, {10, 10}, {}));
}

TEST(SearchEpisodes, TargetsAreDetectableCategoriesAndEpisodesAreSeeded) {
  Scene s = room_scene();
  s.objects.push_back(furniture("table", "DiningTable", 4.0, 1.5, 4.6, 2.5, 0.75));
  Object fridge = furniture("fridge", "Fridge", 0.2, 3.2, 0.9, 3.8, 1.8);
  fridge.openable = true;
  s.objects.push_back(fridge);
  Object apple = movable("apple", "Apple", 4.3, 2.0);
  apple.parent = "table";
  apple.relation = Relation::on;
  s.objects.push_back(apple);
  Object egg = movable("egg", "Egg", 0.5, 3.5);
  egg.parent = "fridge";
  egg.relation = Relation::in;
  s.objects.push_back(egg);
  s.reindex();
  const nav::OccupancyGrid g = nav::OccupancyGrid::from_scene(s);
  const Visibility vis(s, g);

  // The detection cells of the apple: free, within 1 m of (4.3, 2.0), in line of sight.
  const auto cells = detection_cells(vis, "apple", 1.0);
  ASSERT_FALSE(cells.empty());
  for (std::size_t i : cells) {
    const nav::Cell c = g.cell_of_index(i);
    EXPECT_TRUE(g.free(c));
    EXPECT_LE((g.cell_center(c) - Vec2(4.3, 2.0)).norm(), 1.0);
  }
  EXPECT_TRUE(detection_cells(vis, "Egg", 1.0).empty());  // in a closed fridge

  EpisodeOptions o;
  o.per_scene = 5;
  const auto e1 = make_episodes(s, vis, o, 11), e2 = make_episodes(s, vis, o, 11), e3 = make_episodes(s, vis, o, 12);
  ASSERT_EQ(e1.size(), 5u);
  for (std::size_t k = 0; k < e1.size(); ++k) {
    EXPECT_EQ(e1[k].target, "Apple");
    EXPECT_EQ(e1[k].room_type, "kitchen");
    EXPECT_TRUE(g.free(e1[k].start.cell));
    EXPECT_GT(e1[k].shortest_path, 0.0);
    EXPECT_EQ(e1[k].start, e2[k].start);
    EXPECT_EQ(e1[k].seed, e2[k].seed);
    EXPECT_NEAR(e1[k].shortest_path, *shortest_path_to(g, e1[k].start.cell, cells), 1e-12);
  }
  bool differs = false;
  for (std::size_t k = 0; k < e1.size(); ++k) differs = differs || !(e1[k].start == e3[k].start);
  EXPECT_TRUE(differs);
}

TEST(SearchEpisodes, JsonLineAndSvg) {
  Episode e;
  e.scene = "FloorPlan1";
  e.room_type = "kitchen";
  e.target = "Apple";
  e.shortest_path = 2.0;
  SearchResult r;
  r.success = true;
  r.steps = 12;
  r.path_length = 2.5;
  r.end = EndReason::success;
  const auto j = episode_json(e, "csg-os", r);
  EXPECT_EQ(j["policy"], "csg-os");
  EXPECT_EQ(j["steps"], 12);
  EXPECT_DOUBLE_EQ(j["spl"].get<double>(), 0.8);
  const nav::OccupancyGrid g = open_grid(20, 20);
  r.trajectory = {GridPose{{2, 2}, 0}, GridPose{{7, 2}, 0}};
  const std::string svg = trajectory_svg(Scene{}, g, e, "csg-os", r);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}
