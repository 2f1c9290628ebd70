// Forward pass of CSG-TL against a brute-force reference written from method.md §3 (plain loops,
// edge lists, no Eigen, no caching), plus structural properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <thread>
#include <vector>

#include "csg/error.hpp"
#include "csg/model/model.hpp"
#include "csg/model/weights_file.hpp"

using namespace csg::model;

namespace {

ModelConfig small_config(bool beta, TargetFlow flow, int G = 0) {
  ModelConfig c;
  c.node_features = 7;
  c.edge_text_features = 5;
  c.edge_numeric_features = G;
  c.gat_heads = 2;
  c.gat_channels = 3;
  c.tc_heads = 3;
  c.tc_channels = 2;
  c.mlp_hidden = 4;
  c.beta = beta;
  c.flow = flow;
  return c;
}

using Vec = std::vector<double>;
using Mat = std::vector<Vec>;

struct Ref {
  const BasicModel<double>& m;
  Mat W(const char* name) const {
    const TensorInfo* t = m.find_tensor(name);
    EXPECT_NE(t, nullptr) << name;
    Mat out(static_cast<std::size_t>(t->rows), Vec(static_cast<std::size_t>(t->cols)));
    for (int r = 0; r < t->rows; ++r)
      for (int c = 0; c < t->cols; ++c)
        out[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] =
            m.parameters()[t->offset + static_cast<std::size_t>(r * t->cols + c)];
    return out;
  }
  static Vec lin(const Mat& w, const Vec& x) {
    Vec y(w.size(), 0.0);
    for (std::size_t r = 0; r < w.size(); ++r)
      for (std::size_t c = 0; c < x.size(); ++c) y[r] += w[r][c] * x[c];
    return y;
  }
  static Vec add(Vec a, const Vec& b) {
    for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
    return a;
  }
};

struct Edge {
  int src, dst;
  Vec feat;  // [edge_table row, numeric]
};

/// Brute force: the graph with the target as node N, per method.md §2-3.
std::vector<double> reference(const BasicModel<double>& model, const GraphInput& in) {
  const ModelConfig& c = model.config();
  const int N = in.num_nodes(), n = N + 1, G = c.edge_numeric_features;
  Ref R{model};
  Mat x(static_cast<std::size_t>(n));
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < c.node_features; ++k) x[static_cast<std::size_t>(i)].push_back(in.node_features(i, k));
  for (int k = 0; k < c.node_features; ++k) x[static_cast<std::size_t>(N)].push_back(in.target_features(k));
  const Mat x_in = x;
  auto table_row = [&](int r) {
    Vec v;
    for (int k = 0; k < in.edge_table.cols(); ++k) v.push_back(in.edge_table(r, k));
    return v;
  };
  std::vector<Edge> edges;
  for (int k = 0; k < in.num_edges(); ++k) {
    Vec f = table_row(in.edge_feature[static_cast<std::size_t>(k)]);
    for (int g = 0; g < G; ++g) f.push_back(in.edge_numeric(k, g));
    edges.push_back({in.edge_src[static_cast<std::size_t>(k)], in.edge_dst[static_cast<std::size_t>(k)], f});
  }
  for (int i = 0; i < N; ++i) {
    Vec f = table_row(in.target_edge_feature[static_cast<std::size_t>(i)]);
    f.resize(f.size() + static_cast<std::size_t>(G), 0.0);  // no numeric attributes on target links
    edges.push_back({i, N, f});
    if (c.flow == TargetFlow::both_ways) edges.push_back({N, i, f});
  }
  auto elu = [](double v) { return v > 0 ? v : std::exp(v) - 1; };
  // Two GATConv layers.
  for (const char* layer : {"gat1", "gat2"}) {
    const std::string p = layer;
    const Mat w = R.W((p + ".lin.weight").c_str()), as = R.W((p + ".att_src").c_str()),
              ad = R.W((p + ".att_dst").c_str()), b = R.W((p + ".bias").c_str());
    const int H = c.gat_heads, C = c.gat_channels;
    Mat h(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) h[static_cast<std::size_t>(i)] = Ref::lin(w, x[static_cast<std::size_t>(i)]);
    auto score = [&](int j, int i, int hh, const Mat& a, int node) {
      (void)j, (void)i;
      double s = 0;
      for (int k = 0; k < C; ++k)
        s += a[static_cast<std::size_t>(hh)][static_cast<std::size_t>(k)] *
             h[static_cast<std::size_t>(node)][static_cast<std::size_t>(hh * C + k)];
      return s;
    };
    Mat out(static_cast<std::size_t>(n), Vec(static_cast<std::size_t>(H * C), 0.0));
    for (int i = 0; i < n; ++i) {
      std::vector<int> nb = {i};
      for (const auto& e : edges)
        if (e.dst == i) nb.push_back(e.src);
      for (int hh = 0; hh < H; ++hh) {
        Vec ex;
        double sum = 0;
        for (int j : nb) {
          double s = score(j, i, hh, as, j) + score(j, i, hh, ad, i);
          s = s > 0 ? s : 0.2 * s;
          ex.push_back(std::exp(s));
          sum += ex.back();
        }
        for (std::size_t t = 0; t < nb.size(); ++t)
          for (int k = 0; k < C; ++k)
            out[static_cast<std::size_t>(i)][static_cast<std::size_t>(hh * C + k)] +=
                ex[t] / sum * h[static_cast<std::size_t>(nb[t])][static_cast<std::size_t>(hh * C + k)];
      }
      for (int k = 0; k < H * C; ++k)
        out[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] =
            elu(out[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] + b[0][static_cast<std::size_t>(k)]);
    }
    x = out;
  }
  // TransformerConv with edge features.
  const int H = c.tc_heads, C = c.tc_channels, T = H * C;
  const Mat wq = R.W("tc.lin_query.weight"), bq = R.W("tc.lin_query.bias"), wk = R.W("tc.lin_key.weight"),
            bk = R.W("tc.lin_key.bias"), wv = R.W("tc.lin_value.weight"), bv = R.W("tc.lin_value.bias"),
            we = R.W("tc.lin_edge.weight"), ws = R.W("tc.lin_skip.weight"), bs = R.W("tc.lin_skip.bias");
  Mat tc(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Vec q = Ref::add(Ref::lin(wq, x[static_cast<std::size_t>(i)]), bq[0]);
    Vec m(static_cast<std::size_t>(T), 0.0);
    std::vector<const Edge*> in_e;
    for (const auto& e : edges)
      if (e.dst == i) in_e.push_back(&e);
    for (int hh = 0; hh < H; ++hh) {
      Vec ex;
      double sum = 0;
      std::vector<Vec> vals;
      for (const Edge* e : in_e) {
        const Vec k =
            Ref::add(Ref::add(Ref::lin(wk, x[static_cast<std::size_t>(e->src)]), bk[0]), Ref::lin(we, e->feat));
        const Vec v =
            Ref::add(Ref::add(Ref::lin(wv, x[static_cast<std::size_t>(e->src)]), bv[0]), Ref::lin(we, e->feat));
        double s = 0;
        for (int t = 0; t < C; ++t)
          s += q[static_cast<std::size_t>(hh * C + t)] * k[static_cast<std::size_t>(hh * C + t)];
        ex.push_back(std::exp(s / std::sqrt(double(C))));
        sum += ex.back();
        vals.push_back(v);
      }
      for (std::size_t t = 0; t < in_e.size(); ++t)
        for (int k = 0; k < C; ++k)
          m[static_cast<std::size_t>(hh * C + k)] += ex[t] / sum * vals[t][static_cast<std::size_t>(hh * C + k)];
    }
    const Vec r = Ref::add(Ref::lin(ws, x[static_cast<std::size_t>(i)]), bs[0]);
    Vec o(static_cast<std::size_t>(T));
    if (c.beta) {
      const Mat wb = R.W("tc.lin_beta.weight");
      double z = 0;
      for (int k = 0; k < T; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        z += wb[0][kk] * m[kk] + wb[0][kk + static_cast<std::size_t>(T)] * r[kk] +
             wb[0][kk + 2 * static_cast<std::size_t>(T)] * (m[kk] - r[kk]);
      }
      const double bt = 1 / (1 + std::exp(-z));
      for (int k = 0; k < T; ++k)
        o[static_cast<std::size_t>(k)] =
            bt * r[static_cast<std::size_t>(k)] + (1 - bt) * m[static_cast<std::size_t>(k)];
    } else {
      o = Ref::add(m, r);
    }
    tc[static_cast<std::size_t>(i)] = o;
  }
  // v̂ = [v*, v]; MLP on [v̂_t, v̂_i]; sigmoid.
  const Mat w1 = R.W("head.lin1.weight"), b1 = R.W("head.lin1.bias"), w2 = R.W("head.lin2.weight"),
            b2 = R.W("head.lin2.bias");
  auto vhat = [&](int i) {
    Vec v = tc[static_cast<std::size_t>(i)];
    v.insert(v.end(), x_in[static_cast<std::size_t>(i)].begin(), x_in[static_cast<std::size_t>(i)].end());
    return v;
  };
  std::vector<double> p;
  for (int i = 0; i < N; ++i) {
    Vec z = vhat(N);
    const Vec vi = vhat(i);
    z.insert(z.end(), vi.begin(), vi.end());
    Vec hdn = Ref::add(Ref::lin(w1, z), b1[0]);
    double logit = b2[0][0];
    for (std::size_t k = 0; k < hdn.size(); ++k) logit += w2[0][k] * std::max(0.0, hdn[k]);
    p.push_back(1 / (1 + std::exp(-logit)));
  }
  return p;
}

