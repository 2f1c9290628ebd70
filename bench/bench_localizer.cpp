// What a re-localization costs after the CSG grows (docs/method.md §1.1): the shipped Localizer on
// a synthetic 50-item scene with 10 known movable objects.
//   BM_LocalizeGrown  one localization of the grown scene (prepared with the new object already
//                     known; the first, uncached localize()).
//   BM_Relocalize     Localizer::update() adding that object to the scene prepared without it,
//                     then localize(): the graph rebuilt and the target scored again.
// The goal is Relocalize ≤ 2 × LocalizeGrown (the ratio is printed by scripts/bench.sh). One
// thread; the preparation of each iteration is outside the timing.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>
#include <string>

#include "csg/localizer.hpp"
#include "csg/nav/grid.hpp"

namespace {

using namespace csg;

Object object(const std::string& id, const std::string& category, Role role, Vec3 c, Vec3 size) {
  Object o;
  o.id = id;
  o.category = category;
  o.role = role;
  o.box = Box{c, size};
  o.position = c;
  return o;
}

// 50 stationary items on a 10 x 5 grid 1.2 m apart in one living room, and a movable object on
// each of the first 10, known.
Scene base_scene() {
  static const char* kItems[] = {
      "sofa", "coffee table", "shelf", "tv stand", "armchair", "side table", "cabinet", "desk", "bookshelf", "dresser"};
  static const char* kMovables[] = {
      "book", "remote control", "vase", "laptop", "pillow", "magazine", "plate", "bowl", "candle", "keys"};
  Scene s;
  s.id = "bench";
  s.rooms.push_back({"living", "living_room", {{-1, -1}, {12, -1}, {12, 6}, {-1, 6}}});
  for (int k = 0; k < 50; ++k) {
    const Vec3 c(1.2 * (k % 10), 1.2 * (k / 10), 0.4);
    s.objects.push_back(object("item" + std::to_string(k), kItems[k % 10], Role::stationary, c, {0.6, 0.6, 0.8}));
    s.objects.back().room = "living";
  }
  for (int k = 0; k < 10; ++k) {
    const Vec3 c(1.2 * k, 0.0, 0.85);
    s.objects.push_back(object("m" + std::to_string(k), kMovables[k], Role::movable, c, {0.1, 0.1, 0.1}));
    s.objects.back().parent = "item" + std::to_string(k);
    s.objects.back().relation = Relation::on;
    s.objects.back().room = "living";
    s.objects.back().known = true;
  }
  s.reindex();
  return s;
}

Object seen_cup() {
  Object cup = object("cup", "cup", Role::movable, Vec3(1.2 * 3, 1.2 * 2, 0.85), {0.1, 0.1, 0.1});
  cup.parent = "item23";
  cup.relation = Relation::on;
  cup.room = "living";
  return cup;
}

struct Shipped {
  std::optional<Localizer> loc;
  Scene base = base_scene(), grown = base;
  std::optional<nav::OccupancyGrid> grid;
  TargetQuery mug;
  Shipped() {
    const std::string share = std::string(CSG_BENCH_SOURCE_DIR) + "/data";
    if (!std::filesystem::exists(share + "/models/csg-tl.csgm")) return;
    LocalizerFiles files = LocalizerFiles::in_share(share);
    files.wordnet.clear();
    loc.emplace(Localizer::load(files));
    Object cup = seen_cup();
    cup.known = true;
    grown.objects.push_back(cup);
    grown.reindex();
    grid.emplace(nav::OccupancyGrid::from_scene(grown));
    mug = loc->resolve("mug");
  }
};

Shipped& shipped_world() {
  static Shipped s;
  return s;
}

void BM_LocalizeGrown(benchmark::State& st) {
  Shipped& s = shipped_world();
  if (!s.loc) return st.SkipWithError("no shipped model");
  Localizer loc = s.loc->fork();
  for (auto _ : st) {
    st.PauseTiming();
    loc.prepare(s.grown, *s.grid);
    st.ResumeTiming();
    benchmark::DoNotOptimize(loc.localize(s.mug, Vec2(0.0, 3.0)).items.data());
  }
  st.counters["nodes"] = static_cast<double>(loc.scene().graph.num_nodes());
  st.counters["reads_known"] = loc.scorer().reads_known_nodes() ? 1 : 0;
}
BENCHMARK(BM_LocalizeGrown)->Unit(benchmark::kMicrosecond);

void BM_Relocalize(benchmark::State& st) {
  Shipped& s = shipped_world();
  if (!s.loc) return st.SkipWithError("no shipped model");
  Localizer loc = s.loc->fork();
  Observations seen;
  seen.objects.push_back(seen_cup());
  for (auto _ : st) {
    st.PauseTiming();
    loc.prepare(s.base, *s.grid);
    loc.localize(s.mug, Vec2(0.0, 3.0));  // the localization before the robot saw the cup
    st.ResumeTiming();
    loc.update(seen);
    benchmark::DoNotOptimize(loc.localize(s.mug, Vec2(0.0, 3.0)).items.data());
  }
  st.counters["nodes"] = static_cast<double>(loc.scene().graph.num_nodes());
}
BENCHMARK(BM_Relocalize)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
