// CSG-TL forward pass vs graph size (issue 6). Widths as shipped (GAT 4x32 twice, TC 4x32,
// MLP 64), F = 900 node features (3 x 300-d text vectors), 600-d category-pair edge features,
// 2 numeric edge attributes; each node links to 1-4 others (both directions).
//   csg_bench_model [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>

#include "csg/model/model.hpp"
#include "csg/model/weights_file.hpp"

namespace {

using namespace csg::model;

ModelConfig shipped_like(TargetFlow flow) {
  ModelConfig c;
  c.node_features = 900;
  c.edge_text_features = 600;
  c.edge_numeric_features = 2;
  c.flow = flow;
  return c;
}

GraphInput scene(const ModelConfig& c, int N) {
  RandomGraphOptions o;
  o.num_nodes = N;
  o.max_degree = 4;
  o.table_rows = std::min(2 * N, 500);
  o.isolated_node = false;
  return random_graph_input(c, o, 1234);
}

void counters(benchmark::State& st, const GraphInput& in) {
  st.counters["nodes"] = in.num_nodes();
  st.counters["edges"] = in.num_edges();
  st.counters["ns_per_edge"] = benchmark::Counter(static_cast<double>(std::max(in.num_edges(), 1)),
                                                  benchmark::Counter::kIsIterationInvariantRate |
                                                      benchmark::Counter::kInvert);
}

void BM_Forward(benchmark::State& st, TargetFlow flow) {
  const ModelConfig c = shipped_like(flow);
  Model m(c);
  m.init_random(1);
  const GraphInput in = scene(c, static_cast<int>(st.range(0)));
  Workspace<float> ws;
  m.forward(in, ws);
  for (auto _ : st) benchmark::DoNotOptimize(m.forward(in, ws).data());
  counters(st, in);
}
BENCHMARK_CAPTURE(BM_Forward, into_target, TargetFlow::into_target)->Arg(10)->Arg(50)->Arg(200)->Arg(1000)->Arg(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Forward, both_ways, TargetFlow::both_ways)->Arg(10)->Arg(50)->Arg(200)->Arg(1000)
    ->Unit(benchmark::kMicrosecond);

// Many targets in one scene: the per-scene states are computed once (prepare_scene); each
// further target costs only its own rows.
void BM_TargetWithSceneCache(benchmark::State& st) {
  const ModelConfig c = shipped_like(TargetFlow::into_target);
  Model m(c);
  m.init_random(1);
  const GraphInput in = scene(c, static_cast<int>(st.range(0)));
  SceneCache<float> cache;
  m.prepare_scene(in, cache);
  Workspace<float> ws;
  for (auto _ : st)
    benchmark::DoNotOptimize(m.forward_target(cache, in.target_features, in.target_edge_feature, ws).data());
  counters(st, in);
}
BENCHMARK(BM_TargetWithSceneCache)->Arg(10)->Arg(50)->Arg(200)->Arg(1000)->Unit(benchmark::kMicrosecond);

void BM_PrepareScene(benchmark::State& st) {
  const ModelConfig c = shipped_like(TargetFlow::into_target);
  Model m(c);
  m.init_random(1);
  const GraphInput in = scene(c, static_cast<int>(st.range(0)));
  SceneCache<float> cache;
  for (auto _ : st) m.prepare_scene(in, cache);
  counters(st, in);
}
BENCHMARK(BM_PrepareScene)->Arg(50)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
