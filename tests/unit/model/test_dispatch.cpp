// The instruction-set variants of the hot kernels (src/model/dispatch.hpp) against brute-force
// double-precision loops and against the baseline variant, the whole forward pass under every
// variant the CPU has, and the batched forward_many against one forward() per target.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "csg/error.hpp"
#include "csg/model/cpu.hpp"
#include "csg/model/model.hpp"
#include "csg/model/weights_file.hpp"
#include "dispatch.hpp"
#include "kernels.hpp"

using namespace csg::model;
using csg::model::detail::Kernels;

namespace {

constexpr CpuLevel kAllLevels[] = {CpuLevel::baseline, CpuLevel::avx2, CpuLevel::avx512, CpuLevel::neon};

std::vector<CpuLevel> supported_levels() {
  std::vector<CpuLevel> out;
  for (CpuLevel l : kAllLevels)
    if (cpu_supports(l)) out.push_back(l);
  return out;
}

std::vector<float> random_vec(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = u(rng);
  return v;
}

/// Restores the level active before the test.
struct LevelGuard {
  CpuLevel saved = active_cpu_level();
  ~LevelGuard() { set_cpu_level(saved); }
};

TEST(CpuDispatch, NamesRoundTripAndBaselineIsAlwaysThere) {
  for (CpuLevel l : kAllLevels) EXPECT_EQ(parse_cpu_level(to_string(l)), l);
  EXPECT_FALSE(parse_cpu_level("sse9").has_value());
  EXPECT_TRUE(cpu_supports(CpuLevel::baseline));
  EXPECT_TRUE(cpu_supports(active_cpu_level()));
  for (CpuLevel l : supported_levels()) {
    LevelGuard g;
    set_cpu_level(l);
    EXPECT_EQ(active_cpu_level(), l);
    EXPECT_EQ(detail::kernels().level, l);
  }
  for (CpuLevel l : kAllLevels) {
    if (!cpu_supports(l)) {
      EXPECT_THROW(set_cpu_level(l), csg::Error);
    }
  }
  // Each architecture has its own wide variants: x86-64 never reports NEON, AArch64 always does.
#if defined(__x86_64__)
  EXPECT_FALSE(cpu_supports(CpuLevel::neon));
#elif defined(__aarch64__)
  EXPECT_TRUE(cpu_supports(CpuLevel::neon));
  EXPECT_FALSE(cpu_supports(CpuLevel::avx2));
  if (!std::getenv("CSG_CPU")) EXPECT_EQ(active_cpu_level(), CpuLevel::neon) << "the default on AArch64";
#endif
}

// Y (n x M) (+)= A B in the three layouts the model uses (A B^T with [out, in] weights, A^T B of
// the weight gradients, A B of the input gradients), every size class of the blocking (rows
// past a multiple of 6, columns past a panel, depth past a block of 256, empty depth).
TEST(CpuDispatch, GemmOfEveryVariantMatchesABruteForceProduct) {
  const long sizes_n[] = {1, 5, 7, 50}, sizes_m[] = {1, 17, 64, 130}, sizes_k[] = {0, 1, 6, 257, 300};
  std::uint64_t seed = 1;
  for (CpuLevel l : supported_levels()) {
    const Kernels& k = *detail::kernels_for(l);
    for (long n : sizes_n)
      for (long M : sizes_m)
        for (long K : sizes_k)
          for (int layout = 0; layout < 3; ++layout)
            for (bool acc : {false, true}) {
              // Storage: A as n x K (layout 0, 2) or K x n (layout 1); B as M x K (0) or K x M (1, 2).
              const auto a = random_vec(static_cast<std::size_t>(n * K) + 1, seed++);
              const auto b = random_vec(static_cast<std::size_t>(M * K) + 1, seed++);
              const long ldy = M + 3;  // a row stride wider than the block
              std::vector<float> y = random_vec(static_cast<std::size_t>(n * ldy), seed++);
              const std::vector<float> y0 = y;
              long ars = K, acs = 1, brs = 1, bcs = K;
              if (layout == 1) ars = 1, acs = n, brs = M, bcs = 1;
              if (layout == 2) brs = M, bcs = 1;
              k.gemm(n, M, K, a.data(), ars, acs, b.data(), brs, bcs, y.data(), ldy, acc);
              for (long i = 0; i < n; ++i)
                for (long j = 0; j < M; ++j) {
                  double ref = acc ? y0[static_cast<std::size_t>(i * ldy + j)] : 0.0, mag = std::abs(ref);
                  for (long kk = 0; kk < K; ++kk) {
                    const double p = static_cast<double>(a[static_cast<std::size_t>(i * ars + kk * acs)]) *
                                     b[static_cast<std::size_t>(kk * brs + j * bcs)];
                    ref += p;
                    mag += std::abs(p);
                  }
                  ASSERT_NEAR(y[static_cast<std::size_t>(i * ldy + j)], ref, 1e-6 * (mag + 1.0))
                      << to_string(l) << " n=" << n << " M=" << M << " K=" << K << " layout=" << layout
                      << " acc=" << acc;
                }
              for (long i = 0; i < n; ++i)  // the padding past M is untouched
                for (long j = M; j < ldy; ++j)
                  ASSERT_EQ(y[static_cast<std::size_t>(i * ldy + j)], y0[static_cast<std::size_t>(i * ldy + j)]);
            }
  }
}

// gemm_packed over W packed once by pack_nt gives gemm's bits on the unpacked W^T, for column
// ranges of W starting at any column (how the layers multiply by parts of one weight tensor),
// rows past a multiple of 6, a last panel that is partly padding, and depth past a block.
TEST(CpuDispatch, PackedGemmOfEveryVariantIsGemmBitForBit) {
  const long sizes_n[] = {1, 7, 51}, sizes_m[] = {1, 17, 64, 130}, widths[] = {1, 40, 300};
  std::uint64_t seed = 500;
  for (CpuLevel l : supported_levels()) {
    const Kernels& k = *detail::kernels_for(l);
    ASSERT_GT(k.pack_width, 0) << to_string(l);
    for (long M : sizes_m)
      for (long W : widths) {
        const auto w = random_vec(static_cast<std::size_t>(M * W), seed++);
        const long panels = (M + k.pack_width - 1) / k.pack_width;
        std::vector<float> packed(static_cast<std::size_t>(panels * k.pack_width * W) + 1, 7.0f);
        k.pack_nt(M, W, w.data(), W, packed.data());
        EXPECT_EQ(packed.back(), 7.0f) << "pack_nt writes past its size";
        for (long n : sizes_n)
          for (long c0 : {0L, W / 3, W - 1})
            for (long K : {W - c0, (W - c0) / 2})
              for (bool acc : {false, true}) {
                const auto a = random_vec(static_cast<std::size_t>(n * K) + 1, seed++);
                const long ldy = M + 3;
                std::vector<float> want = random_vec(static_cast<std::size_t>(n * ldy), seed++);
                std::vector<float> got = want;
                k.gemm(n, M, K, a.data(), K, 1, w.data() + c0, 1, W, want.data(), ldy, acc);
                k.gemm_packed(
                    n, M, K, a.data(), K, 1, packed.data() + c0 * k.pack_width, W * k.pack_width, got.data(), ldy, acc);
                ASSERT_EQ(got, want) << to_string(l) << " n=" << n << " M=" << M << " W=" << W << " c0=" << c0
                                     << " K=" << K << " acc=" << acc;
              }
      }
  }
}

// Shapes: heads that do not divide the vector width and ones that do (the softmax's whole-vector
// path, with and without a tail), channels that are a multiple of it (the aggregation's register
// blocks, one and two of them) and ones that are not, one incoming edge.
TEST(CpuDispatch, AttentionKernelsOfEveryVariantMatchBruteForce) {
  struct Shape {
    long H, C, deg;
  };
  for (const Shape sh : {Shape{3, 20, 7}, Shape{4, 32, 7}, Shape{4, 32, 1}, Shape{4, 64, 5}, Shape{2, 16, 9},
           Shape{1, 48, 5}, Shape{16, 8, 3}, Shape{8, 4, 7}}) {
    SCOPED_TRACE("H=" + std::to_string(sh.H) + " C=" + std::to_string(sh.C) + " deg=" + std::to_string(sh.deg));
    const long H = sh.H, C = sh.C, T = H * C, nodes = 9, deg = sh.deg;
    const auto q = random_vec(T, 11), K = random_vec(nodes * T, 12), V = random_vec(nodes * T, 13),
               mask = random_vec(deg * H, 15);
    const std::vector<std::int32_t> all_src = {3, 0, 8, 5, 5, 1, 7, 2, 6};
    const std::vector<std::int32_t> src(all_src.begin(), all_src.begin() + deg);
    // The edge rows from their parts (a table row, a numeric row or none, a prior row or none),
    // summed in that order as the kernel's gather does.
    const long U = 4, En = 3, Pn = 2;
    const auto table = random_vec(U * T, 14), numeric = random_vec(En * T, 21), prior = random_vec(Pn * T, 22);
    const std::vector<std::int32_t> all_row = {2, 0, 3, 3, 1, 0, 2, 1, 3}, all_num = {-1, 0, 2, -1, 1, 1, -1, 0, 2},
                                    all_pri = {1, -1, -1, 0, 1, -1, 0, -1, 1};
    std::vector<float> E(static_cast<std::size_t>(deg * T));
    for (long k = 0; k < deg; ++k)
      for (long c = 0; c < T; ++c) {
        float x = table[all_row[k] * T + c];
        if (all_num[k] >= 0) x += numeric[all_num[k] * T + c];
        if (all_pri[k] >= 0) x += prior[all_pri[k] * T + c];
        E[k * T + c] = x;
      }
    const detail::EdgeParts parts{
        table.data(), all_row.data(), numeric.data(), all_num.data(), prior.data(), all_pri.data()};
    const float scale = 0.3f;
    // Brute force: scores, softmax per head, aggregation (with the mask's values as weights).
    std::vector<double> al(deg * H), m(T, 0.0);
    for (long h = 0; h < H; ++h) {
      double mx = -1e300, sum = 0;
      for (long k = 0; k < deg; ++k) {
        double s = 0;
        for (long c = 0; c < C; ++c)
          s += static_cast<double>(q[h * C + c]) *
               (K[src[k] * T + h * C + c] + static_cast<double>(E[k * T + h * C + c]));
        al[k * H + h] = s * scale;
        mx = std::max(mx, al[k * H + h]);
      }
      for (long k = 0; k < deg; ++k) sum += al[k * H + h] = std::exp(al[k * H + h] - mx);
      for (long k = 0; k < deg; ++k) al[k * H + h] /= sum;
      for (long k = 0; k < deg; ++k)
        for (long c = 0; c < C; ++c)
          m[h * C + c] +=
              al[k * H + h] * mask[k * H + h] * (V[src[k] * T + h * C + c] + static_cast<double>(E[k * T + h * C + c]));
    }
    // GATConv: scores from per-node source scores and the node's destination score.
    const auto ss = random_vec(nodes * H, 16), sd = random_vec(H, 17), bias = random_vec(T, 18),
               hm = random_vec(nodes * T, 19);
    std::vector<double> gal(deg * H), z(T);
    for (long c = 0; c < T; ++c) z[c] = bias[c];
    for (long h = 0; h < H; ++h) {
      double mx = -1e300, sum = 0;
      for (long k = 0; k < deg; ++k) {
        const double s = static_cast<double>(ss[src[k] * H + h]) + sd[h];
        gal[k * H + h] = s > 0 ? s : 0.2 * s;
        mx = std::max(mx, gal[k * H + h]);
      }
      for (long k = 0; k < deg; ++k) sum += gal[k * H + h] = std::exp(gal[k * H + h] - mx);
      for (long k = 0; k < deg; ++k) gal[k * H + h] /= sum;
      for (long k = 0; k < deg; ++k)
        for (long c = 0; c < C; ++c) z[h * C + c] += gal[k * H + h] * mask[k * H + h] * hm[src[k] * T + h * C + c];
    }
    const auto w = random_vec(T, 20);
    for (CpuLevel l : supported_levels()) {
      SCOPED_TRACE(to_string(l));
      const Kernels& k = *detail::kernels_for(l);
      for (bool gather : {false, true}) {
        SCOPED_TRACE(gather ? "rows gathered by the kernel" : "rows given");
        std::vector<float> alpha(deg * H), mo(T), rows = E;
        if (gather) std::fill(rows.begin(), rows.end(), std::nanf(""));
        k.tc_attend(H, C, q.data(), K.data(), T, V.data(), T, src.data(), gather ? &parts : nullptr, rows.data(), T,
            deg, scale, alpha.data(), mask.data(), mo.data());
        EXPECT_EQ(rows, E);
        for (long i = 0; i < deg * H; ++i) EXPECT_NEAR(alpha[i], al[i], 1e-6);
        for (long c = 0; c < T; ++c) EXPECT_NEAR(mo[c], m[c], 1e-5);
      }
      std::vector<float> galpha(deg * H), zo(T), xo(T);
      k.gat_attend(H, C, ss.data(), sd.data(), hm.data(), T, src.data(), deg, bias.data(), galpha.data(), mask.data(),
          zo.data(), xo.data());
      for (long i = 0; i < deg * H; ++i) EXPECT_NEAR(galpha[i], gal[i], 1e-6);
      for (long c = 0; c < T; ++c) {
        EXPECT_NEAR(zo[c], z[c], 1e-5);
        EXPECT_NEAR(xo[c], z[c] > 0 ? z[c] : std::expm1(z[c]), 1e-5);
      }
      std::vector<float> logits(nodes);
      k.relu_dot(nodes, T, hm.data(), T, w.data(), 0.5f, logits.data());
      for (long i = 0; i < nodes; ++i) {
        double r = 0.5;
        for (long c = 0; c < T; ++c) r += std::max(0.0f, hm[i * T + c]) * static_cast<double>(w[c]);
        EXPECT_NEAR(logits[i], r, 1e-5);
      }
    }
  }
}

ModelConfig rich_config(TargetFlow flow) {
  ModelConfig c;
  c.node_features = 40;
  c.node_attributes = 3;
  c.pair_priors = 6;
  c.prior_use = kPriorNodeInput | kPriorTargetEdge | kPriorHead | kPriorLogit;
  c.edge_text_features = 24;
  c.edge_numeric_features = 4;
  c.gat_heads = 2;
  c.gat_channels = 16;
  c.tc_heads = 2;
  c.tc_channels = 16;
  c.mlp_hidden = 24;
  c.bilinear_rank = 8;
  c.beta = true;
  c.flow = flow;
  return c;
}

GraphInput rich_input(const ModelConfig& c, int N, std::uint64_t seed) {
  RandomGraphOptions o;
  o.num_nodes = N;
  o.max_degree = 5;
  o.table_rows = 9;
  return random_graph_input(c, o, seed);
}

// The dropout masks of every variant against the formula written out here: entry i is 0 when
// the top 24 bits of splitmix64(base + i), as a fraction of 2^24, are below p, else 1/(1-p).
// Bit-identical in every variant, so a model trains the same on every CPU.
TEST(CpuDispatch, DropoutMaskOfEveryVariantIsTheScalarFormula) {
  auto splitmix = [](std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
  };
  const long counts[] = {0, 1, 7, 15, 16, 17, 33, 1000};
  const float rates[] = {0.0f, 0.2f, 0.5f, 0.9f};
  for (CpuLevel l : supported_levels()) {
    const Kernels& k = *detail::kernels_for(l);
    for (long n : counts)
      for (float p : rates)
        for (std::uint64_t base : {std::uint64_t{0}, std::uint64_t{0xFFFFFFFFFFFFFFF0ull}, std::uint64_t{12345}}) {
          const float keep = 1.0f / (1.0f - p);
          std::vector<float> got(static_cast<std::size_t>(n) + 1, -7.0f);
          k.dropout_mask(n, base, p, keep, got.data());
          std::size_t dropped = 0;
          for (long i = 0; i < n; ++i) {
            const double u = static_cast<double>(splitmix(base + static_cast<std::uint64_t>(i)) >> 40) / 16777216.0;
            const float want = u < static_cast<double>(p) ? 0.0f : keep;
            dropped += want == 0.0f ? 1 : 0;
            ASSERT_EQ(got[static_cast<std::size_t>(i)], want) << to_string(l) << " n " << n << " p " << p << " i " << i;
          }
          EXPECT_EQ(got[static_cast<std::size_t>(n)], -7.0f) << "wrote past the end";
          if (n == 1000) {
            EXPECT_NEAR(static_cast<double>(dropped) / 1000.0, p, 0.05) << to_string(l);
          }
        }
  }
}

// The input check's finite test against std::isfinite, for float and double, with every kind of
// non-finite value and the extremes of the finite ones at each position of short and long blocks.
template <typename M>
void check_all_finite_against_isfinite() {
  using S = typename M::Scalar;
  const S specials[] = {std::numeric_limits<S>::quiet_NaN(), -std::numeric_limits<S>::quiet_NaN(),
      std::numeric_limits<S>::infinity(), -std::numeric_limits<S>::infinity(), std::numeric_limits<S>::max(),
      -std::numeric_limits<S>::max(), std::numeric_limits<S>::denorm_min(), std::numeric_limits<S>::min(), S(-0.0)};
  for (const Eigen::Index rows : {0, 1, 3, 40})
    for (const Eigen::Index cols : {1, 5, 17}) {
      if (M::RowsAtCompileTime == 1 && rows != 1) continue;  // a row vector has one row
      M m = M::Random(rows, cols);
      EXPECT_TRUE(detail::all_finite(m));
      for (Eigen::Index at = 0; at < m.size(); at += std::max<Eigen::Index>(1, m.size() / 7))
        for (const S v : specials) {
          M c = m;
          c.data()[at] = v;
          bool want = true;
          for (Eigen::Index i = 0; i < c.size(); ++i) want = want && std::isfinite(c.data()[i]);
          EXPECT_EQ(detail::all_finite(c), want) << rows << "x" << cols << " at " << at << " value " << v;
        }
    }
}

TEST(InputCheck, AllFiniteAgreesWithIsfinite) {
  check_all_finite_against_isfinite<Eigen::MatrixXf>();
  check_all_finite_against_isfinite<Eigen::MatrixXd>();
  check_all_finite_against_isfinite<Eigen::RowVectorXf>();
}

// The whole forward pass under every variant agrees with the baseline variant to float
// rounding (FMA contraction and reduction order are the only differences).
TEST(CpuDispatch, ModelForwardIsTheSameUnderEveryVariant) {
  for (TargetFlow flow : {TargetFlow::into_target, TargetFlow::both_ways}) {
    const ModelConfig c = rich_config(flow);
    Model m(c);
    m.init_random(5);
    const GraphInput in = rich_input(c, 60, 7);
    LevelGuard g;
    set_cpu_level(CpuLevel::baseline);
    Workspace<float> ws;
    const auto base = m.forward(in, ws);
    const std::vector<float> want(base.begin(), base.end());
    for (CpuLevel l : supported_levels()) {
      set_cpu_level(l);
      const auto got = m.forward(in, ws);
      ASSERT_EQ(got.size(), want.size());
      for (std::size_t i = 0; i < want.size(); ++i)
        EXPECT_NEAR(got[i], want[i], 1e-6 * std::abs(want[i]) + 1e-7) << to_string(l) << " node " << i;
    }
  }
}

// The float model packs its weights at the first forward; a write through parameters() drops the
// packed copy, so the next forward sees the new values (as a model built from them does); a
// copy packs its own; after set_cpu_level the old layout is not used.
TEST(PackedWeights, FollowTheParametersAndTheActiveKernels) {
  const ModelConfig c = rich_config(TargetFlow::both_ways);
  Model m(c);
  m.init_random(5);
  const GraphInput in = rich_input(c, 60, 7);
  auto forward = [&](const Model& model) {
    Workspace<float> ws;
    const auto p = model.forward(in, ws);
    return std::vector<float>(p.begin(), p.end());
  };
  const std::vector<float> before = forward(m);
  ASSERT_NE(m.packed_weights(), nullptr);
  for (float& x : m.parameters()) x *= 0.75f;
  const std::vector<float> after = forward(m);
  Model fresh(c);
  std::copy(m.parameters().begin(), m.parameters().end(), fresh.parameters().begin());
  EXPECT_EQ(after, forward(fresh));
  EXPECT_NE(after, before);
  const Model copy = m;  // NOLINT(performance-unnecessary-copy-initialization): the copy is the test
  EXPECT_NE(copy.packed_weights(), m.packed_weights());
  EXPECT_EQ(forward(copy), after);
  const auto levels = supported_levels();
  if (levels.size() < 2) GTEST_SKIP() << "one instruction set on this CPU: no other layout to switch to";
  LevelGuard g;
  const Model& packed_once = m;  // const: parameters() would drop the packed copy
  for (CpuLevel l : levels) {
    set_cpu_level(l);
    Model packed_here(c);
    std::copy(packed_once.parameters().begin(), packed_once.parameters().end(), packed_here.parameters().begin());
    EXPECT_EQ(forward(packed_once), forward(packed_here)) << to_string(l) << ": m was packed for another variant";
  }
}

// forward_many on T targets equals one forward() per target (the full input of that target).
TEST(ForwardMany, EqualsOneForwardPerTarget) {
  for (TargetFlow flow : {TargetFlow::into_target, TargetFlow::both_ways})
    for (int variant = 0; variant < 2; ++variant) {
      ModelConfig c = rich_config(flow);
      if (variant == 1) {  // the paper's head and inputs: no attributes, priors or bilinear term
        c.node_attributes = 0;
        c.pair_priors = 0;
        c.prior_use = kPriorNone;
        c.bilinear_rank = 0;
        c.beta = false;
      }
      Model m(c);
      m.init_random(3);
      const GraphInput scene = rich_input(c, 23, 9);
      std::vector<TargetInput> targets;
      for (int t = 0; t < 5; ++t) {
        const GraphInput other = rich_input(c, 23, 100 + static_cast<std::uint64_t>(t));
        TargetInput ti{other.target_features, other.target_edge_feature, other.pair_priors};
        for (auto& f : ti.edge_feature) f %= static_cast<std::int32_t>(scene.edge_table.rows());
        targets.push_back(ti);
      }
      Workspace<float> ws, ws1;
      const auto many = m.forward_many(scene, targets, ws);
      ASSERT_EQ(many.size(), targets.size() * 23);
      for (std::size_t t = 0; t < targets.size(); ++t) {
        GraphInput full = scene;
        full.target_features = targets[t].features;
        full.target_edge_feature = targets[t].edge_feature;
        full.pair_priors = targets[t].pair_priors;
        const auto one = m.forward(full, ws1);
        for (std::size_t i = 0; i < one.size(); ++i)
          EXPECT_NEAR(many[t * 23 + i], one[i], 1e-6 * std::abs(one[i]) + 1e-7)
              << to_string(flow) << " variant " << variant << " target " << t << " node " << i;
      }
      // Fewer targets on the same workspace (buffers only grow) and none at all.
      const auto two = m.forward_many(scene, std::span(targets).first(2), ws);
      ASSERT_EQ(two.size(), 2u * 23);
      EXPECT_TRUE(m.forward_many(scene, {}, ws).empty());
    }
}

TEST(ForwardMany, RejectsABadTargetNamingIt) {
  const ModelConfig c = rich_config(TargetFlow::both_ways);
  Model m(c);
  const GraphInput scene = rich_input(c, 10, 2);
  std::vector<TargetInput> targets(2, target_input(scene));
  targets[1].edge_feature.pop_back();
  Workspace<float> ws;
  try {
    m.forward_many(scene, targets, ws);
    FAIL() << "no error";
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.file(), "targets[1]");
    EXPECT_EQ(e.field(), "edge_feature");
  }
}

}  // namespace
