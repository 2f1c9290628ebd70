#include "csg/model/model.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "csg/error.hpp"
#include "workspace.hpp"

namespace csg::model {

using detail::Buf;
using detail::CMatMap;
using detail::Index;
using detail::MatMap;

const char* to_string(TargetFlow f) noexcept { return f == TargetFlow::both_ways ? "both_ways" : "into_target"; }

bool parse_target_flow(std::string_view s, TargetFlow& out) noexcept {
  if (s == "into_target")
    out = TargetFlow::into_target;
  else if (s == "both_ways")
    out = TargetFlow::both_ways;
  else
    return false;
  return true;
}

namespace {
constexpr std::pair<PriorUse, const char*> kPriorNames[] = {
    {kPriorNodeInput, "node_input"}, {kPriorTargetEdge, "target_edge"}, {kPriorHead, "head"}, {kPriorLogit, "logit"}};
}

std::string prior_use_to_string(std::uint8_t use) {
  std::string s;
  for (const auto& [bit, name] : kPriorNames)
    if (use & bit) {
      if (!s.empty()) s += '+';
      s += name;
    }
  return s.empty() ? "none" : s;
}

bool parse_prior_use(std::string_view s, std::uint8_t& out) noexcept {
  std::uint8_t v = 0;
  while (!s.empty()) {
    const auto cut = s.find_first_of("+,");
    const std::string_view part = s.substr(0, cut);
    bool found = part == "none";
    for (const auto& [bit, name] : kPriorNames)
      if (part == name) {
        v |= bit;
        found = true;
      }
    if (!found) return false;
    if (cut == std::string_view::npos) break;
    s.remove_prefix(cut + 1);
  }
  out = v;
  return true;
}

void ModelConfig::validate(const std::string& file) const {
  auto check = [&](int v, const char* field, int lo, int hi) {
    if (v < lo || v > hi)
      throw Error(ErrorCode::invalid, file, std::string("architecture.") + field,
          "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + std::to_string(v));
  };
  check(node_features, "node_features", 1, 65536);
  check(node_attributes, "node_attributes", 0, 4096);
  check(pair_priors, "pair_priors", 0, 4096);
  check(knowledge_features, "knowledge_features", 0, pair_priors);
  check(edge_text_features, "edge_text_features", 1, 65536);
  check(edge_numeric_features, "edge_numeric_features", 0, 65536);
  check(gat_layers, "gat_layers", 0, detail::kMaxGatLayers);
  check(gat_heads, "gat_heads", 1, 65536);
  check(gat_channels, "gat_channels", 1, 65536);
  check(tc_heads, "tc_heads", 1, 65536);
  check(tc_channels, "tc_channels", 1, 65536);
  check(mlp_hidden, "mlp_hidden", 1, 65536);
  check(bilinear_rank, "bilinear_rank", 0, 65536);
  if (static_cast<long long>(gat_heads) * gat_channels > 65536 ||
      static_cast<long long>(tc_heads) * tc_channels > 65536)
    throw Error(ErrorCode::invalid, file, "architecture", "heads x channels must be at most 65536");
  if (prior_use & ~(kPriorNodeInput | kPriorTargetEdge | kPriorHead | kPriorLogit))
    throw Error(ErrorCode::invalid, file, "architecture.prior_use", "unknown bits");
  if (pair_priors == 0 && prior_use != kPriorNone)
    throw Error(ErrorCode::invalid, file, "architecture.prior_use",
        "is " + prior_use_to_string(prior_use) + " but the model has no pair priors");
  if (pair_priors > 0 && prior_use == kPriorNone)
    throw Error(ErrorCode::invalid, file, "architecture.prior_use", "the model has pair priors but uses them nowhere");
  if ((prior_use & kPriorLogit) && (pair_priors - knowledge_features) % 3 != 0)
    throw Error(ErrorCode::invalid, file, "architecture.pair_priors",
        "the prior logit term needs blocks of 3 (log-odds, log trials, seen) per prior table before the " +
            std::to_string(knowledge_features) + " knowledge-match columns");
}

ModelConfig paper_config(int node_features, int edge_text_features, int edge_numeric_features, TargetFlow flow) {
  ModelConfig c;
  c.node_features = node_features;
  c.edge_text_features = edge_text_features;
  c.edge_numeric_features = edge_numeric_features;
  c.flow = flow;
  return c;
}

std::vector<TensorInfo> tensor_layout(const ModelConfig& cfg) {
  std::vector<TensorInfo> out;
  std::size_t off = 0;
  for (const auto& s : detail::tensor_specs(cfg)) {
    out.push_back({s.name, s.rows, s.cols, off});
    off += out.back().size();
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Workspace / SceneCache plumbing

template <typename S>
Workspace<S>::Workspace() : impl_(std::make_unique<detail::WorkspaceImpl<S>>()) {}
template <typename S>
Workspace<S>::~Workspace() = default;
template <typename S>
Workspace<S>::Workspace(Workspace&&) noexcept = default;
template <typename S>
Workspace<S>& Workspace<S>::operator=(Workspace&&) noexcept = default;
template <typename S>
void Workspace<S>::time_stages(bool on) noexcept {
  impl_->clock.on = on;
  impl_->clock.ns.fill(0);
}
template <typename S>
ForwardStageTimes Workspace<S>::stage_times() const noexcept {
  const auto& ns = impl_->clock.ns;
  using C = detail::StageClock;
  const auto seconds = [&ns](C::Stage s) { return static_cast<double>(ns[s]) * 1e-9; };
  return {seconds(C::inputs), seconds(C::projections), seconds(C::gathers), seconds(C::attention), seconds(C::head)};
}
template <typename S>
SceneCache<S>::SceneCache() : impl_(std::make_unique<detail::SceneCacheImpl<S>>()) {}
template <typename S>
SceneCache<S>::~SceneCache() = default;
template <typename S>
SceneCache<S>::SceneCache(SceneCache&&) noexcept = default;
template <typename S>
SceneCache<S>& SceneCache<S>::operator=(SceneCache&&) noexcept = default;
template <typename S>
int SceneCache<S>::num_nodes() const noexcept {
  return impl_->ready ? static_cast<int>(impl_->ws.N) : 0;
}

// ---------------------------------------------------------------------------------------------
// Model

template <typename S>
BasicModel<S>::BasicModel(ModelConfig cfg) : cfg_(cfg) {
  cfg_.validate("ModelConfig");
  layout_ = tensor_layout(cfg_);
  std::size_t n = 0;
  for (const auto& t : layout_) n += t.size();
  params_.assign(n, S(0));
}

template <typename S>
const detail::PackedWeights* BasicModel<S>::packed_weights() const {
  if constexpr (std::is_same_v<S, float>)
    return &pack_.get(cfg_, params_.data());
  else
    return nullptr;
}

template <typename S>
const TensorInfo* BasicModel<S>::find_tensor(const std::string& name) const noexcept {
  for (const auto& t : layout_)
    if (t.name == name) return &t;
  return nullptr;
}

template <typename S>
void BasicModel<S>::set_calibration(const Calibration& c) {
  if (!(c.scale > 0 && std::isfinite(c.scale) && std::isfinite(c.bias) && std::isfinite(c.log_items)))
    throw Error(ErrorCode::invalid, "Calibration", "scale", "must be a positive finite number, and bias finite");
  calib_ = c;
}

template <typename S>
void BasicModel<S>::init_random(std::uint64_t seed) {
  pack_.reset();
  std::mt19937_64 rng(seed);  // the engine's sequence is fixed by the standard; the mapping below too
  auto uniform = [&](double a) { return (static_cast<double>(rng() >> 11) * 0x1.0p-53 * 2.0 - 1.0) * a; };
  int fan_in = 1;
  std::size_t off = 0;
  for (const auto& t : detail::tensor_specs(cfg_)) {
    const std::size_t size = static_cast<std::size_t>(t.rows) * static_cast<std::size_t>(t.cols);
    for (std::size_t i = 0; i < size; ++i) {
      double v = 0;
      switch (t.init) {
        case detail::Init::glorot: v = uniform(std::sqrt(6.0 / static_cast<double>(t.rows + t.cols))); break;
        case detail::Init::bias: v = uniform(1.0 / std::sqrt(static_cast<double>(fan_in))); break;
        case detail::Init::prior_logit: {
          // 1/T on each of the T tables' log-odds, 1 on "receptacle named" (the first knowledge
          // column): an untrained model ranks like the priors and the lists.
          const auto tables = static_cast<std::size_t>(cfg_.pair_priors - cfg_.knowledge_features);
          if (i < tables)
            v = i % 3 == 0 ? 3.0 / static_cast<double>(tables) : 0.0;
          else
            v = i == tables ? 1.0 : 0.0;
          break;
        }
      }
      params_[off + i] = static_cast<S>(v);
    }
    if (std::string_view(t.name).ends_with("weight")) fan_in = t.cols;  // the bias that follows belongs to this weight
    off += size;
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
  auto width = [&](const Eigen::MatrixXf& m, const char* field, int want) {
    if (m.rows() != N && !(want == 0 && m.size() == 0))
      fail(field, "has " + std::to_string(m.rows()) + " rows for " + std::to_string(N) + " scene nodes");
    if (N > 0 && m.cols() != want && !(want == 0 && m.size() == 0))
      fail(field, "has " + std::to_string(m.cols()) + " columns, the model expects " + std::to_string(want));
    if (!detail::all_finite(m)) fail(field, "contains NaN or infinity");
  };
  if (N > 0 && in.node_features.cols() != cfg_.node_features)
    fail("node_features", "has " + std::to_string(in.node_features.cols()) + " columns, the model expects " +
                              std::to_string(cfg_.node_features));
  if (in.target_features.size() != cfg_.node_features)
    fail("target_features", "has " + std::to_string(in.target_features.size()) + " entries, the model expects " +
                                std::to_string(cfg_.node_features));
  if (in.scored < -1 || in.scored > N)
    fail("scored", "must be -1 or in 0.." + std::to_string(N) + ", got " + std::to_string(in.scored));
  width(in.node_attributes, "node_attributes", cfg_.node_attributes);
  width(in.pair_priors, "pair_priors", cfg_.pair_priors);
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
    if (!detail::all_finite(in.edge_numeric)) fail("edge_numeric", "contains NaN or infinity");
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
  if (!detail::all_finite(in.node_features)) fail("node_features", "contains NaN or infinity");
  if (!detail::all_finite(in.target_features)) fail("target_features", "contains NaN or infinity");
  if (!detail::all_finite(in.edge_table)) fail("edge_table", "contains NaN or infinity");
}

namespace {

/// x0 rows: [x_i, attributes_i, priors_i if kPriorNodeInput] for the N scene nodes and, with the
/// target, row N = [x_t, 0, 0].
template <typename S>
void load_x0(const ModelConfig& cfg, const GraphInput& in, bool with_target, detail::WorkspaceImpl<S>& w) {
  const Index N = in.node_features.rows(), F = cfg.node_features, A = cfg.node_attributes;
  const Index Pn = cfg.uses(kPriorNodeInput) ? cfg.pair_priors : 0;
  auto x0 = w.x0.mat(N + (with_target ? 1 : 0), F + A + Pn);
  if (N > 0) {
    x0.topRows(N).leftCols(F) = in.node_features.template cast<S>();
    if (A > 0) x0.topRows(N).middleCols(F, A) = in.node_attributes.template cast<S>();
    if (Pn > 0) x0.topRows(N).rightCols(Pn) = in.pair_priors.template cast<S>();
  }
  if (with_target) {
    x0.row(N).leftCols(F) = in.target_features.template cast<S>();
    x0.row(N).tail(A + Pn).setZero();
  }
  w.N = N;
}

void validate_target(const ModelConfig& cfg, const TargetInput& t, Index N, Index U, const std::string& file) {
  if (t.features.size() != cfg.node_features)
    throw Error(ErrorCode::invalid, file, "features",
        "has " + std::to_string(t.features.size()) + " entries, the model expects " +
            std::to_string(cfg.node_features));
  if (!detail::all_finite(t.features)) throw Error(ErrorCode::invalid, file, "features", "contains NaN or infinity");
  if (static_cast<Index>(t.edge_feature.size()) != N)
    throw Error(ErrorCode::invalid, file, "edge_feature", "must have one entry per scene node");
  for (Index i = 0; i < N; ++i)
    if (t.edge_feature[static_cast<std::size_t>(i)] < 0 || t.edge_feature[static_cast<std::size_t>(i)] >= U)
      throw Error(ErrorCode::invalid, file, "edge_feature[" + std::to_string(i) + "]", "table row out of range");
  if (cfg.pair_priors > 0 && (t.pair_priors.rows() != N || t.pair_priors.cols() != cfg.pair_priors))
    throw Error(ErrorCode::invalid, file, "pair_priors", "must be N x " + std::to_string(cfg.pair_priors));
  if (!detail::all_finite(t.pair_priors))
    throw Error(ErrorCode::invalid, file, "pair_priors", "contains NaN or infinity");
}

/// `in` itself if its target fields fit `cfg`, else `copy` = `in` with a stand-in target, so that
/// a scene-only input can be validated.
const GraphInput& with_stand_in_target(const ModelConfig& cfg, const GraphInput& in, GraphInput& copy) {
  if (in.target_features.size() == cfg.node_features &&
      static_cast<Index>(in.target_edge_feature.size()) == in.node_features.rows() &&
      (cfg.pair_priors == 0 || in.pair_priors.rows() == in.node_features.rows()))
    return in;
  copy = in;
  copy.target_features = Eigen::RowVectorXf::Zero(cfg.node_features);
  copy.target_edge_feature.assign(static_cast<std::size_t>(in.node_features.rows()), 0);
  if (cfg.pair_priors > 0) copy.pair_priors = Eigen::MatrixXf::Zero(in.node_features.rows(), cfg.pair_priors);
  return copy;
}

/// v̂ = [v*, x, attributes] for the first `rows` rows.
template <typename S>
void fuse(const ModelConfig& cfg, detail::WorkspaceImpl<S>& w, Index rows) noexcept {
  const Index T = cfg.tc_width(), FA = cfg.node_features + cfg.node_attributes;
  auto vhat = w.vhat.mat(rows, T + FA);
  vhat.leftCols(T) = w.tc.out.view(rows, T);
  vhat.rightCols(FA) = w.x0.view(rows, cfg.input_width()).leftCols(FA);
}

}  // namespace

template <typename S>
void detail::forward_graph(
    const BasicModel<S>& model, const GraphInput& in, WorkspaceImpl<S>& w, const TrainingNoise& noise) {
  const ModelConfig& cfg = model.config();
  const auto P = make_tensors<CMatMap<S>>(cfg, model.parameters().data(), model.packed_weights());
  StageClock& clock = w.clock;
  clock.start();
  load_x0(cfg, in, true, w);
  tc_load(cfg, in, w.tc);
  build_graph(in, true, cfg.flow, w.g);
  clock.lap(StageClock::inputs);
  const Index n = w.g.n, N = w.N, G1 = cfg.gat_width(), T = cfg.tc_width();
  const float pa = noise.attention_dropout, pf = noise.feature_dropout, pi = noise.input_dropout;
  using detail::splitmix64;
  w.drop_in = pi > 0.0f;
  w.drop_att = pa > 0.0f;
  w.drop_feat = pf > 0.0f;
  auto x0 = w.x0.mat(n, cfg.input_width());
  // In place: nothing downstream needs the undropped input.
  if (w.drop_in) apply_mask(x0, draw_mask(w.x0_mask, x0.size(), noise.seed, 0, pi));
  const Index Eg = w.g.goff[static_cast<std::size_t>(n)], Et = w.g.off[static_cast<std::size_t>(n)];
  MatMap<S> X = x0;
  for (int l = 0; l < cfg.gat_layers; ++l) {
    auto& st = w.gat[static_cast<std::size_t>(l)];
    const auto stream = static_cast<std::uint64_t>(2 * l);
    const S* am = w.drop_att ? draw_mask(st.amask, Eg * cfg.gat_heads, noise.seed, stream + 1, pa) : nullptr;
    detail::gat_forward(P.gat[static_cast<std::size_t>(l)], X, w.g, st, am, &clock);
    // The ELU output stays intact (the backward pass takes its slope from it); the next layer
    // reads the dropped copy.
    new (&X) MatMap<S>(st.x.view(n, G1));
    if (w.drop_feat) {
      auto xd = st.xd.mat(n, G1);
      const S* mk = draw_mask(st.fmask, n * G1, noise.seed, stream + 2, pf);
      for (Index i = 0; i < n * G1; ++i) xd.data()[i] = X.data()[i] * mk[i];
      new (&X) MatMap<S>(xd);
    }
  }
  const auto tstream = static_cast<std::uint64_t>(2 * cfg.gat_layers);
  const S* amt = w.drop_att ? draw_mask(w.tc.amask, Et * cfg.tc_heads, noise.seed, tstream + 1, pa) : nullptr;
  tc_forward(cfg, P.tc, X, w.g, w.tc, amt, &clock);
  const float pc = noise.context_dropout;
  w.drop_out = w.drop_feat || pc > 0.0f;
  if (w.drop_out) {
    // In place: the backward pass needs only the dropped v* (and the mask).
    auto mask = w.out_mask.mat(n * T, 1);
    if (w.drop_feat)
      draw_mask(w.out_mask, n * T, noise.seed, tstream + 2, pf);
    else
      mask.setOnes();
    if (pc > 0.0f) {
      const float u = static_cast<float>(splitmix64(noise.seed ^ splitmix64(tstream + 3)) >> 40) * 0x1.0p-24f;
      mask *= u < pc ? S(0) : S(1) / (S(1) - static_cast<S>(pc));
    }
    auto out = w.tc.out.view(n, T);
    apply_mask(out, mask.data());
  }
  fuse(cfg, w, n);
  auto vhat = w.vhat.view(n, cfg.fused_width());
  head_nodes(cfg, P.head, MatMap<S>(vhat.data(), N, vhat.cols()), w.head);
  auto vt = MatMap<S>(vhat.data() + N * vhat.cols(), 1, vhat.cols());
  head_target(cfg, P.head, vt, w.head, N, in.pair_priors, model.calibration(), in.num_scored(), w.head);
  clock.lap(StageClock::head);
}

template void detail::forward_graph<float>(
    const BasicModel<float>&, const GraphInput&, detail::WorkspaceImpl<float>&, const TrainingNoise&);
template void detail::forward_graph<double>(
    const BasicModel<double>&, const GraphInput&, detail::WorkspaceImpl<double>&, const TrainingNoise&);

template <typename S>
std::span<const S> BasicModel<S>::forward(const GraphInput& in, Workspace<S>& ws) const {
  validate(in);
  return detail::forward_validated(*this, in, ws.impl());
}

template <typename S>
std::span<const S> BasicModel<S>::last_logits(const Workspace<S>& ws) const noexcept {
  auto& w = const_cast<Workspace<S>&>(ws).impl();
  return {w.head.logits.v.data(), static_cast<std::size_t>(w.N)};
}

template <typename S>
void BasicModel<S>::prepare_scene(const GraphInput& in, SceneCache<S>& cache) const {
  if (!cfg_.scene_cacheable())
    throw Error(ErrorCode::unsupported, "ModelConfig", "flow",
        "per-scene caching needs flow = into_target and no node-input priors (otherwise every node "
        "depends on the target)");
  auto& w = cache.impl().ws;
  cache.impl().ready = false;
  // The target fields are ignored; if they do not fit (a scene-only input), a stand-in target is
  // used for validation.
  GraphInput copy;
  const GraphInput* src = &with_stand_in_target(cfg_, in, copy);
  validate(*src);
  const auto P = detail::make_tensors<CMatMap<S>>(cfg_, params_.data(), packed_weights());
  load_x0(cfg_, *src, false, w);
  detail::tc_load(cfg_, *src, w.tc);
  detail::build_graph(*src, false, cfg_.flow, w.g);
  const Index n = w.g.n;
  MatMap<S> X = w.x0.view(n, cfg_.input_width());
  for (int l = 0; l < cfg_.gat_layers; ++l) {
    auto& st = w.gat[static_cast<std::size_t>(l)];
    detail::gat_forward(P.gat[static_cast<std::size_t>(l)], X, w.g, st);
    new (&X) MatMap<S>(st.x.view(n, cfg_.gat_width()));
  }
  detail::tc_forward(cfg_, P.tc, X, w.g, w.tc);
  fuse(cfg_, w, n);
  detail::head_nodes(cfg_, P.head, w.vhat.view(n, cfg_.fused_width()), w.head);
  cache.impl().scored = in.num_scored();
  cache.impl().ready = true;
}

template <typename S>
std::span<const S> BasicModel<S>::forward_target(
    const SceneCache<S>& cache, const TargetInput& t, Workspace<S>& ws) const {
  const auto& c = cache.impl();
  if (!c.ready) throw Error(ErrorCode::invalid, "SceneCache", "", "not prepared; call prepare_scene first");
  const Index N = c.ws.N, U = c.ws.tc.U;
  validate_target(cfg_, t, N, U, "TargetInput");
  auto& w = ws.impl();
  const auto P = detail::make_tensors<CMatMap<S>>(cfg_, params_.data(), packed_weights());
  const Index F = cfg_.node_features, FA = F + cfg_.node_attributes, G1 = cfg_.gat_width(), T = cfg_.tc_width();
  w.N = N;
  auto x0 = w.t_x0.mat(1, cfg_.input_width());
  x0.setZero();
  x0.leftCols(F) = t.features.template cast<S>();
  MatMap<S> X = x0;
  for (int l = 0; l < cfg_.gat_layers; ++l) {
    auto out = w.t_x[static_cast<std::size_t>(l)].mat(1, G1);
    detail::gat_target_row(
        P.gat[static_cast<std::size_t>(l)], X, c.ws.gat[static_cast<std::size_t>(l)], N, w.t_gat, out);
    new (&X) MatMap<S>(out);
  }
  auto vt = w.t_vhat.mat(1, cfg_.fused_width());
  auto out = MatMap<S>(vt.data(), 1, T);
  detail::tc_target_row(cfg_, P.tc, X, c.ws.tc, t.edge_feature, t.pair_priors, w.t_tc, out);
  vt.rightCols(FA) = x0.leftCols(FA);
  detail::head_target(cfg_, P.head, vt, c.ws.head, N, t.pair_priors, calib_, c.scored, w.head);
  return {w.head.prob.v.data(), static_cast<std::size_t>(N)};
}

template <typename S>
std::span<const S> BasicModel<S>::forward_many(
    const GraphInput& scene, std::span<const TargetInput> targets, Workspace<S>& ws) const {
  GraphInput copy;
  validate(with_stand_in_target(cfg_, scene, copy));
  const Index N = scene.node_features.rows(), U = scene.edge_table.rows();
  const Index Tn = static_cast<Index>(targets.size());
  for (Index t = 0; t < Tn; ++t)
    validate_target(cfg_, targets[static_cast<std::size_t>(t)], N, U, "targets[" + std::to_string(t) + "]");
  auto& w = ws.impl();
  w.N = N;
  auto out = w.b_out.mat(Tn, N);
  if (Tn == 0 || N == 0) return {out.data(), static_cast<std::size_t>(Tn * N)};
  const auto P = detail::make_tensors<CMatMap<S>>(cfg_, params_.data(), packed_weights());
  const Index n1 = N + 1, n = Tn * n1;
  const Index F = cfg_.node_features, A = cfg_.node_attributes, FA = F + A, T = cfg_.tc_width(), D = cfg_.fused_width();
  const Index M = cfg_.mlp_hidden, R = cfg_.bilinear_rank, Pr = cfg_.pair_priors, G1 = cfg_.gat_width();
  const Index Pn = cfg_.uses(kPriorNodeInput) ? Pr : 0, Pe = cfg_.uses(kPriorTargetEdge) ? Pr : 0;

  // One disjoint copy of the query graph per target; table and numeric rows are shared, so
  // their projections run once.
  auto& g = w.g;
  g.n = 0;
  for (auto* v : {&g.off, &g.src, &g.row, &g.num, &g.pri, &g.goff, &g.gsrc}) v->clear();
  for (Index t = 0; t < Tn; ++t) {
    detail::build_graph(scene, true, cfg_.flow, w.g1, targets[static_cast<std::size_t>(t)].edge_feature);
    detail::append_graph(w.g1, t * n1, static_cast<std::int32_t>(t * N), g);
  }
  detail::tc_load(cfg_, scene, w.tc);
  w.tc.N = Tn * N;
  if (Pe > 0) {
    auto pr = w.tc.priors.mat(Tn * N, Pe);
    for (Index t = 0; t < Tn; ++t)
      pr.middleRows(t * N, N) = targets[static_cast<std::size_t>(t)].pair_priors.template cast<S>();
  }
  auto x0 = w.x0.mat(n, cfg_.input_width());
  for (Index t = 0; t < Tn; ++t) {
    const TargetInput& tg = targets[static_cast<std::size_t>(t)];
    auto rows = x0.middleRows(t * n1, N);
    rows.leftCols(F) = scene.node_features.template cast<S>();
    if (A > 0) rows.middleCols(F, A) = scene.node_attributes.template cast<S>();
    if (Pn > 0) rows.rightCols(Pn) = tg.pair_priors.template cast<S>();
    x0.row(t * n1 + N).leftCols(F) = tg.features.template cast<S>();
    x0.row(t * n1 + N).tail(A + Pn).setZero();
  }
  MatMap<S> X = x0;
  for (int l = 0; l < cfg_.gat_layers; ++l) {
    auto& st = w.gat[static_cast<std::size_t>(l)];
    const auto& L = P.gat[static_cast<std::size_t>(l)];
    if (l == 0) {
      // The first projection of the scene rows splits into [x, attributes] (the same for every
      // target: once) and the target's priors.
      auto hs = w.b_hs.mat(N, G1);
      detail::gemm_nt(hs, x0.topRows(N).leftCols(FA), L.w.leftCols(FA), false, L.packed);
      auto h = st.h.mat(n, G1);
      for (Index t = 0; t < Tn; ++t) {
        auto hb = h.middleRows(t * n1, N);
        hb = hs;
        if (Pn > 0) detail::gemm_nt(hb, x0.middleRows(t * n1, N).rightCols(Pn), L.w.rightCols(Pn), true, L.packed);
        detail::gemm_nt(h.row(t * n1 + N), x0.row(t * n1 + N).leftCols(F), L.w.leftCols(F), false, L.packed);
      }
      detail::gat_attend_all(L, g, st);
    } else {
      detail::gat_forward(L, X, g, st);
    }
    new (&X) MatMap<S>(st.x.view(n, G1));
  }
  detail::tc_forward(cfg_, P.tc, X, g, w.tc);
  fuse(cfg_, w, n);
  const auto vhat = w.vhat.view(n, D);
  // The head's node half: v* rows of every copy, plus the [x, attributes] share once.
  auto a = w.head.a.mat(n, M);
  detail::gemm_nt(a, vhat.leftCols(T), P.head.w1.middleCols(D, T), false, P.head.packed);
  auto ax = w.b_ax.mat(N, M);
  detail::gemm_nt(ax, vhat.topRows(N).rightCols(FA), P.head.w1.middleCols(D + T, FA), false, P.head.packed);
  for (Index t = 0; t < Tn; ++t) a.middleRows(t * n1, N) += ax;
  if (R > 0) {
    auto bi = w.head.bi.mat(n, R);
    detail::gemm_nt(bi, vhat.leftCols(T), P.head.bi.leftCols(T), false, P.head.packed);
    auto bx = w.b_bx.mat(N, R);
    detail::gemm_nt(bx, vhat.topRows(N).rightCols(FA), P.head.bi.rightCols(FA), false, P.head.packed);
    for (Index t = 0; t < Tn; ++t) bi.middleRows(t * n1, N) += bx;
  }
  for (Index t = 0; t < Tn; ++t) {
    const auto vt = MatMap<S>(const_cast<S*>(vhat.data()) + (t * n1 + N) * D, 1, D);
    detail::head_target_rows(cfg_, P.head, vt, a.data() + t * n1 * M, R > 0 ? w.head.bi.v.data() + t * n1 * R : nullptr,
        N, targets[static_cast<std::size_t>(t)].pair_priors, calib_, scene.num_scored(), w.head);
    out.row(t) = w.head.prob.view(N, 1).transpose();
  }
  return {out.data(), static_cast<std::size_t>(Tn * N)};
}

template class BasicModel<float>;
template class BasicModel<double>;
template class Workspace<float>;
template class Workspace<double>;
template class SceneCache<float>;
template class SceneCache<double>;

}  // namespace csg::model
