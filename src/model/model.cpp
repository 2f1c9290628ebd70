#include "csg/model/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "csg/error.hpp"
#include "model_internal.hpp"

namespace csg::model {

using detail::Buf;
using detail::CMatMap;
using detail::Index;
using detail::MatMap;

const char* to_string(TargetFlow f) noexcept {
  return f == TargetFlow::both_ways ? "both_ways" : "into_target";
}

void ModelConfig::validate(const std::string& file) const {
  auto check = [&](int v, const char* field, int lo) {
    if (v < lo || v > 65536)
      throw Error(ErrorCode::invalid, file, std::string("architecture.") + field,
                  "must be in " + std::to_string(lo) + "..65536, got " + std::to_string(v));
  };
  check(node_features, "node_features", 1);
  check(edge_text_features, "edge_text_features", 1);
  check(edge_numeric_features, "edge_numeric_features", 0);
  check(gat_heads, "gat_heads", 1);
  check(gat_channels, "gat_channels", 1);
  check(tc_heads, "tc_heads", 1);
  check(tc_channels, "tc_channels", 1);
  check(mlp_hidden, "mlp_hidden", 1);
  if (static_cast<long long>(gat_heads) * gat_channels > 65536 || static_cast<long long>(tc_heads) * tc_channels > 65536)
    throw Error(ErrorCode::invalid, file, "architecture", "heads x channels must be at most 65536");
}

std::vector<TensorInfo> tensor_layout(const ModelConfig& c) {
  const int F = c.node_features, G1 = c.gat_width(), T = c.tc_width(), D = c.fused_width();
  std::vector<TensorInfo> t = {
      {"gat1.lin.weight", G1, F, 0},           {"gat1.att_src", c.gat_heads, c.gat_channels, 0},
      {"gat1.att_dst", c.gat_heads, c.gat_channels, 0}, {"gat1.bias", 1, G1, 0},
      {"gat2.lin.weight", G1, G1, 0},          {"gat2.att_src", c.gat_heads, c.gat_channels, 0},
      {"gat2.att_dst", c.gat_heads, c.gat_channels, 0}, {"gat2.bias", 1, G1, 0},
      {"tc.lin_query.weight", T, G1, 0},       {"tc.lin_query.bias", 1, T, 0},
      {"tc.lin_key.weight", T, G1, 0},         {"tc.lin_key.bias", 1, T, 0},
      {"tc.lin_value.weight", T, G1, 0},       {"tc.lin_value.bias", 1, T, 0},
      {"tc.lin_edge.weight", T, c.edge_features(), 0},
      {"tc.lin_skip.weight", T, G1, 0},        {"tc.lin_skip.bias", 1, T, 0},
      {"head.lin1.weight", c.mlp_hidden, 2 * D, 0}, {"head.lin1.bias", 1, c.mlp_hidden, 0},
      {"head.lin2.weight", 1, c.mlp_hidden, 0},     {"head.lin2.bias", 1, 1, 0},
  };
  if (c.beta) t.push_back({"tc.lin_beta.weight", 1, 3 * T, 0});
  std::size_t off = 0;
  for (auto& x : t) {
    x.offset = off;
    off += x.size();
  }
  return t;
}

// ---------------------------------------------------------------------------------------------
// Workspace / SceneCache plumbing

template <typename S> Workspace<S>::Workspace() : impl_(std::make_unique<detail::WorkspaceImpl<S>>()) {}
template <typename S> Workspace<S>::~Workspace() = default;
template <typename S> Workspace<S>::Workspace(Workspace&&) noexcept = default;
template <typename S> Workspace<S>& Workspace<S>::operator=(Workspace&&) noexcept = default;
template <typename S> SceneCache<S>::SceneCache() : impl_(std::make_unique<detail::SceneCacheImpl<S>>()) {}
template <typename S> SceneCache<S>::~SceneCache() = default;
template <typename S> SceneCache<S>::SceneCache(SceneCache&&) noexcept = default;
template <typename S> SceneCache<S>& SceneCache<S>::operator=(SceneCache&&) noexcept = default;
template <typename S> int SceneCache<S>::num_nodes() const noexcept {
  return impl_->ready ? static_cast<int>(impl_->ws.N) : 0;
}

// ---------------------------------------------------------------------------------------------
// Kernels

namespace {

template <typename S> inline S leaky(S x) noexcept { return x > S(0) ? x : S(0.2) * x; }
template <typename S> inline S elu(S x) noexcept { return x > S(0) ? x : std::expm1(x); }
template <typename S> inline S sigmoid(S x) noexcept { return S(1) / (S(1) + std::exp(-x)); }

/// In-place grouped softmax of one destination's scores (PyG: exp(s - max) / (sum + 1e-16)).
template <typename S>
void softmax_column(MatMap<S>& a, Index b, Index e, Index h) noexcept {
  if (b == e) return;
  S mx = -std::numeric_limits<S>::infinity();
  for (Index k = b; k < e; ++k) mx = std::max(mx, a(k, h));
  S sum = 0;
  for (Index k = b; k < e; ++k) {
    a(k, h) = std::exp(a(k, h) - mx);
    sum += a(k, h);
  }
  const S inv = S(1) / (sum + S(1e-16));
  for (Index k = b; k < e; ++k) a(k, h) *= inv;
}

/// GATConv (method.md §3) over graph g, then ELU.
template <typename S>
void gat_forward(const CMatMap<S>& W, const CMatMap<S>& as, const CMatMap<S>& ad, const CMatMap<S>& bias,
                 const MatMap<S>& X, const detail::Graph& g, detail::GatState<S>& st,
                 const S* amask = nullptr) noexcept {
  const Index n = g.n, H = as.rows(), C = as.cols(), HC = H * C;
  auto h = st.h.mat(n, HC);
  detail::gemm_nt(h, X, W, false);
  auto ss = st.ssrc.mat(n, H);
  auto sd = st.sdst.mat(n, H);
  for (Index i = 0; i < n; ++i)
    for (Index hh = 0; hh < H; ++hh) {
      ss(i, hh) = h.row(i).segment(hh * C, C).dot(as.row(hh));
      sd(i, hh) = h.row(i).segment(hh * C, C).dot(ad.row(hh));
    }
  const Index Eg = g.goff[static_cast<std::size_t>(n)];
  auto al = st.alpha.mat(Eg, H);
  auto z = st.z.mat(n, HC);
  auto x = st.x.mat(n, HC);
  for (Index i = 0; i < n; ++i) {
    const Index b = g.goff[static_cast<std::size_t>(i)], e = g.goff[static_cast<std::size_t>(i) + 1];
    for (Index hh = 0; hh < H; ++hh) {
      for (Index k = b; k < e; ++k) al(k, hh) = leaky(ss(g.gsrc[static_cast<std::size_t>(k)], hh) + sd(i, hh));
      softmax_column(al, b, e, hh);
    }
    z.row(i) = bias.row(0);
    for (Index k = b; k < e; ++k) {
      const Index j = g.gsrc[static_cast<std::size_t>(k)];
      for (Index hh = 0; hh < H; ++hh) {
        const S a = amask ? al(k, hh) * amask[k * H + hh] : al(k, hh);
        z.row(i).segment(hh * C, C) += a * h.row(j).segment(hh * C, C);
      }
    }
    x.row(i) = z.row(i).unaryExpr([](S v) { return elu(v); });
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Model

template <typename S>
BasicModel<S>::BasicModel(ModelConfig cfg) : cfg_(cfg), layout_(tensor_layout(cfg)) {
  cfg_.validate("ModelConfig");
  std::size_t n = 0;
  for (const auto& t : layout_) n += t.size();
  params_.assign(n, S(0));
}

template <typename S>
const TensorInfo* BasicModel<S>::find_tensor(const std::string& name) const noexcept {
  for (const auto& t : layout_)
    if (t.name == name) return &t;
  return nullptr;
}

template <typename S>
void BasicModel<S>::init_random(std::uint64_t seed) {
  std::mt19937_64 rng(seed);  // the engine's sequence is fixed by the standard; the mapping below too
  auto uniform = [&](double a) { return (static_cast<double>(rng() >> 11) * 0x1.0p-53 * 2.0 - 1.0) * a; };
  const TensorInfo* last_weight = nullptr;
  for (const auto& t : layout_) {
    double a;
    if (t.name.ends_with("bias")) {
      // fan_in of the layer the bias belongs to (its weight precedes it in the layout)
      a = 1.0 / std::sqrt(static_cast<double>(last_weight ? last_weight->cols : t.cols));
    } else {
      // Glorot-uniform; for att_src / att_dst PyG's glorot uses the last two dims (H, C).
      a = std::sqrt(6.0 / static_cast<double>(t.rows + t.cols));
      if (t.name.ends_with("weight")) last_weight = &t;
    }
    for (std::size_t i = 0; i < t.size(); ++i) params_[t.offset + i] = static_cast<S>(uniform(a));
  }
}

template <typename S>
void BasicModel<S>::validate(const GraphInput& in) const {
  const std::string file = "GraphInput";
  auto fail = [&](const std::string& field, const std::string& problem) {
    throw Error(ErrorCode::invalid, file, field, problem);
  };
  const Index N = in.node_features.rows(), E = static_cast<Index>(in.edge_src.size());
  const Index U = in.edge_table.rows();
  if (N > 0 && in.node_features.cols() != cfg_.node_features)
    fail("node_features", "has " + std::to_string(in.node_features.cols()) + " columns, the model expects " +
                              std::to_string(cfg_.node_features));
  if (in.target_features.size() != cfg_.node_features)
    fail("target_features", "has " + std::to_string(in.target_features.size()) + " entries, the model expects " +
                                std::to_string(cfg_.node_features));
  if (in.edge_table.cols() != cfg_.edge_text_features && U > 0)
    fail("edge_table", "has " + std::to_string(in.edge_table.cols()) + " columns, the model expects " +
                           std::to_string(cfg_.edge_text_features));
  if (static_cast<Index>(in.edge_dst.size()) != E) fail("edge_dst", "must have as many entries as edge_src");
  if (static_cast<Index>(in.edge_feature.size()) != E) fail("edge_feature", "must have one entry per edge");
  if (static_cast<Index>(in.target_edge_feature.size()) != N)
    fail("target_edge_feature", "must have one entry per scene node");
  if (cfg_.edge_numeric_features > 0) {
    if (in.edge_numeric.rows() != E || in.edge_numeric.cols() != cfg_.edge_numeric_features)
      fail("edge_numeric", "must be E x " + std::to_string(cfg_.edge_numeric_features));
    if (!in.edge_numeric.allFinite()) fail("edge_numeric", "contains NaN or infinity");
  } else if (in.edge_numeric.size() != 0) {
    fail("edge_numeric", "the model has no numeric edge attributes; leave it empty");
  }
  if ((E > 0 || N > 0) && U == 0) fail("edge_table", "is empty");
  for (Index k = 0; k < E; ++k) {
    const auto s = in.edge_src[static_cast<std::size_t>(k)], d = in.edge_dst[static_cast<std::size_t>(k)];
    const auto f = in.edge_feature[static_cast<std::size_t>(k)];
    if (s < 0 || s >= N || d < 0 || d >= N || s == d || f < 0 || f >= U) {
      const std::string at = "[" + std::to_string(k) + "]";
      if (s < 0 || s >= N) fail("edge_src" + at, "node index " + std::to_string(s) + " out of range");
      if (d < 0 || d >= N) fail("edge_dst" + at, "node index " + std::to_string(d) + " out of range");
      if (s == d) fail("edge_dst" + at, "self-loop; scene edges must join two different nodes");
      fail("edge_feature" + at, "table row " + std::to_string(f) + " out of range");
    }
  }
  for (Index i = 0; i < N; ++i) {
    const auto f = in.target_edge_feature[static_cast<std::size_t>(i)];
    if (f < 0 || f >= U)
      fail("target_edge_feature[" + std::to_string(i) + "]", "table row " + std::to_string(f) + " out of range");
  }
  if (!in.node_features.allFinite()) fail("node_features", "contains NaN or infinity");
  if (!in.target_features.allFinite()) fail("target_features", "contains NaN or infinity");
  if (!in.edge_table.allFinite()) fail("edge_table", "contains NaN or infinity");
}

namespace {

/// Builds the incoming-edge lists; with_target adds node N and its links per `flow`.
void build_graph(const GraphInput& in, bool with_target, TargetFlow flow, detail::Graph& g) {
  const std::size_t N = static_cast<std::size_t>(in.node_features.rows()), E = in.edge_src.size();
  const std::size_t n = N + (with_target ? 1 : 0);
  const bool back = with_target && flow == TargetFlow::both_ways;
  const std::size_t Et = E + (with_target ? N : 0) + (back ? N : 0);
  g.n = static_cast<Index>(n);
  g.off.assign(n + 1, 0);
  for (std::size_t k = 0; k < E; ++k) ++g.off[static_cast<std::size_t>(in.edge_dst[k]) + 1];
  if (with_target) g.off[N + 1] += static_cast<std::int32_t>(N);
  if (back)
    for (std::size_t i = 0; i < N; ++i) ++g.off[i + 1];
  for (std::size_t i = 0; i < n; ++i) g.off[i + 1] += g.off[i];
  g.src.resize(Et);
  g.row.resize(Et);
  g.num.resize(Et);
  g.goff.resize(n + 1);
  // goff serves as the per-node write cursor first
  for (std::size_t i = 0; i <= n; ++i) g.goff[i] = g.off[i];
  auto put = [&](std::size_t dst, std::int32_t s, std::int32_t r, std::int32_t num) {
    const auto p = static_cast<std::size_t>(g.goff[dst]++);
    g.src[p] = s;
    g.row[p] = r;
    g.num[p] = num;
  };
  for (std::size_t k = 0; k < E; ++k)
    put(static_cast<std::size_t>(in.edge_dst[k]), in.edge_src[k], in.edge_feature[k], static_cast<std::int32_t>(k));
  if (with_target)
    for (std::size_t i = 0; i < N; ++i) put(N, static_cast<std::int32_t>(i), in.target_edge_feature[i], -1);
  if (back)
    for (std::size_t i = 0; i < N; ++i) put(i, static_cast<std::int32_t>(N), in.target_edge_feature[i], -1);
  // GAT lists: the self-loop first, then the same incoming edges.
  g.gsrc.resize(Et + n);
  for (std::size_t i = 0; i <= n; ++i) g.goff[i] = g.off[i] + static_cast<std::int32_t>(i);
  for (std::size_t i = 0; i < n; ++i) {
    auto p = static_cast<std::size_t>(g.goff[i]);
    g.gsrc[p++] = static_cast<std::int32_t>(i);
    for (auto k = g.off[i]; k < g.off[i + 1]; ++k) g.gsrc[p++] = g.src[static_cast<std::size_t>(k)];
  }
}

/// TransformerConv with edge features (method.md §3) over graph g.
template <typename S>
void tc_forward(const ModelConfig& cfg, const detail::Params<S>& P, const MatMap<S>& X, const detail::Graph& g,
                detail::WorkspaceImpl<S>& w, const S* amask = nullptr) noexcept {
  const Index n = g.n, H = cfg.tc_heads, C = cfg.tc_channels, T = H * C;
  const Index Dt = cfg.edge_text_features, G = cfg.edge_numeric_features;
  auto q = w.q.mat(n, T), k = w.k.mat(n, T), v = w.v.mat(n, T), s = w.s.mat(n, T);
  detail::gemm_nt(q, X, P.q_w, false);
  q.rowwise() += P.q_b.row(0);
  detail::gemm_nt(k, X, P.k_w, false);
  k.rowwise() += P.k_b.row(0);
  detail::gemm_nt(v, X, P.v_w, false);
  v.rowwise() += P.v_b.row(0);
  detail::gemm_nt(s, X, P.s_w, false);
  s.rowwise() += P.s_b.row(0);
  // Edge projections once per table row (category pair), the numeric part once per scene edge.
  auto table = w.table.mat(w.U, Dt);
  auto ptab = w.ptab.mat(w.U, T);
  detail::gemm_nt(ptab, table, P.e_w.leftCols(Dt), false);
  auto en = w.enum_.mat(G > 0 ? w.E : 0, T);
  if (G > 0) {
    auto numeric = w.numeric.mat(w.E, G);
    detail::gemm_nt(en, numeric, P.e_w.rightCols(G), false);
  }
  const Index Et = g.off[static_cast<std::size_t>(n)];
  auto al = w.alpha.mat(Et, H);
  auto m = w.m.mat(n, T);
  auto out = w.out.mat(n, T);
  auto beta = w.beta.mat(n, 1);
  const S scale = S(1) / std::sqrt(static_cast<S>(C));
  for (Index i = 0; i < n; ++i) {
    const Index b = g.off[static_cast<std::size_t>(i)], e = g.off[static_cast<std::size_t>(i) + 1];
    for (Index kk = b; kk < e; ++kk) {
      const auto j = g.src[static_cast<std::size_t>(kk)];
      const auto r = g.row[static_cast<std::size_t>(kk)];
      const auto nu = g.num[static_cast<std::size_t>(kk)];
      for (Index h = 0; h < H; ++h) {
        S sc = q.row(i).segment(h * C, C).dot(k.row(j).segment(h * C, C) + ptab.row(r).segment(h * C, C));
        if (nu >= 0 && G > 0) sc += q.row(i).segment(h * C, C).dot(en.row(nu).segment(h * C, C));
        al(kk, h) = sc * scale;
      }
    }
    for (Index h = 0; h < H; ++h) softmax_column(al, b, e, h);
    m.row(i).setZero();
    for (Index kk = b; kk < e; ++kk) {
      const auto j = g.src[static_cast<std::size_t>(kk)];
      const auto r = g.row[static_cast<std::size_t>(kk)];
      const auto nu = g.num[static_cast<std::size_t>(kk)];
      for (Index h = 0; h < H; ++h) {
        const S a = amask ? al(kk, h) * amask[kk * H + h] : al(kk, h);
        m.row(i).segment(h * C, C) += a * (v.row(j).segment(h * C, C) + ptab.row(r).segment(h * C, C));
        if (nu >= 0 && G > 0) m.row(i).segment(h * C, C) += a * en.row(nu).segment(h * C, C);
      }
    }
    if (cfg.beta) {
      // PyG's order: lin_beta([m, x_r, m - x_r]).
      const S zb = m.row(i).dot(P.beta_w.row(0).segment(0, T)) + s.row(i).dot(P.beta_w.row(0).segment(T, T)) +
                   (m.row(i) - s.row(i)).dot(P.beta_w.row(0).segment(2 * T, T));
      const S bt = sigmoid(zb);
      beta(i, 0) = bt;
      out.row(i) = bt * s.row(i) + (S(1) - bt) * m.row(i);
    } else {
      out.row(i) = m.row(i) + s.row(i);
    }
  }
}

template <typename S>
void load_input(const GraphInput& in, bool with_target, detail::WorkspaceImpl<S>& w) {
  const Index N = in.node_features.rows(), F = in.target_features.size();
  w.N = N;
  w.E = static_cast<Index>(in.edge_src.size());
  w.U = in.edge_table.rows();
  auto x0 = w.x0.mat(N + (with_target ? 1 : 0), F);
  if (N > 0) x0.topRows(N) = in.node_features.template cast<S>();
  if (with_target) x0.row(N) = in.target_features.template cast<S>();
  auto table = w.table.mat(w.U, in.edge_table.cols());
  table = in.edge_table.template cast<S>();
  auto numeric = w.numeric.mat(in.edge_numeric.rows(), in.edge_numeric.cols());
  numeric = in.edge_numeric.template cast<S>();
}

/// Scene-node half of the link head's first layer: A_i = W1[:, D:] v̂_i (v̂ = [v*, v]).
template <typename S>
void head_nodes(const ModelConfig& cfg, const detail::Params<S>& P, detail::WorkspaceImpl<S>& w) noexcept {
  const Index N = w.N, T = cfg.tc_width(), F = cfg.node_features, D = T + F, M = cfg.mlp_hidden;
  auto out = w.out.mat(w.g.n, T);
  auto x0 = w.x0.mat(w.g.n, F);
  auto a = w.a.mat(N, M);
  detail::gemm_nt(a, out.topRows(N), P.h1_w.middleCols(D, T), false);
  detail::gemm_nt(a, x0.topRows(N), P.h1_w.middleCols(D + T, F), true);
}

/// Target half a_t = W1[:, :D] v̂_t + b1 (once), then logits and probabilities of every scene
/// node (Eq. 2).
template <typename S, typename Out, typename X0>
void head_target(const ModelConfig& cfg, const detail::Params<S>& P, const Out& out_t, const X0& x0_t,
                 const MatMap<S>& a, detail::WorkspaceImpl<S>& w) noexcept {
  const Index N = a.rows(), T = cfg.tc_width(), F = cfg.node_features, M = cfg.mlp_hidden;
  auto at = w.t_a.mat(1, M);
  at.noalias() = out_t * P.h1_w.leftCols(T).transpose();
  at.noalias() += x0_t * P.h1_w.middleCols(T, F).transpose();
  at += P.h1_b;
  auto hz = w.hz.mat(N, M);
  auto logits = w.logits.mat(N, 1), prob = w.prob.mat(N, 1);
  const S b2 = P.h2_b(0, 0);
  for (Index i = 0; i < N; ++i) {
    hz.row(i) = a.row(i) + at.row(0);
    logits(i, 0) = hz.row(i).cwiseMax(S(0)).dot(P.h2_w.row(0)) + b2;
    prob(i, 0) = sigmoid(logits(i, 0));
  }
}

std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Dropout mask of `count` entries (0 or 1/(1-p)) for layer `stream`: entry i depends only on
/// (seed, stream, i), so the masks of a graph do not depend on which thread draws them.
template <typename S>
const S* draw_mask(Buf<S>& b, Index count, std::uint64_t seed, std::uint64_t stream, float p) {
  auto m = b.mat(count, 1);
  const std::uint64_t base = splitmix64(seed ^ splitmix64(stream));
  const S keep = S(1) / (S(1) - static_cast<S>(p));
  for (Index i = 0; i < count; ++i) {
    const float u = static_cast<float>(splitmix64(base + static_cast<std::uint64_t>(i)) >> 40) * 0x1.0p-24f;
    m(i, 0) = u < p ? S(0) : keep;
  }
  return m.data();
}

}  // namespace

template <typename S>
void detail::forward_graph(const BasicModel<S>& model, const GraphInput& in, WorkspaceImpl<S>& w,
                           const TrainingNoise& noise) {
  const ModelConfig& cfg = model.config();
  const auto P = make_view<Params<S>>(model.tensors(), model.parameters().data());
  load_input(in, true, w);
  build_graph(in, true, cfg.flow, w.g);
  const Index n = w.g.n, N = w.N, F = cfg.node_features, G1 = cfg.gat_width(), T = cfg.tc_width();
  const float pa = noise.attention_dropout, pf = noise.feature_dropout;
  w.drop_att = pa > 0.0f;
  w.drop_feat = pf > 0.0f;
  auto x0 = w.x0.mat(n, F);
  if (w.drop_feat) {
    // In place: nothing downstream needs the undropped input.
    const S* mk = draw_mask(w.x0_mask, n * F, noise.seed, 0, pf);
    for (Index i = 0; i < n * F; ++i) x0.data()[i] *= mk[i];
  }
  // The ELU output stays intact (the backward pass takes its derivative from it); the next
  // layer reads the dropped copy.
  auto layer_out = [&](detail::GatState<S>& st, std::uint64_t stream) -> MatMap<S> {
    auto x = st.x.mat(n, G1);
    if (!w.drop_feat) return x;
    auto xd = st.xd.mat(n, G1);
    const S* mk = draw_mask(st.fmask, n * G1, noise.seed, stream, pf);
    for (Index i = 0; i < n * G1; ++i) xd.data()[i] = x.data()[i] * mk[i];
    return xd;
  };
  const Index Eg = w.g.goff[static_cast<std::size_t>(n)], Et = w.g.off[static_cast<std::size_t>(n)];
  const S* am1 = w.drop_att ? draw_mask(w.gat1.amask, Eg * cfg.gat_heads, noise.seed, 1, pa) : nullptr;
  gat_forward(P.g1_w, P.g1_as, P.g1_ad, P.g1_b, x0, w.g, w.gat1, am1);
  const auto x1 = layer_out(w.gat1, 2);
  const S* am2 = w.drop_att ? draw_mask(w.gat2.amask, Eg * cfg.gat_heads, noise.seed, 3, pa) : nullptr;
  gat_forward(P.g2_w, P.g2_as, P.g2_ad, P.g2_b, x1, w.g, w.gat2, am2);
  const auto x2 = layer_out(w.gat2, 4);
  const S* amt = w.drop_att ? draw_mask(w.tc_amask, Et * cfg.tc_heads, noise.seed, 5, pa) : nullptr;
  tc_forward(cfg, P, x2, w.g, w, amt);
  auto out = w.out.mat(n, T);
  if (w.drop_feat) {
    // In place: the backward pass needs only the dropped v* (and the mask).
    const S* mk = draw_mask(w.out_mask, n * T, noise.seed, 6, pf);
    for (Index i = 0; i < n * T; ++i) out.data()[i] *= mk[i];
  }
  head_nodes(cfg, P, w);
  head_target(cfg, P, out.row(N), x0.row(N), w.a.mat(N, cfg.mlp_hidden), w);
}

template void detail::forward_graph<float>(const BasicModel<float>&, const GraphInput&, detail::WorkspaceImpl<float>&,
                                           const TrainingNoise&);
template void detail::forward_graph<double>(const BasicModel<double>&, const GraphInput&,
                                            detail::WorkspaceImpl<double>&, const TrainingNoise&);

template <typename S>
std::span<const S> BasicModel<S>::forward(const GraphInput& in, Workspace<S>& ws) const {
  validate(in);
  auto& w = ws.impl();
  detail::forward_graph(*this, in, w, TrainingNoise{});
  return {w.prob.v.data(), static_cast<std::size_t>(w.N)};
}

template <typename S>
std::span<const S> BasicModel<S>::last_logits(const Workspace<S>& ws) const noexcept {
  auto& w = const_cast<Workspace<S>&>(ws).impl();
  return {w.logits.v.data(), static_cast<std::size_t>(w.N)};
}

template <typename S>
void BasicModel<S>::prepare_scene(const GraphInput& in, SceneCache<S>& cache) const {
  if (cfg_.flow != TargetFlow::into_target)
    throw Error(ErrorCode::unsupported, "ModelConfig", "flow",
                "per-scene caching needs flow = into_target (with both_ways every node depends on the target)");
  auto& w = cache.impl().ws;
  cache.impl().ready = false;
  // The target fields are ignored; if they do not fit (a scene-only input), a stand-in target is
  // used for validation and loading, which copy the target row too.
  const GraphInput* src = &in;
  GraphInput copy;
  if (in.target_features.size() != cfg_.node_features ||
      static_cast<Index>(in.target_edge_feature.size()) != in.node_features.rows()) {
    copy = in;
    copy.target_features = Eigen::RowVectorXf::Zero(cfg_.node_features);
    copy.target_edge_feature.assign(static_cast<std::size_t>(in.node_features.rows()), 0);
    src = &copy;
  }
  validate(*src);
  const auto P = detail::make_view<detail::Params<S>>(layout_, params_.data());
  load_input(*src, false, w);
  build_graph(*src, false, cfg_.flow, w.g);
  const Index n = w.g.n;
  gat_forward(P.g1_w, P.g1_as, P.g1_ad, P.g1_b, w.x0.mat(n, cfg_.node_features), w.g, w.gat1);
  gat_forward(P.g2_w, P.g2_as, P.g2_ad, P.g2_b, w.gat1.x.mat(n, cfg_.gat_width()), w.g, w.gat2);
  tc_forward(cfg_, P, w.gat2.x.mat(n, cfg_.gat_width()), w.g, w);
  head_nodes(cfg_, P, w);
  cache.impl().ready = true;
}

namespace {

/// The target's row of one GATConv layer (+ ELU): its incoming list is itself + every scene node.
template <typename S, typename XT>
void gat_target(const CMatMap<S>& W, const CMatMap<S>& as, const CMatMap<S>& ad, const CMatMap<S>& bias,
                const XT& xt, const detail::GatState<S>& scene, Index N, detail::WorkspaceImpl<S>& w,
                MatMap<S>& x_out) noexcept {
  const Index H = as.rows(), C = as.cols(), HC = H * C;
  auto& st = const_cast<detail::GatState<S>&>(scene);  // read only; Buf::mat does not grow here
  auto hs = st.h.mat(N, HC);
  auto ss = st.ssrc.mat(N, H);
  auto ht = w.t_h.mat(1, HC);
  ht.noalias() = xt * W.transpose();
  auto al = w.t_alpha.mat(H, N + 1);  // per head: [self, node 0..N-1]
  auto z = w.t_z.mat(1, HC);
  z = bias;
  for (Index h = 0; h < H; ++h) {
    const S sdt = ht.row(0).segment(h * C, C).dot(ad.row(h));
    const S sst = ht.row(0).segment(h * C, C).dot(as.row(h));
    al(h, 0) = leaky(sst + sdt);
    for (Index i = 0; i < N; ++i) al(h, i + 1) = leaky(ss(i, h) + sdt);
    const S mx = al.row(h).maxCoeff();
    al.row(h) = (al.row(h).array() - mx).exp();
    al.row(h) /= al.row(h).sum() + S(1e-16);
    z.row(0).segment(h * C, C) += al(h, 0) * ht.row(0).segment(h * C, C);
    z.row(0).segment(h * C, C).noalias() += al.row(h).tail(N) * hs.middleCols(h * C, C);
  }
  x_out = z.unaryExpr([](S v) { return elu(v); });
}

}  // namespace

template <typename S>
std::span<const S> BasicModel<S>::forward_target(const SceneCache<S>& cache, const Eigen::RowVectorXf& target_features,
                                                 std::span<const std::int32_t> tef, Workspace<S>& ws) const {
  const auto& c = cache.impl();
  if (!c.ready) throw Error(ErrorCode::invalid, "SceneCache", "", "not prepared; call prepare_scene first");
  const Index N = c.ws.N, U = c.ws.U;
  if (target_features.size() != cfg_.node_features)
    throw Error(ErrorCode::invalid, "GraphInput", "target_features",
                "has " + std::to_string(target_features.size()) + " entries, the model expects " +
                    std::to_string(cfg_.node_features));
  if (!target_features.allFinite())
    throw Error(ErrorCode::invalid, "GraphInput", "target_features", "contains NaN or infinity");
  if (static_cast<Index>(tef.size()) != N)
    throw Error(ErrorCode::invalid, "GraphInput", "target_edge_feature", "must have one entry per scene node");
  for (Index i = 0; i < N; ++i)
    if (tef[static_cast<std::size_t>(i)] < 0 || tef[static_cast<std::size_t>(i)] >= U)
      throw Error(ErrorCode::invalid, "GraphInput", "target_edge_feature[" + std::to_string(i) + "]",
                  "table row out of range");
  auto& w = ws.impl();
  auto& cw = const_cast<detail::WorkspaceImpl<S>&>(c.ws);  // read only
  const auto P = detail::make_view<detail::Params<S>>(layout_, params_.data());
  const Index F = cfg_.node_features, G1 = cfg_.gat_width(), H = cfg_.tc_heads, C = cfg_.tc_channels, T = H * C;
  w.N = N;
  auto x0 = w.t_x0.mat(1, F);
  x0 = target_features.template cast<S>();
  auto x1 = w.t_x1.mat(1, G1), x2 = w.t_x2.mat(1, G1);
  gat_target(P.g1_w, P.g1_as, P.g1_ad, P.g1_b, x0, c.ws.gat1, N, w, x1);
  gat_target(P.g2_w, P.g2_as, P.g2_ad, P.g2_b, x1, c.ws.gat2, N, w, x2);
  // TransformerConv row of the target: incoming from every scene node, edge term from the table.
  auto q = w.t_q.mat(1, T), s = w.t_s.mat(1, T);
  q.noalias() = x2 * P.q_w.transpose();
  q += P.q_b;
  s.noalias() = x2 * P.s_w.transpose();
  s += P.s_b;
  auto K = cw.k.mat(N, T), V = cw.v.mat(N, T), ptab = cw.ptab.mat(U, T);
  auto pq = w.t_pq.mat(H, U);  // q_h . Ptab_r,h
  auto al = w.t_alpha.mat(H, N);
  auto wr = w.t_w.mat(H, U);   // attention mass per table row
  auto m = w.t_m.mat(1, T);
  const S scale = S(1) / std::sqrt(static_cast<S>(C));
  for (Index h = 0; h < H; ++h) {
    const auto qh = q.row(0).segment(h * C, C);
    pq.row(h).noalias() = qh * ptab.middleCols(h * C, C).transpose();
    al.row(h).noalias() = qh * K.middleCols(h * C, C).transpose();
    for (Index i = 0; i < N; ++i) al(h, i) = (al(h, i) + pq(h, tef[static_cast<std::size_t>(i)])) * scale;
    if (N > 0) {
      const S mx = al.row(h).maxCoeff();
      al.row(h) = (al.row(h).array() - mx).exp();
      al.row(h) /= al.row(h).sum() + S(1e-16);
    }
    wr.row(h).setZero();
    for (Index i = 0; i < N; ++i) wr(h, tef[static_cast<std::size_t>(i)]) += al(h, i);
    m.row(0).segment(h * C, C).noalias() = al.row(h) * V.middleCols(h * C, C);
    m.row(0).segment(h * C, C).noalias() += wr.row(h) * ptab.middleCols(h * C, C);
  }
  auto out = w.t_out.mat(1, T);
  if (cfg_.beta) {
    const S zb = m.row(0).dot(P.beta_w.row(0).segment(0, T)) + s.row(0).dot(P.beta_w.row(0).segment(T, T)) +
                 (m.row(0) - s.row(0)).dot(P.beta_w.row(0).segment(2 * T, T));
    const S bt = sigmoid(zb);
    out = bt * s + (S(1) - bt) * m;
  } else {
    out = m + s;
  }
  head_target(cfg_, P, out.row(0), x0.row(0), cw.a.mat(N, cfg_.mlp_hidden), w);
  return {w.prob.v.data(), static_cast<std::size_t>(N)};
}

template class BasicModel<float>;
template class BasicModel<double>;
template class Workspace<float>;
template class Workspace<double>;
template class SceneCache<float>;
template class SceneCache<double>;

}  // namespace csg::model
