// Navigation benchmarks on synthetic square rooms of 10 m and 30 m side (0.05 m cells:
// 40 000 and 360 000 cells) with seeded random furniture and 40 items: grid, likelihood map
// (Eq. 5), regions + cost (Eq. 5-7 in one call), A*, Dijkstra; and the inputs a query needs:
// the example scene JSON, an iTHOR room (skipped without the public data), the word vectors.
//   csg_bench_nav --benchmark_filter=... ; the argument is the room side in metres.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <random>

#include "csg/edge_rule.hpp"
#include "csg/io/load.hpp"
#include "csg/io/scene_json.hpp"
#include "csg/nav/localize.hpp"
#include "csg/text/vectors.hpp"

#ifndef CSG_BENCH_SOURCE_DIR
#define CSG_BENCH_SOURCE_DIR "."
#endif
#ifndef CSG_BENCH_DATA_DIR
#define CSG_BENCH_DATA_DIR "../shared/data"
#endif

using namespace csg::nav;

namespace {

struct World {
  csg::Scene scene;
  OccupancyGrid grid;
  std::vector<ItemLikelihood> items;
  Cell start, goal;
};

const World& world(int side) {
  static std::map<int, World> cache;
  auto it = cache.find(side);
  if (it != cache.end()) return it->second;
  World w;
  const double s = side;
  w.scene.rooms.push_back({"r", "living_room", {csg::Vec2(0, 0), csg::Vec2(s, 0), csg::Vec2(s, s), csg::Vec2(0, s)}});
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pos(1.0, s - 1.0), size(0.3, 1.2), h(0.0, 1.0);
  const int furniture = side * side / 4;  // about one piece per 4 m^2
  for (int i = 0; i < furniture; ++i) {
    csg::Object o;
    o.id = "f" + std::to_string(i);
    o.category = "Table";
    o.box = csg::Box{csg::Vec3(pos(rng), pos(rng), 0.4), csg::Vec3(size(rng), size(rng), 0.8)};
    o.position = o.box.center;
    w.scene.objects.push_back(o);
  }
  w.scene.reindex();
  w.grid = OccupancyGrid::from_scene(w.scene);
  for (int i = 0; i < 40; ++i) w.items.push_back({"i" + std::to_string(i), csg::Vec2(pos(rng), pos(rng)), h(rng)});
  w.start = *w.grid.nearest_free(csg::Vec2(0.5, 0.5));
  w.goal = *w.grid.nearest_free(csg::Vec2(s - 0.5, s - 0.5));
  return cache.emplace(side, std::move(w)).first->second;
}

void BM_GridFromScene(benchmark::State& st) {
  const World& w = world(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(OccupancyGrid::from_scene(w.scene));
  st.counters["cells"] = static_cast<double>(w.grid.size());
}

void BM_LikelihoodMap(benchmark::State& st) {
  const World& w = world(static_cast<int>(st.range(0)));
  const LocalizeParams p;
  for (auto _ : st) benchmark::DoNotOptimize(likelihood_map(w.items, w.grid, p));
}

void BM_LocalizeRegions(benchmark::State& st) {
  const World& w = world(static_cast<int>(st.range(0)));
  const LocalizeParams p;
  const csg::Vec2 robot = w.grid.cell_center(w.start);
  std::size_t regions = 0;
  for (auto _ : st) {
    const Localization loc = localize_regions(w.items, w.grid, robot, p);
    regions = loc.regions.size();
    benchmark::DoNotOptimize(regions);
  }
  st.counters["regions"] = static_cast<double>(regions);
}

void BM_AStar(benchmark::State& st) {
  const World& w = world(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(astar(w.grid, w.start, w.goal));
}

void BM_Dijkstra(benchmark::State& st) {
  const World& w = world(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(dijkstra(w.grid, w.start));
}

const std::string kSource = CSG_BENCH_SOURCE_DIR;

void BM_LoadSceneJson(benchmark::State& st) {
  const std::string path = kSource + "/data/scenes/apartment.json";
  if (!std::filesystem::exists(path)) return st.SkipWithError("data/scenes/apartment.json not found");
  std::size_t objects = 0;
  for (auto _ : st) objects = csg::io::load_scene(path).objects.size();
  st.counters["objects"] = static_cast<double>(objects);
  st.counters["KB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e3;
}

// An AI2-THOR room as shipped (the full object metadata): loader + Eq. 1 graph.
void BM_LoadIthorRoomAndGraph(benchmark::State& st) {
  const std::string path = std::string(CSG_BENCH_DATA_DIR) + "/ithor/rooms/FloorPlan1_physics.json";
  if (!std::filesystem::exists(path)) return st.SkipWithError("public data absent (../shared/data)");
  std::size_t nodes = 0, edges = 0;
  for (auto _ : st) {
    const auto scenes = csg::io::load_scenes(path);
    const csg::SceneGraph g = csg::build_graph(scenes.front());
    nodes = g.num_nodes(), edges = g.num_edges();
  }
  st.counters["nodes"] = static_cast<double>(nodes);
  st.counters["edges"] = static_cast<double>(edges);
}

void BM_GridOfExampleScene(benchmark::State& st) {
  const std::string path = kSource + "/data/scenes/apartment.json";
  if (!std::filesystem::exists(path)) return st.SkipWithError("data/scenes/apartment.json not found");
  const csg::Scene s = csg::io::load_scene(path);
  std::size_t cells = 0;
  for (auto _ : st) cells = OccupancyGrid::from_scene(s).size();
  st.counters["cells"] = static_cast<double>(cells);
}

void BM_LoadVectorFile(benchmark::State& st) {
  const std::string path = kSource + "/data/vectors/glove-wink-100d-q8.csgv";
  if (!std::filesystem::exists(path)) return st.SkipWithError("data/vectors/glove-wink-100d-q8.csgv not found");
  std::size_t words = 0;
  for (auto _ : st) words = csg::text::VectorTable::load(path).size();
  st.counters["words"] = static_cast<double>(words);
  st.counters["MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
}

}  // namespace

BENCHMARK(BM_LoadSceneJson)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadIthorRoomAndGraph)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridOfExampleScene)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadVectorFile)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridFromScene)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LikelihoodMap)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocalizeRegions)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AStar)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Dijkstra)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
