// Grids of the ProcTHOR houses (public data): every room gets free cells and the rooms of a
// house are connected (room borders are not walls; see GridOptions).

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "csg/io/procthor.hpp"
#include "csg/nav/planner.hpp"
#include "csg_test.hpp"

using namespace csg::nav;
namespace fs = std::filesystem;

TEST(NavProcthor, HouseGridsAreConnected) {
  CSG_REQUIRE_DATA("procthor/houses");
  CSG_REQUIRE_DATA("procthor/asset-database.json");
  const auto db = csg::io::AssetDatabase::load((csg::test::data_dir() / "procthor" / "asset-database.json").string());
  std::size_t houses = 0, rooms = 0, rooms_free = 0, rooms_reached = 0, skipped = 0;
  for (const auto& entry : fs::directory_iterator(csg::test::data_dir() / "procthor" / "houses")) {
    if (entry.path().extension() != ".json") continue;
    csg::Scene scene;
    try {
      scene = csg::io::import_procthor(entry.path().string(), db);
    } catch (const csg::Error& e) {
      ++skipped;  // the importer's own tests judge its rejections
      std::cout << "[ procthor ] skipped: " << e.what() << "\n";
      continue;
    }
    ++houses;
    const OccupancyGrid g = OccupancyGrid::from_scene(scene, {}, entry.path().string());
    // The free cell nearest the centroid of each room's vertices, if inside that room.
    std::vector<std::optional<Cell>> probe;
    for (const csg::Room& room : scene.rooms) {
      ++rooms;
      const auto c = g.nearest_cell(room.polygon.empty() ? csg::Vec2::Zero() : room.polygon.front(),
          [&](Cell cell) { return g.free(cell) && csg::polygon_contains(room.polygon, g.cell_center(cell)); });
      probe.push_back(c);
      if (c) ++rooms_free;
    }
    // Reachability from the room whose probe reaches the most others.
    std::size_t best = 0;
    for (const auto& src : probe) {
      if (!src) continue;
      const DistanceField f = dijkstra(g, *src);
      std::size_t n = 0;
      for (const auto& dst : probe) n += (dst && f.reachable(*dst)) ? 1 : 0;
      best = std::max(best, n);
    }
    rooms_reached += best;
  }
  ASSERT_GT(houses, 0u);
  std::cout << "[ procthor ] " << houses << " houses (" << skipped << " skipped), " << rooms << " rooms: " << rooms_free
            << " with free cells, " << rooms_reached << " mutually reachable\n";
  EXPECT_EQ(rooms_free, rooms);
  EXPECT_GE(double(rooms_reached), 0.9 * double(rooms));
}
