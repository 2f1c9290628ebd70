// CSG construction (paper Eq. 1) on synthetic scenes at the item density of iTHOR rooms
// (about 2 stationary items per m^2 of floor), up to 10,000 items.
#include <benchmark/benchmark.h>

#include <random>

#include "csg/edge_rule.hpp"

namespace {

csg::Scene synthetic_scene(std::size_t n, double per_m2 = 2.0) {
  std::mt19937 rng(7);
  const double side = std::sqrt(static_cast<double>(n) / per_m2);
  std::uniform_real_distribution<double> pos(0, side), size(0.1, 1.5), z(0.0, 2.0);
  csg::Scene s;
  s.id = "synthetic";
  for (std::size_t i = 0; i < n; ++i) {
    csg::Object o;
    o.id = "o" + std::to_string(i);
    o.category = "thing";
    o.role = (i % 3 == 0) ? csg::Role::movable : csg::Role::stationary;
    o.box = csg::Box{csg::Vec3(pos(rng), pos(rng), z(rng)), csg::Vec3(size(rng), size(rng), size(rng))};
    o.position = o.box.center;
    s.objects.push_back(std::move(o));
  }
  // n stationary items: one movable per two stationary on top of them.
  s.reindex();
  return s;
}

void BM_BuildGraph(benchmark::State& state) {
  const auto n_stationary = static_cast<std::size_t>(state.range(0));
  const csg::Scene s = synthetic_scene(n_stationary * 3 / 2);
  csg::EdgeRuleOptions opts;
  opts.metric = static_cast<csg::DistanceMetric>(state.range(1));
  std::size_t edges = 0;
  for (auto _ : state) {
    const csg::SceneGraph g = csg::build_graph(s, opts);
    edges = g.num_edges();
    benchmark::DoNotOptimize(edges);
  }
  state.counters["nodes"] = static_cast<double>(s.count(csg::Role::stationary));
  state.counters["edges"] = static_cast<double>(edges / 2);
  state.SetLabel(csg::to_string(opts.metric));
}
BENCHMARK(BM_BuildGraph)->ArgsProduct({{100, 1000, 10000}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

// Baseline for the ratio: the naive all-pairs distance test of clause (1) alone.
void BM_AllPairsBaseline(benchmark::State& state) {
  const auto n_stationary = static_cast<std::size_t>(state.range(0));
  const csg::Scene s = synthetic_scene(n_stationary * 3 / 2);
  std::vector<csg::Vec3> c;
  for (const csg::Object& o : s.objects)
    if (o.role == csg::Role::stationary) c.push_back(o.box.center);
  for (auto _ : state) {
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t j = i + 1; j < c.size(); ++j) pairs += (c[i] - c[j]).squaredNorm() < 1.0;
    benchmark::DoNotOptimize(pairs);
  }
}
BENCHMARK(BM_AllPairsBaseline)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_GroundTruthAll(benchmark::State& state) {
  const auto n_stationary = static_cast<std::size_t>(state.range(0));
  const csg::Scene s = synthetic_scene(n_stationary * 3 / 2);
  const csg::SceneGraph g = csg::build_graph(s);
  for (auto _ : state) benchmark::DoNotOptimize(csg::ground_truth_all(s, g));
  state.counters["targets"] = static_cast<double>(s.count(csg::Role::movable));
}
BENCHMARK(BM_GroundTruthAll)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