struct Case {
  bool beta;
  TargetFlow flow;
  int G;
};

class ForwardVsReference : public ::testing::TestWithParam<Case> {};

TEST_P(ForwardVsReference, MatchesBruteForce) {
  const Case k = GetParam();
  const ModelConfig cfg = small_config(k.beta, k.flow, k.G);
  BasicModel<double> md(cfg);
  md.init_random(11);
  Model mf = md.cast<float>();
  Workspace<double> wd;
  Workspace<float> wf;
  for (int N : {1, 2, 5, 12}) {
    RandomGraphOptions o;
    o.num_nodes = N;
    const GraphInput in = random_graph_input(cfg, o, 100 + static_cast<std::uint64_t>(N));
    const auto want = reference(md, in);
    const auto got = md.forward(in, wd);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << "N=" << N << " i=" << i;
    const auto gotf = mf.forward(in, wf);
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(gotf[i], want[i], 2e-6) << "float N=" << N << " i=" << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Model, ForwardVsReference,
    ::testing::Values(Case{false, TargetFlow::into_target, 0}, Case{true, TargetFlow::into_target, 0},
        Case{false, TargetFlow::both_ways, 0}, Case{true, TargetFlow::both_ways, 2},
        Case{false, TargetFlow::into_target, 3}));

TEST(Model, SceneCacheEqualsFullForward) {
  for (bool beta : {false, true}) {
    const ModelConfig cfg = small_config(beta, TargetFlow::into_target, 2);
    Model m(cfg);
    m.init_random(3);
    RandomGraphOptions o;
    o.num_nodes = 15;
    GraphInput in = random_graph_input(cfg, o, 9);
    SceneCache<float> cache;
    m.prepare_scene(in, cache);
    EXPECT_EQ(cache.num_nodes(), 15);
    Workspace<float> w1, w2;
    for (std::uint64_t t = 0; t < 4; ++t) {
      // a new target: other features and other target-node pair features
      const GraphInput other = random_graph_input(cfg, o, 50 + t);
      in.target_features = other.target_features;
      in.target_edge_feature = other.target_edge_feature;
      in.pair_priors = other.pair_priors;
      const auto full = m.forward(in, w1);
      const std::vector<float> a(full.begin(), full.end());
      const auto fast = m.forward_target(cache, target_input(in), w2);
      ASSERT_EQ(fast.size(), a.size());
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(fast[i], a[i], 1e-6) << "target " << t << " node " << i;
    }
  }
}

// A scene-only input (no target fields, as FeatureBuilder::build_scene gives) prepares the same
// cache: the target row must not be read from the missing fields (an assertion in debug builds).
TEST(Model, SceneCacheFromASceneOnlyInput) {
  const ModelConfig cfg = small_config(false, TargetFlow::into_target, 2);
  Model m(cfg);
  m.init_random(4);
  RandomGraphOptions o;
  o.num_nodes = 12;
  const GraphInput full = random_graph_input(cfg, o, 21);
  GraphInput scene = full;
  scene.target_features.resize(0);
  scene.target_edge_feature.clear();
  SceneCache<float> cache;
  m.prepare_scene(scene, cache);
  Workspace<float> w1, w2;
  const auto a = m.forward(full, w1);
  const std::vector<float> want(a.begin(), a.end());
  const auto fast = m.forward_target(cache, target_input(full), w2);
  ASSERT_EQ(fast.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(fast[i], want[i], 1e-6) << "node " << i;
}

TEST(Model, BothWaysRejectsSceneCache) {
  Model m(small_config(false, TargetFlow::both_ways));
  SceneCache<float> cache;
  RandomGraphOptions o;
  EXPECT_THROW(m.prepare_scene(random_graph_input(m.config(), o, 1), cache), csg::Error);
}

// Relabelling the scene nodes relabels the likelihoods (message passing is permutation-equivariant).
TEST(Model, PermutationEquivariant) {
  const ModelConfig cfg = small_config(true, TargetFlow::both_ways, 1);
  Model m(cfg);
  m.init_random(5);
  RandomGraphOptions o;
  o.num_nodes = 9;
  const GraphInput in = random_graph_input(cfg, o, 77);
  std::vector<int> perm(9);
  std::iota(perm.begin(), perm.end(), 0);
  std::reverse(perm.begin(), perm.end());
  std::swap(perm[2], perm[5]);
  GraphInput pin = in;
  for (int i = 0; i < 9; ++i) {
    pin.node_features.row(perm[static_cast<std::size_t>(i)]) = in.node_features.row(i);
    pin.target_edge_feature[static_cast<std::size_t>(perm[static_cast<std::size_t>(i)])] =
        in.target_edge_feature[static_cast<std::size_t>(i)];
  }
  for (auto& s : pin.edge_src) s = perm[static_cast<std::size_t>(s)];
  for (auto& d : pin.edge_dst) d = perm[static_cast<std::size_t>(d)];
  Workspace<float> w;
  const auto a = m.forward(in, w);
  const std::vector<float> pa(a.begin(), a.end());
  const auto b = m.forward(pin, w);
  for (int i = 0; i < 9; ++i)
    EXPECT_NEAR(b[static_cast<std::size_t>(perm[static_cast<std::size_t>(i)])], pa[static_cast<std::size_t>(i)], 1e-6);
}

// into_target: a scene node's state cannot depend on the target, so changing the target changes
// the likelihoods only through the target's own row; with both_ways the scene states change too.
TEST(Model, FlowModesDiffer) {
  RandomGraphOptions o;
  o.num_nodes = 6;
  const ModelConfig ci = small_config(false, TargetFlow::into_target), cb = small_config(false, TargetFlow::both_ways);
  Model mi(ci), mb(cb);
  mi.init_random(8);
  mb.init_random(8);
  const GraphInput in = random_graph_input(ci, o, 4);
  Workspace<float> w;
  const auto a = mi.forward(in, w);
  const std::vector<float> pa(a.begin(), a.end());
  const auto b = mb.forward(in, w);
  double diff = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) diff += std::abs(b[i] - pa[i]);
  EXPECT_GT(diff, 1e-4);
}

TEST(Model, RejectsBadInput) {
  const ModelConfig cfg = small_config(false, TargetFlow::into_target, 1);
  Model m(cfg);
  RandomGraphOptions o;
  const GraphInput good = random_graph_input(cfg, o, 2);
  Workspace<float> w;
  EXPECT_NO_THROW(m.forward(good, w));
  auto expect_field = [&](GraphInput in, const std::string& field) {
    try {
      m.forward(in, w);
      ADD_FAILURE() << "no error for " << field;
    } catch (const csg::Error& e) {
      EXPECT_EQ(e.code(), csg::ErrorCode::invalid);
      EXPECT_EQ(e.field(), field);
      EXPECT_EQ(e.file(), "GraphInput");
    }
  };
  GraphInput b = good;
  b.edge_dst[1] = 99;
  expect_field(b, "edge_dst[1]");
  b = good;
  b.edge_dst[0] = b.edge_src[0];
  expect_field(b, "edge_dst[0]");
  b = good;
  b.edge_feature[2] = -1;
  expect_field(b, "edge_feature[2]");
  b = good;
  b.target_edge_feature.pop_back();
  expect_field(b, "target_edge_feature");
  b = good;
  b.node_features(3, 2) = std::nanf("");
  expect_field(b, "node_features");
  b = good;
  b.target_features.resize(3);
  expect_field(b, "target_features");
  b = good;
  b.edge_numeric.resize(0, 0);
  expect_field(b, "edge_numeric");
}

TEST(Model, EmptySceneGivesNoOutput) {
  const ModelConfig cfg = small_config(false, TargetFlow::both_ways);
  Model m(cfg);
  m.init_random(1);
  RandomGraphOptions o;
  o.num_nodes = 0;
  Workspace<float> w;
  EXPECT_EQ(m.forward(random_graph_input(cfg, o, 1), w).size(), 0u);
}

}  // namespace

