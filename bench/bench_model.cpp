// CSG-TL forward pass vs graph size, many targets per scene, the dense products alone and the
// machine's float32 FMA peak. Widths: F = 300 node features (3 x 100-d text vectors),
// D_text = 200 edge text features, G = 4 numeric edge attributes, the default layers (GAT 4 x 32
// twice, TC 4 x 32, MLP 64). Graphs have the in-degree distribution of the real iTHOR + ProcTHOR
// Eq. 1 graphs (bench/synthetic_graph.hpp). One thread.
//   csg_bench_model [--benchmark_filter=...] [--benchmark_min_time=0.2]
// Counters: FLOP = per query (bench/synthetic_graph.hpp flops()), GFLOP/s, of_peak = GFLOP/s over
// the best single-core FMA peak measured by BM_FmaPeak's kernel, ns_per_edge = time / directed
// scene edges, per_target_us = time per target.
#include <benchmark/benchmark.h>

#include <immintrin.h>
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <thread>

#include "csg/model/cpu.hpp"
#include "csg/model/features.hpp"
#include "csg/model/gradients.hpp"
#include "csg/model/model.hpp"
#include "csg/model/weights_file.hpp"
#include "kernels.hpp"  // src/model: the model's own blocked GEMM
#include "synthetic_graph.hpp"

