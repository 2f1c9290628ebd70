// Free space of the iTHOR rooms against ALFRED's reachable agent positions (public data).
// ALFRED's layouts were made with an older AI2-THOR, so objects do not match exactly and the
// share is below 100 %; the test reports it and guards against a regression.

#include <gtest/gtest.h>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <regex>
#include <set>

#include "csg/io/ithor.hpp"
#include "csg/io/json.hpp"
#include "csg/nav/grid.hpp"
#include "csg_test.hpp"

using namespace csg::nav;
namespace fs = std::filesystem;

TEST(NavAlfred, ReachablePositionsAreFree) {
  CSG_REQUIRE_DATA("alfred_layouts");
  CSG_REQUIRE_DATA("ithor/rooms");
  const fs::path layouts = csg::test::data_dir() / "alfred_layouts";
  const fs::path rooms = csg::test::data_dir() / "ithor" / "rooms";
  const std::regex name_re("FloorPlan([0-9]+)-layout\\.json");

  struct Tally {
    std::size_t rooms = 0, points = 0, free = 0;       // ALFRED points, of which free on our grid
    std::size_t lattice_free = 0, lattice_alfred = 0;  // our free 0.25 m lattice points, of which ALFRED-reachable
  };
  std::map<std::string, Tally> by_type;
  Tally all;
  std::size_t skipped = 0;
  const bool verbose = std::getenv("CSG_NAV_VERBOSE") != nullptr;
  for (const auto& entry : fs::directory_iterator(layouts)) {
    std::smatch m;
    const std::string fname = entry.path().filename().string();
    if (!std::regex_match(fname, m, name_re)) continue;
    const int fp = std::stoi(m[1].str());
    const fs::path physics = rooms / ("FloorPlan" + m[1].str() + "_physics.json");
    if (!fs::exists(physics)) continue;
    csg::Scene scene;
    try {
      scene = csg::io::import_ithor(physics.string());
    } catch (const csg::Error& e) {
      // An importer rejection is the importer's test's business; count it and go on.
      ++skipped;
      std::cout << "[ alfred ] skipped: " << e.what() << "\n";
      continue;
    }
    const OccupancyGrid g = OccupancyGrid::from_scene(scene, {}, physics.string());

    const csg::io::json j = csg::io::read_json_file(entry.path().string());
    const csg::io::JsonField root(j, entry.path().string());
    const csg::io::JsonField pts = root["reachable_xz"];
    Tally t;
    t.rooms = 1;
    std::set<std::pair<long, long>> alfred;
    for (std::size_t i = 0, n = pts.array_size(); i < n; ++i) {
      const csg::Vec2 p = pts.at(i).vec2();  // Unity (x, z) = library (x, y)
      alfred.insert({std::lround(p.x() * 4), std::lround(p.y() * 4)});
      ++t.points;
      if (g.free(g.world_to_cell(p))) ++t.free;
    }
    // The converse: our free cells on ALFRED's 0.25 m lattice, and how many ALFRED reached.
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) {
        const csg::Vec2 c = g.cell_center(Cell{x, y});
        const long qx = std::lround(c.x() * 4), qy = std::lround(c.y() * 4);
        if (std::abs(c.x() * 4 - double(qx)) > 1e-6 || std::abs(c.y() * 4 - double(qy)) > 1e-6) continue;
        if (!g.free(Cell{x, y})) continue;
        ++t.lattice_free;
        if (alfred.count({qx, qy})) ++t.lattice_alfred;
      }
    if (verbose)
      std::cout << "FloorPlan" << fp << ": " << t.free << "/" << t.points << " ALFRED points free, " << t.lattice_alfred
                << "/" << t.lattice_free << " free lattice points ALFRED-reachable\n";
    const std::string type = csg::io::ithor_room_type(fp);
    for (Tally* dst : {&by_type[type], &all}) {
      dst->rooms += t.rooms;
      dst->points += t.points;
      dst->free += t.free;
      dst->lattice_free += t.lattice_free;
      dst->lattice_alfred += t.lattice_alfred;
    }
  }
  ASSERT_GT(all.rooms, 0u) << "no FloorPlan*-layout.json with a matching ithor/rooms file";
  auto pct = [](std::size_t a, std::size_t b) { return b ? 100.0 * double(a) / double(b) : 0.0; };
  for (const auto& [type, t] : by_type)
    std::cout << std::fixed << std::setprecision(1) << "[ alfred ] " << type << ": " << t.rooms << " rooms, "
              << pct(t.free, t.points) << " % of " << t.points << " ALFRED-reachable points free; "
              << pct(t.lattice_alfred, t.lattice_free) << " % of " << t.lattice_free
              << " free lattice points ALFRED-reachable\n";
  std::cout << "[ alfred ] all: " << all.rooms << " rooms (" << skipped << " skipped), " << pct(all.free, all.points)
            << " % free; " << pct(all.lattice_alfred, all.lattice_free) << " % ALFRED-reachable\n";
  RecordProperty("alfred_points_free_percent", std::to_string(pct(all.free, all.points)));
  EXPECT_GE(pct(all.free, all.points), 80.0);
}