namespace {

// forward() is const: two threads with their own workspaces share one model.
TEST(Model, ConcurrentForwardWithOwnWorkspaces) {
  const ModelConfig cfg = small_config(true, TargetFlow::both_ways, 2);
  Model m(cfg);
  m.init_random(6);
  RandomGraphOptions o;
  o.num_nodes = 30;
  const GraphInput a = random_graph_input(cfg, o, 1), b = random_graph_input(cfg, o, 2);
  Workspace<float> w;
  const auto ra = m.forward(a, w);
  const std::vector<float> want_a(ra.begin(), ra.end());
  const auto rb = m.forward(b, w);
  const std::vector<float> want_b(rb.begin(), rb.end());
  auto run = [&](const GraphInput& in, const std::vector<float>& want, bool* ok) {
    Workspace<float> ws;
    *ok = true;
    for (int rep = 0; rep < 200; ++rep) {
      const auto p = m.forward(in, ws);
      *ok = *ok && std::equal(p.begin(), p.end(), want.begin(), want.end());
    }
  };
  bool ok_a = false, ok_b = false;
  std::thread t1(run, std::cref(a), std::cref(want_a), &ok_a), t2(run, std::cref(b), std::cref(want_b), &ok_b);
  t1.join();
  t2.join();
  EXPECT_TRUE(ok_a);
  EXPECT_TRUE(ok_b);
}

}  // namespace