namespace {

using namespace csg::model;
using csg::bench::bench_config;
using csg::bench::flops;
using csg::bench::kRealProfile;
using csg::bench::synthetic_query;

// ---------------------------------------------------------------------------------------------
// Float32 FMA peak: independent accumulator chains (more than latency x ports), no memory.

__attribute__((target("avx512f"), noinline)) float fma_avx512(long iters) {
  __m512 a[16];
  for (int k = 0; k < 16; ++k) a[k] = _mm512_set1_ps(1.0f + 0.001f * static_cast<float>(k));
  const __m512 b = _mm512_set1_ps(0.9999999f), c = _mm512_set1_ps(1e-7f);
  for (long i = 0; i < iters; ++i) {
#pragma GCC unroll 16
    for (int k = 0; k < 16; ++k) a[k] = _mm512_fmadd_ps(a[k], b, c);
  }
  __m512 s = a[0];
  for (int k = 1; k < 16; ++k) s = _mm512_add_ps(s, a[k]);
  alignas(64) float out[16];  // not _mm512_reduce_add_ps: GCC 12's header warns in it
  _mm512_store_ps(out, s);
  float r = 0;
  for (float v : out) r += v;
  return r;
}

__attribute__((target("avx2,fma"), noinline)) float fma_avx2(long iters) {
  __m256 a[12];
  for (int k = 0; k < 12; ++k) a[k] = _mm256_set1_ps(1.0f + 0.001f * static_cast<float>(k));
  const __m256 b = _mm256_set1_ps(0.9999999f), c = _mm256_set1_ps(1e-7f);
  for (long i = 0; i < iters; ++i) {
#pragma GCC unroll 12
    for (int k = 0; k < 12; ++k) a[k] = _mm256_fmadd_ps(a[k], b, c);
  }
  __m256 s = a[0];
  for (int k = 1; k < 12; ++k) s = _mm256_add_ps(s, a[k]);
  alignas(32) float out[8];
  _mm256_store_ps(out, s);
  float r = 0;
  for (float v : out) r += v;
  return r;
}

// Baseline x86-64 (SSE2, no FMA): what a default build's vector code can use at best;
// independent multiply and add chains, since the two run on different ports.
__attribute__((noinline)) float muladd_sse(long iters) {
  __m128 a[12];
  for (int k = 0; k < 12; ++k) a[k] = _mm_set1_ps(1.0f + 0.001f * static_cast<float>(k));
  const __m128 b = _mm_set1_ps(0.9999999f), c = _mm_set1_ps(1e-7f);
  for (long i = 0; i < iters; ++i) {
#pragma GCC unroll 6
    for (int k = 0; k < 6; ++k) a[k] = _mm_mul_ps(a[k], b);
#pragma GCC unroll 6
    for (int k = 6; k < 12; ++k) a[k] = _mm_add_ps(a[k], c);
    __asm__ volatile(""
                     : "+x"(a[0]), "+x"(a[1]), "+x"(a[2]), "+x"(a[3]), "+x"(a[4]), "+x"(a[5]), "+x"(a[6]), "+x"(a[7]),
                     "+x"(a[8]), "+x"(a[9]), "+x"(a[10]), "+x"(a[11]));  // keep the chains
  }
  __m128 s = a[0];
  for (int k = 1; k < 12; ++k) s = _mm_add_ps(s, a[k]);
  alignas(16) float out[4];
  _mm_store_ps(out, s);
  return out[0] + out[1] + out[2] + out[3];
}

enum class Isa { avx512, avx2, sse };
double flop_per_iter(Isa isa) { return isa == Isa::avx512 ? 16 * 16 * 2 : isa == Isa::avx2 ? 12 * 8 * 2 : 12 * 4; }
bool supported(Isa isa) {
  __builtin_cpu_init();
  if (isa == Isa::avx512) return __builtin_cpu_supports("avx512f");
  if (isa == Isa::avx2) return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return true;
}
float run_kernel(Isa isa, long iters) {
  // The kernels are pure: without this GCC hoists a repeated call with the same argument.
  benchmark::DoNotOptimize(iters);
  return isa == Isa::avx512 ? fma_avx512(iters) : isa == Isa::avx2 ? fma_avx2(iters) : muladd_sse(iters);
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Best single-core float32 GFLOP/s over the ISAs this CPU has (measured once, ~0.1 s), on
/// thread CPU time like Google Benchmark's rates, so that other processes on the cores do not
/// lower it; the best of 12 short runs, because a virtual machine's core is sometimes slowed
/// for a few milliseconds, and a slowed run would raise every share of the peak.
double peak_gflops() {
  static const double peak = [] {
    double best = 0;
    for (Isa isa : {Isa::avx512, Isa::avx2, Isa::sse}) {
      if (!supported(isa)) continue;
      const long iters = 1'000'000;
      run_kernel(isa, 4 * iters);  // warm-up (clock ramp)
      for (int rep = 0; rep < 12; ++rep) {
        const double t0 = thread_cpu_seconds();
        benchmark::DoNotOptimize(run_kernel(isa, iters));
        const double s = thread_cpu_seconds() - t0;
        best = std::max(best, flop_per_iter(isa) * static_cast<double>(iters) / s / 1e9);
      }
    }
    return best;
  }();
  return peak;
}

void BM_FmaPeak(benchmark::State& st, Isa isa) {
  if (!supported(isa)) {
    st.SkipWithError("this CPU lacks the instruction set");
    return;
  }
  const long iters = 1'000'000;
  for (auto _ : st) benchmark::DoNotOptimize(run_kernel(isa, iters));
  st.counters["GFLOP/s"] = benchmark::Counter(
      flop_per_iter(isa) * static_cast<double>(iters) / 1e9, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_FmaPeak, avx512_fma, Isa::avx512)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FmaPeak, avx2_fma, Isa::avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FmaPeak, sse2_mul_add, Isa::sse)->Unit(benchmark::kMillisecond);

// ---------------------------------------------------------------------------------------------

void flop_counters(benchmark::State& st, double flop, double per_iteration_queries = 1) {
  st.counters["FLOP"] = flop;
  st.counters["GFLOP/s"] =
      benchmark::Counter(flop * per_iteration_queries / 1e9, benchmark::Counter::kIsIterationInvariantRate);
  st.counters["of_peak"] = benchmark::Counter(
      flop * per_iteration_queries / 1e9 / peak_gflops(), benchmark::Counter::kIsIterationInvariantRate);
}

void graph_counters(benchmark::State& st, const GraphInput& in) {
  st.counters["nodes"] = in.num_nodes();
  st.counters["edges"] = in.num_edges();
  st.counters["rows"] = static_cast<double>(in.edge_table.rows());
  st.counters["ns_per_edge"] = benchmark::Counter(1e-9 * static_cast<double>(std::max(in.num_edges(), 1)),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Forward(benchmark::State& st, TargetFlow flow) {
  const ModelConfig c = bench_config(flow);
  Model m(c);
  m.init_random(1);
  const GraphInput in = synthetic_query(c, static_cast<int>(st.range(0)), kRealProfile, 1234);
  Workspace<float> ws;
  m.forward(in, ws);
  for (auto _ : st) benchmark::DoNotOptimize(m.forward(in, ws).data());
  graph_counters(st, in);
  flop_counters(st, flops(c, in.num_nodes(), in.num_edges(), static_cast<double>(in.edge_table.rows())).total());
}
BENCHMARK_CAPTURE(BM_Forward, into_target, TargetFlow::into_target)
    ->Arg(10)
    ->Arg(50)
    ->Arg(200)
    ->Arg(1000)
    ->Arg(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Forward, both_ways, TargetFlow::both_ways)
    ->Arg(10)
    ->Arg(50)
    ->Arg(200)
    ->Arg(1000)
    ->Unit(benchmark::kMicrosecond);

// Many targets in one scene (range(1) of them, e.g. every movable category of the scene): one
// prepare_scene, then forward_target per target. per_target_us includes the amortised prepare.
void BM_ManyTargets(benchmark::State& st) {
  const ModelConfig c = bench_config(TargetFlow::into_target);
  Model m(c);
  m.init_random(1);
  const int N = static_cast<int>(st.range(0)), targets = static_cast<int>(st.range(1));
  const GraphInput in = synthetic_query(c, N, kRealProfile, 1234);
  std::vector<TargetInput> tq;
  for (int t = 0; t < targets; ++t) {
    tq.push_back(target_input(in));
    tq.back().features = synthetic_query(c, 1, kRealProfile, 99 + static_cast<std::uint64_t>(t)).target_features;
  }
  SceneCache<float> cache;
  Workspace<float> ws;
  for (auto _ : st) {
    m.prepare_scene(in, cache);
    for (int t = 0; t < targets; ++t)
      benchmark::DoNotOptimize(m.forward_target(cache, tq[static_cast<std::size_t>(t)], ws).data());
  }
  st.counters["nodes"] = N;
  st.counters["targets"] = targets;
  st.counters["per_target_us"] =
      benchmark::Counter(1e-6 * targets, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ManyTargets)->ArgsProduct({{50, 200, 1000}, {15, 60}})->Unit(benchmark::kMicrosecond);

// One more target against a prepared scene (the marginal cost).
void BM_TargetWithSceneCache(benchmark::State& st) {
  const ModelConfig c = bench_config(TargetFlow::into_target);
  Model m(c);
  m.init_random(1);
  const GraphInput in = synthetic_query(c, static_cast<int>(st.range(0)), kRealProfile, 1234);
  SceneCache<float> cache;
  m.prepare_scene(in, cache);
  Workspace<float> ws;
  for (auto _ : st) benchmark::DoNotOptimize(m.forward_target(cache, target_input(in), ws).data());
  graph_counters(st, in);
}
BENCHMARK(BM_TargetWithSceneCache)->Arg(10)->Arg(50)->Arg(200)->Arg(1000)->Unit(benchmark::kMicrosecond);

void BM_PrepareScene(benchmark::State& st) {
  const ModelConfig c = bench_config(TargetFlow::into_target);
  Model m(c);
  m.init_random(1);
  const GraphInput in = synthetic_query(c, static_cast<int>(st.range(0)), kRealProfile, 1234);
  SceneCache<float> cache;
  for (auto _ : st) m.prepare_scene(in, cache);
  graph_counters(st, in);
}
BENCHMARK(BM_PrepareScene)->Arg(50)->Arg(1000)->Unit(benchmark::kMicrosecond);

// The shipped model (data/models/csg-tl.csgm: both_ways target flow, attributes, pair priors
// everywhere, bilinear head) on synthetic scenes of its widths: T targets of one N-node scene
// by one forward() each (Loop) and by one forward_many() (Batch). per_target_us is the time per
// target; compare Batch/N/T with Loop/N/1 (one target) for the cost of T targets in units of one.
// CSG_BENCH_MODEL=FILE.csgm measures another model (a candidate before it is shipped) with the
// same queries.
std::string shipped_path() {
  const char* other = std::getenv("CSG_BENCH_MODEL");
  return other && *other ? std::string(other) : std::string(CSG_BENCH_SOURCE_DIR "/data/models/csg-tl.csgm");
}

const Model& shipped_model() {
  static const Model m = load_model(shipped_path()).model;
  return m;
}

// The two halves of what csg-localize's weights thread does at start (CsgTlScorer::read_weights):
// read, check and unpack the weights file, then parse its feature options (the pair-count tables).
void BM_StartReadWeights(benchmark::State& st) {
  const std::string path = shipped_path();
  for (auto _ : st) benchmark::DoNotOptimize(load_model(path, Verify::integrity).model.parameters().data());
}
BENCHMARK(BM_StartReadWeights)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_StartParseFeatures(benchmark::State& st) {
  const LoadedModel m = load_model(shipped_path(), Verify::integrity);
  for (auto _ : st) benchmark::DoNotOptimize(FeatureOptions::parse(m.features_json, "weights file").priors.get());
  st.counters["json_bytes"] = static_cast<double>(m.features_json.size());
}
BENCHMARK(BM_StartParseFeatures)->Unit(benchmark::kMillisecond)->MinTime(1.0);

GraphInput shipped_query(int N, std::uint64_t seed) {
  const ModelConfig& c = shipped_model().config();
  GraphInput in = synthetic_query(c, N, kRealProfile, seed);
  std::mt19937_64 rng(seed + 17);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  in.node_attributes = Eigen::MatrixXf::NullaryExpr(N, c.node_attributes, [&] { return u(rng); });
  in.pair_priors = Eigen::MatrixXf::NullaryExpr(N, c.pair_priors, [&] { return u(rng); });
  return in;
}

std::vector<TargetInput> shipped_targets(const GraphInput& scene, int count) {
  std::vector<TargetInput> out;
  for (int t = 0; t < count; ++t) {
    const GraphInput other = shipped_query(scene.num_nodes(), 99 + static_cast<std::uint64_t>(t));
    TargetInput ti{other.target_features, scene.target_edge_feature, other.pair_priors};
    out.push_back(std::move(ti));
  }
  return out;
}

// One whole forward (BasicModel::forward) of the benchmark model (range(0) = 0, both_ways) or the
// shipped one (1) at N = range(1), with the stages timed (Workspace::time_stages): per-stage
// microseconds per query, each stage's share, the whole forward's share of the FMA peak (of_peak,
// from the wall time with timing on; BM_Forward / BM_ShippedForward give it without) and the
// dense products' own share (dense_of_peak: their FLOP over the projections' time).
void BM_ForwardStages(benchmark::State& st) {
  const bool shipped = st.range(0) == 1;
  const int N = static_cast<int>(st.range(1));
  Model bench(bench_config(TargetFlow::both_ways));
  bench.init_random(1);
  const Model& m = shipped ? shipped_model() : bench;
  const GraphInput in = shipped ? shipped_query(N, 1234) : synthetic_query(m.config(), N, kRealProfile, 1234);
  Workspace<float> ws;
  ws.time_stages(true);
  m.forward(in, ws);
  ForwardStageTimes sum;
  for (auto _ : st) {
    benchmark::DoNotOptimize(m.forward(in, ws).data());
    const ForwardStageTimes t = ws.stage_times();
    sum.inputs += t.inputs;
    sum.projections += t.projections;
    sum.gathers += t.gathers;
    sum.attention += t.attention;
    sum.head += t.head;
  }
  const double q = static_cast<double>(st.iterations()), total = sum.total();
  const auto f = flops(m.config(), in.num_nodes(), in.num_edges(), static_cast<double>(in.edge_table.rows()));
  for (const auto& [name, v] : {std::pair<const char*, double>{"inputs", sum.inputs}, {"projections", sum.projections},
           {"gathers", sum.gathers}, {"attention", sum.attention}, {"head", sum.head}}) {
    st.counters[std::string(name) + "_us"] = v / q * 1e6;
    st.counters[std::string(name) + "_share"] = v / total;
  }
  st.counters["dense_of_peak"] = f.dense / (sum.projections / q) / 1e9 / peak_gflops();
  flop_counters(st, f.total());
}
BENCHMARK(BM_ForwardStages)->ArgsProduct({{0, 1}, {50, 1000}})->Unit(benchmark::kMicrosecond);

// The shipped model's whole forward at N = range(0) (no stage timing): its share of the FMA peak.
void BM_ShippedForward(benchmark::State& st) {
  const Model& m = shipped_model();
  const GraphInput in = shipped_query(static_cast<int>(st.range(0)), 1234);
  Workspace<float> ws;
  m.forward(in, ws);
  for (auto _ : st) benchmark::DoNotOptimize(m.forward(in, ws).data());
  graph_counters(st, in);
  flop_counters(
      st, flops(m.config(), in.num_nodes(), in.num_edges(), static_cast<double>(in.edge_table.rows())).total());
}
BENCHMARK(BM_ShippedForward)->Arg(50)->Arg(1000)->Unit(benchmark::kMicrosecond);

void BM_ShippedTargetsLoop(benchmark::State& st) {
  const Model& m = shipped_model();
  const int N = static_cast<int>(st.range(0)), targets = static_cast<int>(st.range(1));
  GraphInput in = shipped_query(N, 1234);
  const auto tq = shipped_targets(in, targets);
  std::vector<GraphInput> full(tq.size(), in);
  for (std::size_t t = 0; t < tq.size(); ++t) {
    full[t].target_features = tq[t].features;
    full[t].pair_priors = tq[t].pair_priors;
  }
  Workspace<float> ws;
  for (auto _ : st)
    for (const GraphInput& q : full) benchmark::DoNotOptimize(m.forward(q, ws).data());
  st.counters["nodes"] = N;
  st.counters["targets"] = targets;
  st.counters["per_target_us"] =
      benchmark::Counter(1e-6 * targets, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ShippedTargetsLoop)->ArgsProduct({{50, 1000}, {1, 30}})->Unit(benchmark::kMicrosecond);

void BM_ShippedTargetsBatch(benchmark::State& st) {
  const Model& m = shipped_model();
  const int N = static_cast<int>(st.range(0)), targets = static_cast<int>(st.range(1));
  const GraphInput in = shipped_query(N, 1234);
  const auto tq = shipped_targets(in, targets);
  Workspace<float> ws;
  for (auto _ : st) benchmark::DoNotOptimize(m.forward_many(in, tq, ws).data());
  st.counters["nodes"] = N;
  st.counters["targets"] = targets;
  st.counters["per_target_us"] =
      benchmark::Counter(1e-6 * targets, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ShippedTargetsBatch)->ArgsProduct({{50, 1000}, {1, 30}})->Unit(benchmark::kMicrosecond);

// 30 targets through forward_many() in groups of G: what the scorer's group size is chosen by.
void BM_ShippedTargetsGroups(benchmark::State& st) {
  const Model& m = shipped_model();
  const int N = static_cast<int>(st.range(0)), G = static_cast<int>(st.range(1)), targets = 30;
  const GraphInput in = shipped_query(N, 1234);
  const auto tq = shipped_targets(in, targets);
  Workspace<float> ws;
  for (auto _ : st)
    for (int b = 0; b < targets; b += G)
      benchmark::DoNotOptimize(m.forward_many(in, std::span(tq).subspan(b, std::min(G, targets - b)), ws).data());
  st.counters["nodes"] = N;
  st.counters["per_target_us"] =
      benchmark::Counter(1e-6 * targets, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ShippedTargetsGroups)->ArgsProduct({{50, 200, 1000}, {1, 2, 4, 8, 16}})->Unit(benchmark::kMicrosecond);

// range(1) targets of one scene the way CsgTlScorer::score_many runs them: a scene_cacheable()
// model prepares the scene once and runs one target pass each; any other goes through
// forward_many() in groups of 8. The "30 targets vs one" ratio is read from this one.
void BM_ShippedTargetsScorer(benchmark::State& st) {
  const Model& m = shipped_model();
  const int N = static_cast<int>(st.range(0)), targets = static_cast<int>(st.range(1));
  const GraphInput in = shipped_query(N, 1234);
  const auto tq = shipped_targets(in, targets);
  Workspace<float> ws;
  SceneCache<float> cache;
  const bool cacheable = m.config().scene_cacheable();
  for (auto _ : st) {
    if (cacheable) {
      m.prepare_scene(in, cache);
      for (const TargetInput& t : tq) benchmark::DoNotOptimize(m.forward_target(cache, t, ws).data());
    } else {
      for (int b = 0; b < targets; b += 8)
        benchmark::DoNotOptimize(m.forward_many(in, std::span(tq).subspan(b, std::min(8, targets - b)), ws).data());
    }
  }
  st.counters["nodes"] = N;
  st.counters["targets"] = targets;
  st.counters["cacheable"] = cacheable ? 1 : 0;
  st.counters["per_target_us"] =
      benchmark::Counter(1e-6 * targets, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ShippedTargetsScorer)->ArgsProduct({{50, 1000}, {1, 30}})->Unit(benchmark::kMicrosecond);

// The dense products of one forward() alone, with the model's GEMM helper and the same shapes
// (row-major activations times [out, in] weights, packed once as the model packs them; the
// caller's column-major edge table): what "half of peak" is judged on.
void BM_DenseProducts(benchmark::State& st) {
  using detail::RowMat;
  const ModelConfig c = bench_config(TargetFlow::into_target);
  const int N = static_cast<int>(st.range(0));
  const GraphInput in = synthetic_query(c, N, kRealProfile, 1234);
  const Eigen::Index n = N + 1, U = in.edge_table.rows(), F = c.node_features, G1 = c.gat_width(), T = c.tc_width();
  const Eigen::Index Dt = c.edge_text_features, Ef = c.tc_edge_width(), M = c.mlp_hidden, D = c.fused_width();
  const RowMat<float> x0 = RowMat<float>::Random(n, F), x1 = RowMat<float>::Random(n, G1),
                      x3 = RowMat<float>::Random(n, T);
  const Eigen::MatrixXf table = Eigen::MatrixXf::Random(U, Dt);
  const RowMat<float> w1 = RowMat<float>::Random(G1, F), w2 = RowMat<float>::Random(G1, G1);
  const RowMat<float> wq = RowMat<float>::Random(4 * T, G1), we = RowMat<float>::Random(T, Ef);
  const RowMat<float> wh = RowMat<float>::Random(M, 2 * D);
  const auto pw = detail::pack_weights(
      {{w1.data(), G1, F}, {w2.data(), G1, G1}, {wq.data(), 4 * T, G1}, {we.data(), T, Ef}, {wh.data(), M, 2 * D}});
  const detail::PackedWeights* p = pw.get();
  RowMat<float> h1(n, G1), h2(n, G1), qkvs(n, 4 * T), ptab(U, T), a(N, M);
  for (auto _ : st) {
    detail::gemm_nt(h1, x0, w1, false, p);
    detail::gemm_nt(h2, x1, w2, false, p);
    detail::gemm_nt(qkvs, x1, wq, false, p);  // the four TC projections, as one [4T, G1] product
    detail::gemm_nt(ptab, table, we.leftCols(Dt), false, p);
    detail::gemm_nt(a, x3.topRows(N), wh.middleCols(D, T), false, p);
    detail::gemm_nt(a, x0.topRows(N), wh.middleCols(D + T, F), true, p);
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  const double dense = flops(c, N, in.num_edges(), static_cast<double>(U)).dense;
  flop_counters(st, dense);
  st.counters["nodes"] = N;
}
BENCHMARK(BM_DenseProducts)->Arg(50)->Arg(1000)->Arg(5000)->Unit(benchmark::kMicrosecond);

// Training throughput: forward + backward (loss_and_gradient, with the trainer's dropout rates)
// over a batch of 32 graphs of N scene nodes, split over range(1) threads as the trainer does
// (one Workspace and one gradient buffer per thread; the calling thread is thread 0).
// graphs_per_s is on wall-clock time (UseRealTime), so it shows what the second thread adds.
void BM_TrainStep(benchmark::State& st) {
  const ModelConfig c = bench_config(TargetFlow::both_ways);
  Model m(c);
  m.init_random(1);
  const int N = static_cast<int>(st.range(0)), threads = static_cast<int>(st.range(1));
  constexpr int kBatch = 32;
  std::vector<GraphInput> batch;
  std::vector<std::vector<float>> labels;
  for (int b = 0; b < kBatch; ++b) {
    batch.push_back(synthetic_query(c, N, kRealProfile, 1234 + static_cast<std::uint64_t>(b)));
    std::vector<float> y(static_cast<std::size_t>(N), 0.0f);
    for (int i = 0; i < N; i += 7) y[static_cast<std::size_t>(i)] = 1.0f;
    labels.push_back(std::move(y));
  }
  const LossOptions loss{2.0, 0.3, 1.0};
  std::vector<Workspace<float>> ws(static_cast<std::size_t>(threads));
  std::vector<std::vector<float>> grad(static_cast<std::size_t>(threads), std::vector<float>(m.num_parameters()));
  auto work = [&](int t) {
    for (int b = t; b < kBatch; b += threads) {
      const TrainingNoise noise{static_cast<std::uint64_t>(b), 0.2f, 0.3f, 0.0f, 0.5f};
      benchmark::DoNotOptimize(
          loss_and_gradient(m, batch[static_cast<std::size_t>(b)], labels[static_cast<std::size_t>(b)], loss,
              ws[static_cast<std::size_t>(t)], grad[static_cast<std::size_t>(t)], noise));
    }
  };
  work(0);
  for (auto _ : st) {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
  }
  st.counters["nodes"] = N;
  st.counters["threads"] = threads;
  st.counters["graphs_per_s"] = benchmark::Counter(kBatch, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TrainStep)->ArgsProduct({{50, 200}, {1, 2}})->UseRealTime()->Unit(benchmark::kMillisecond);

// The generator's degree statistics at each size (compare with csg_bench_degrees).
void BM_SyntheticDegrees(benchmark::State& st) {
  const ModelConfig c = bench_config();
  const int N = static_cast<int>(st.range(0));
  GraphInput in;
  for (auto _ : st) in = synthetic_query(c, N, kRealProfile, 1234);
  std::vector<int> deg(static_cast<std::size_t>(N), 0);
  for (auto d : in.edge_dst) ++deg[static_cast<std::size_t>(d)];
  double s = 0, s2 = 0;
  for (int d : deg) s += d, s2 += static_cast<double>(d) * d;
  const double mean = s / N;
  st.counters["deg_mean"] = mean;
  st.counters["deg_sd"] = std::sqrt(std::max(0.0, s2 / N - mean * mean));
  st.counters["deg_max"] = *std::max_element(deg.begin(), deg.end());
  st.counters["rows"] = static_cast<double>(in.edge_table.rows());
  st.counters["edges"] = in.num_edges();
}
BENCHMARK(BM_SyntheticDegrees)
    ->Arg(10)
    ->Arg(50)
    ->Arg(200)
    ->Arg(1000)
    ->Arg(5000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  // Which kernel variant ran (CSG_CPU caps it; see csg/model/cpu.hpp).
  benchmark::AddCustomContext("csg_cpu_level", csg::model::to_string(csg::model::active_cpu_level()));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
