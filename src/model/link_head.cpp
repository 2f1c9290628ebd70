#include "link_head.hpp"

namespace csg::model::detail {

template <typename S>
void head_nodes(
    const ModelConfig& cfg, const HeadTensors<CMatMap<S>>& P, const MatMap<S>& vhat, HeadState<S>& st) noexcept {
  const Index N = vhat.rows(), D = cfg.fused_width(), M = cfg.mlp_hidden, R = cfg.bilinear_rank;
  auto a = st.a.mat(N, M);
  gemm_nt(a, vhat, P.w1.middleCols(D, D), false, P.packed);
  if (R > 0) {
    auto bi = st.bi.mat(N, R);
    gemm_nt(bi, vhat, P.bi, false, P.packed);
  }
}

template <typename S>
void head_target(const ModelConfig& cfg, const HeadTensors<CMatMap<S>>& P, const MatMap<S>& vhat_t,
    const HeadState<S>& nodes, Index N, const Eigen::MatrixXf& priors, const Calibration& calib, Index scored,
    HeadState<S>& st) noexcept {
  head_target_rows(cfg, P, vhat_t, nodes.a.view(N, cfg.mlp_hidden).data(),
      cfg.bilinear_rank > 0 ? nodes.bi.view(N, cfg.bilinear_rank).data() : nullptr, N, priors, calib, scored, st);
}

template <typename S>
void head_target_rows(const ModelConfig& cfg, const HeadTensors<CMatMap<S>>& P, const MatMap<S>& vhat_t,
    const S* a_rows, const S* bi_rows, Index N, const Eigen::MatrixXf& priors, const Calibration& calib, Index scored,
    HeadState<S>& st) noexcept {
  const Index D = cfg.fused_width(), M = cfg.mlp_hidden, R = cfg.bilinear_rank, Pn = cfg.pair_priors;
  const bool ph = cfg.uses(kPriorHead), pl = cfg.uses(kPriorLogit);
  auto at = st.at.mat(1, M);
  at.noalias() = vhat_t * P.w1.leftCols(D).transpose();
  at += P.b1;
  const CMatMap<S> a(a_rows, N, M);
  auto hz = st.hz.mat(N, M);
  for (Index i = 0; i < N; ++i) hz.row(i) = a.row(i) + at.row(0);
  if (ph) gemm_nt(hz, priors.template cast<S>(), P.w1.rightCols(Pn), true, P.packed);
  auto logits = st.logits.mat(N, 1), prob = st.prob.mat(N, 1);
  const S b2 = P.b2(0, 0);
  if constexpr (std::is_same_v<S, float>)
    kernels().relu_dot(N, M, hz.data(), M, P.w2.data(), b2, logits.data());
  else
    for (Index i = 0; i < N; ++i) logits(i, 0) = hz.row(i).cwiseMax(S(0)).dot(P.w2.row(0)) + b2;
  if (R > 0) {
    auto bt = st.bt.mat(1, R);
    bt.noalias() = vhat_t * P.bt.transpose();
    const CMatMap<S> bi(bi_rows, N, R);
    const S inv = S(1) / std::sqrt(static_cast<S>(R));
    for (Index i = 0; i < N; ++i) logits(i, 0) += bi.row(i).dot(bt.row(0)) * inv;
  }
  if (pl)
    for (Index i = 0; i < N; ++i)
      for (Index c = 0; c < Pn; ++c) logits(i, 0) += static_cast<S>(priors(i, c)) * P.prior_w(0, c);
  const S sc = static_cast<S>(calib.scale);
  const S bs =
      static_cast<S>(calib.bias + (scored > 0 ? calib.log_items * std::log(static_cast<double>(scored)) : 0.0));
  for (Index i = 0; i < N; ++i) prob(i, 0) = sigmoid(sc * logits(i, 0) + bs);
}

template <typename S>
void head_backward(const ModelConfig& cfg, const HeadTensors<CMatMap<S>>& P, const MatMap<S>& vhat, Index N,
    const Eigen::MatrixXf& priors, const HeadState<S>& st, std::span<const S> dlog, HeadTensors<MatMap<S>>& G,
    HeadScratch<S>& w, MatMap<S>& dvhat) noexcept {
  const Index D = cfg.fused_width(), M = cfg.mlp_hidden, R = cfg.bilinear_rank, Pn = cfg.pair_priors;
  const bool ph = cfg.uses(kPriorHead), pl = cfg.uses(kPriorLogit);
  const auto hz = st.hz.view(N, M);
  auto dhz = w.dhz.mat(N, M);
  for (Index i = 0; i < N; ++i) {
    const S d = dlog[static_cast<std::size_t>(i)];
    G.b2(0, 0) += d;
    G.w2.row(0) += d * hz.row(i).cwiseMax(S(0));
    for (Index c = 0; c < M; ++c) dhz(i, c) = hz(i, c) > S(0) ? d * P.w2(0, c) : S(0);
  }
  auto dat = w.dat.mat(1, M);
  dat = dhz.colwise().sum();
  G.b1.row(0) += dat.row(0);
  const auto vn = vhat.topRows(N);
  const auto vt = vhat.row(N);
  {
    auto gn = G.w1.middleCols(D, D);
    gemm(gn, dhz.transpose(), vn, true);
  }
  G.w1.leftCols(D).noalias() += dat.transpose() * vt;
  if (ph) G.w1.rightCols(Pn).noalias() += dhz.transpose() * priors.template cast<S>();
  {
    auto dn = dvhat.topRows(N);
    gemm(dn, dhz, P.w1.middleCols(D, D), false);
  }
  dvhat.row(N).noalias() = dat * P.w1.leftCols(D);
  if (R > 0) {
    // z_i += (bt · bi_i)/√R with bt = Bt v̂_t, bi_i = Bi v̂_i.
    const S inv = S(1) / std::sqrt(static_cast<S>(R));
    const auto bt = st.bt.view(1, R), bi = st.bi.view(N, R);
    auto dbt = w.dbt.zeros(1, R);
    auto dbi = w.dbi.mat(N, R);
    for (Index i = 0; i < N; ++i) {
      const S d = dlog[static_cast<std::size_t>(i)] * inv;
      dbt.row(0) += d * bi.row(i);
      dbi.row(i) = d * bt.row(0);
    }
    G.bt.noalias() += dbt.transpose() * vt;
    gemm(G.bi, dbi.transpose(), vn, true);
    dvhat.row(N).noalias() += dbt * P.bt;
    auto dn = dvhat.topRows(N);
    gemm(dn, dbi, P.bi, true);
  }
  if (pl)
    for (Index i = 0; i < N; ++i)
      for (Index c = 0; c < Pn; ++c)
        G.prior_w(0, c) += dlog[static_cast<std::size_t>(i)] * static_cast<S>(priors(i, c));
}

#define CSG_HEAD_INSTANTIATE(S)                                                                                     \
  template void head_nodes<S>(                                                                                      \
      const ModelConfig&, const HeadTensors<CMatMap<S>>&, const MatMap<S>&, HeadState<S>&) noexcept;                \
  template void head_target<S>(const ModelConfig&, const HeadTensors<CMatMap<S>>&, const MatMap<S>&,                \
      const HeadState<S>&, Index, const Eigen::MatrixXf&, const Calibration&, Index, HeadState<S>&) noexcept;       \
  template void head_target_rows<S>(const ModelConfig&, const HeadTensors<CMatMap<S>>&, const MatMap<S>&, const S*, \
      const S*, Index, const Eigen::MatrixXf&, const Calibration&, Index, HeadState<S>&) noexcept;                  \
  template void head_backward<S>(const ModelConfig&, const HeadTensors<CMatMap<S>>&, const MatMap<S>&, Index,       \
      const Eigen::MatrixXf&, const HeadState<S>&, std::span<const S>, HeadTensors<MatMap<S>>&, HeadScratch<S>&,    \
      MatMap<S>&) noexcept;
CSG_HEAD_INSTANTIATE(float)
CSG_HEAD_INSTANTIATE(double)
#undef CSG_HEAD_INSTANTIATE

}  // namespace csg::model::detail
