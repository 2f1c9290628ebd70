#include "transformer_conv.hpp"

namespace csg::model::detail {

namespace {

/// The β gate of one row (PyG's order: w_β · [m, r, m − r]); writes out = β r + (1 − β) m.
template <typename S, typename Mv, typename Rv, typename Wv, typename Ov>
S beta_gate(const Mv& m, const Rv& r, const Wv& wb, Ov&& out, Index T) noexcept {
  const S zb = m.dot(wb.segment(0, T)) + r.dot(wb.segment(T, T)) + (m - r).dot(wb.segment(2 * T, T));
  const S bt = sigmoid(zb);
  out = bt * r + (S(1) - bt) * m;
  return bt;
}

/// Reverse of beta_gate for one row: from dOut, writes dm and dr and adds dL/dw_β to gwb.
template <typename S, typename Mv, typename Rv, typename Wv, typename Dv, typename DM, typename DR, typename GW>
void beta_gate_backward(
    S bt, const Mv& m, const Rv& r, const Wv& wb, const Dv& dout, DM&& dm, DR&& dr, GW&& gwb, Index T) noexcept {
  const S dzb = dout.dot(r - m) * bt * (S(1) - bt);
  const auto w1 = wb.segment(0, T), w2 = wb.segment(T, T), w3 = wb.segment(2 * T, T);
  dm = (S(1) - bt) * dout + dzb * (w1 + w3);
  dr = bt * dout + dzb * (w2 - w3);
  gwb.segment(0, T) += dzb * m;
  gwb.segment(T, T) += dzb * r;
  gwb.segment(2 * T, T) += dzb * (m - r);
}

}  // namespace

template <typename S>
void tc_load(const ModelConfig& cfg, const GraphInput& in, TcState<S>& st) {
  st.U = in.edge_table.rows();
  st.E = static_cast<Index>(in.edge_src.size());
  st.N = in.node_features.rows();
  if constexpr (std::is_same_v<S, float>) {
    st.table_in = &in.edge_table;
  } else {
    auto table = st.table.mat(st.U, in.edge_table.cols());
    table = in.edge_table.template cast<S>();
  }
  auto numeric = st.numeric.mat(in.edge_numeric.rows(), in.edge_numeric.cols());
  numeric = in.edge_numeric.template cast<S>();
  if (cfg.uses(kPriorTargetEdge) && in.pair_priors.rows() == st.N) {
    auto pr = st.priors.mat(st.N, cfg.pair_priors);
    pr = in.pair_priors.template cast<S>();
  }
}

template <typename S>
void tc_forward(const ModelConfig& cfg, const TcTensors<CMatMap<S>>& P, const MatMap<S>& X, const Graph& g,
    TcState<S>& st, const S* amask, StageClock* clock) noexcept {
  const auto lap = [clock](StageClock::Stage s) {
    if (clock) clock->lap(s);
  };
  const Index n = g.n, H = cfg.tc_heads, C = cfg.tc_channels, T = H * C;
  const Index Dt = cfg.edge_text_features, G = cfg.edge_numeric_features;
  const Index Pe = cfg.uses(kPriorTargetEdge) ? cfg.pair_priors : 0;
  auto q = st.q.mat(n, T), k = st.k.mat(n, T), v = st.v.mat(n, T), s = st.s.mat(n, T);
  gemm_nt(q, X, P.q_w, false, P.packed);
  q.rowwise() += P.q_b.row(0);
  gemm_nt(k, X, P.k_w, false, P.packed);
  k.rowwise() += P.k_b.row(0);
  gemm_nt(v, X, P.v_w, false, P.packed);
  v.rowwise() += P.v_b.row(0);
  gemm_nt(s, X, P.skip_w, false, P.packed);
  s.rowwise() += P.skip_b.row(0);
  auto ptab = st.ptab.mat(st.U, T);
  if constexpr (std::is_same_v<S, float>)
    gemm_nt(ptab, *st.table_in, P.e_w.leftCols(Dt), false, P.packed);
  else
    gemm_nt(ptab, st.table.view(st.U, Dt), P.e_w.leftCols(Dt), false, P.packed);
  auto en = st.enumeric.mat(G > 0 ? st.E : 0, T);
  if (G > 0) gemm_nt(en, st.numeric.view(st.E, G), P.e_w.middleCols(Dt, G), false, P.packed);
  auto ep = st.epri.mat(Pe > 0 ? st.N : 0, T);
  if (Pe > 0) gemm_nt(ep, st.priors.view(st.N, Pe), P.e_w.middleCols(Dt + G, Pe), false, P.packed);
  lap(StageClock::projections);
  const Index Et = g.off[static_cast<std::size_t>(n)];
  // E_ij of every edge: table part + numeric part (scene edges) + prior part (target links).
  // Float: the attention kernel gathers each node's rows as it uses them.
  auto eall = st.eall.mat(Et, T);
  if constexpr (!std::is_same_v<S, float>) {
    for (Index kk = 0; kk < Et; ++kk) {
      const auto r = g.row[static_cast<std::size_t>(kk)], nu = g.num[static_cast<std::size_t>(kk)],
                 pi = g.pri[static_cast<std::size_t>(kk)];
      eall.row(kk) = ptab.row(r);
      if (nu >= 0 && G > 0) eall.row(kk) += en.row(nu);
      if (pi >= 0 && Pe > 0) eall.row(kk) += ep.row(pi);
    }
    lap(StageClock::gathers);
  }
  auto al = st.alpha.mat(Et, H);
  auto m = st.m.mat(n, T);
  auto out = st.out.mat(n, T);
  auto beta = st.beta.mat(n, 1);
  const S scale = S(1) / std::sqrt(static_cast<S>(C));
  for (Index i = 0; i < n; ++i) {
    const Index b = g.off[static_cast<std::size_t>(i)], e = g.off[static_cast<std::size_t>(i) + 1];
    if constexpr (std::is_same_v<S, float>) {
      const auto at = static_cast<std::size_t>(b);
      const EdgeParts parts{ptab.data(), g.row.data() + at, G > 0 ? en.data() : nullptr, g.num.data() + at,
          Pe > 0 ? ep.data() : nullptr, g.pri.data() + at};
      kernels().tc_attend(H, C, q.row(i).data(), k.data(), T, v.data(), T, g.src.data() + b, &parts,
          eall.data() + b * T, T, e - b, scale, al.data() + b * H, amask ? amask + b * H : nullptr, m.row(i).data());
    } else {
      for (Index kk = b; kk < e; ++kk) {
        const auto j = g.src[static_cast<std::size_t>(kk)];
        for (Index h = 0; h < H; ++h) {
          const auto qh = q.row(i).segment(h * C, C);
          al(kk, h) = (qh.dot(k.row(j).segment(h * C, C)) + qh.dot(eall.row(kk).segment(h * C, C))) * scale;
        }
      }
      for (Index h = 0; h < H; ++h) softmax_group(al, b, e, h);
      m.row(i).setZero();
      for (Index kk = b; kk < e; ++kk) {
        const auto j = g.src[static_cast<std::size_t>(kk)];
        for (Index h = 0; h < H; ++h) {
          const S a = amask ? al(kk, h) * amask[kk * H + h] : al(kk, h);
          m.row(i).segment(h * C, C) += a * (v.row(j).segment(h * C, C) + eall.row(kk).segment(h * C, C));
        }
      }
    }
    if (cfg.beta)
      beta(i, 0) = beta_gate<S>(m.row(i), s.row(i), P.beta_w.row(0), out.row(i), T);
    else
      out.row(i) = m.row(i) + s.row(i);
  }
  lap(StageClock::attention);
}

template <typename S>
void tc_target_row(const ModelConfig& cfg, const TcTensors<CMatMap<S>>& P, const MatMap<S>& xt, const TcState<S>& scene,
    std::span<const std::int32_t> tef, const Eigen::MatrixXf& priors, TcRowScratch<S>& w, MatMap<S>& out) noexcept {
  const Index N = scene.N, U = scene.U, H = cfg.tc_heads, C = cfg.tc_channels, T = H * C;
  const Index Dt = cfg.edge_text_features, G = cfg.edge_numeric_features;
  const Index Pe = cfg.uses(kPriorTargetEdge) ? cfg.pair_priors : 0;
  auto q = w.q.mat(1, T), s = w.s.mat(1, T);
  q.noalias() = xt * P.q_w.transpose();
  q += P.q_b;
  s.noalias() = xt * P.skip_w.transpose();
  s += P.skip_b;
  const auto K = scene.k.view(N, T), V = scene.v.view(N, T), ptab = scene.ptab.view(U, T);
  auto ep = w.epri.mat(Pe > 0 ? N : 0, T);
  if (Pe > 0) gemm_nt(ep, priors.template cast<S>(), P.e_w.middleCols(Dt + G, Pe), false, P.packed);
  auto pq = w.pq.mat(H, U);  // q_h · Ptab_r,h
  auto al = w.alpha.mat(H, N);
  auto wr = w.wr.mat(H, U);  // attention mass per table row
  auto m = w.m.mat(1, T);
  const S scale = S(1) / std::sqrt(static_cast<S>(C));
  for (Index h = 0; h < H; ++h) {
    const auto qh = q.row(0).segment(h * C, C);
    pq.row(h).noalias() = qh * ptab.middleCols(h * C, C).transpose();
    al.row(h).noalias() = qh * K.middleCols(h * C, C).transpose();
    if (Pe > 0) al.row(h).noalias() += qh * ep.middleCols(h * C, C).transpose();
    for (Index i = 0; i < N; ++i) al(h, i) = (al(h, i) + pq(h, tef[static_cast<std::size_t>(i)])) * scale;
    auto col = al.row(h).transpose();
    softmax_group(col, 0, N, 0);
    wr.row(h).setZero();
    for (Index i = 0; i < N; ++i) wr(h, tef[static_cast<std::size_t>(i)]) += al(h, i);
    m.row(0).segment(h * C, C).noalias() = al.row(h) * V.middleCols(h * C, C);
    m.row(0).segment(h * C, C).noalias() += wr.row(h) * ptab.middleCols(h * C, C);
    if (Pe > 0) m.row(0).segment(h * C, C).noalias() += al.row(h) * ep.middleCols(h * C, C);
  }
  if (cfg.beta)
    beta_gate<S>(m.row(0), s.row(0), P.beta_w.row(0), out.row(0), T);
  else
    out = m + s;
}

template <typename S>
void tc_backward(const ModelConfig& cfg, const TcTensors<CMatMap<S>>& P, const MatMap<S>& X, const Graph& g,
    TcState<S>& st, const MatMap<S>& dout, TcTensors<MatMap<S>>& Gd, TcScratch<S>& w, MatMap<S>& dX,
    const S* amask) noexcept {
  const Index n = g.n, H = cfg.tc_heads, C = cfg.tc_channels, T = H * C;
  const Index Dt = cfg.edge_text_features, G = cfg.edge_numeric_features;
  const Index Pe = cfg.uses(kPriorTargetEdge) ? cfg.pair_priors : 0;
  const auto q = st.q.view(n, T), k = st.k.view(n, T), v = st.v.view(n, T), s = st.s.view(n, T), m = st.m.view(n, T),
             beta = st.beta.view(n, 1);
  const Index Et = g.off[static_cast<std::size_t>(n)];
  const auto al = st.alpha.view(Et, H);
  auto dm = w.dm.mat(n, T), ds = w.ds.mat(n, T);
  if (cfg.beta) {
    for (Index i = 0; i < n; ++i)
      beta_gate_backward<S>(
          beta(i, 0), m.row(i), s.row(i), P.beta_w.row(0), dout.row(i), dm.row(i), ds.row(i), Gd.beta_w.row(0), T);
  } else {
    dm = dout;
    ds = dout;
  }
  auto dq = w.dq.zeros(n, T), dk = w.dk.zeros(n, T), dv = w.dv.zeros(n, T);
  auto dptab = w.dptab.zeros(st.U, T);
  auto den = w.denum.zeros(G > 0 ? st.E : 0, T);
  auto dep = w.depri.zeros(Pe > 0 ? st.N : 0, T);
  auto dal = w.dalpha.mat(Et, H);
  const S scale = S(1) / std::sqrt(static_cast<S>(C));
  const auto eall = st.eall.view(Et, T);
  auto deall = w.deall.zeros(Et, T);
  for (Index i = 0; i < n; ++i) {
    const Index b = g.off[static_cast<std::size_t>(i)], e = g.off[static_cast<std::size_t>(i) + 1];
    for (Index kk = b; kk < e; ++kk) {
      const auto j = g.src[static_cast<std::size_t>(kk)];
      for (Index h = 0; h < H; ++h) {
        const auto dmh = dm.row(i).segment(h * C, C);
        const S mk = amask ? amask[kk * H + h] : S(1);
        dal(kk, h) = (dmh.dot(v.row(j).segment(h * C, C)) + dmh.dot(eall.row(kk).segment(h * C, C))) * mk;
        const S a = al(kk, h) * mk;
        dv.row(j).segment(h * C, C) += a * dmh;
        deall.row(kk).segment(h * C, C) += a * dmh;
      }
    }
    for (Index h = 0; h < H; ++h) {
      softmax_group_backward(al, dal, b, e, h);
      for (Index kk = b; kk < e; ++kk) {
        const auto j = g.src[static_cast<std::size_t>(kk)];
        const S dsc = dal(kk, h) * scale;
        dq.row(i).segment(h * C, C) += dsc * (k.row(j).segment(h * C, C) + eall.row(kk).segment(h * C, C));
        dk.row(j).segment(h * C, C) += dsc * q.row(i).segment(h * C, C);
        deall.row(kk).segment(h * C, C) += dsc * q.row(i).segment(h * C, C);
      }
    }
  }
  for (Index kk = 0; kk < Et; ++kk) {
    const auto r = g.row[static_cast<std::size_t>(kk)], nu = g.num[static_cast<std::size_t>(kk)],
               pi = g.pri[static_cast<std::size_t>(kk)];
    dptab.row(r) += deall.row(kk);
    if (nu >= 0 && G > 0) den.row(nu) += deall.row(kk);
    if (pi >= 0 && Pe > 0) dep.row(pi) += deall.row(kk);
  }
  {
    auto ge = Gd.e_w.leftCols(Dt);
    if constexpr (std::is_same_v<S, float>)
      gemm(ge, dptab.transpose(), *st.table_in, true);
    else
      gemm(ge, dptab.transpose(), st.table.view(st.U, Dt), true);
  }
  if (G > 0) {
    auto ge = Gd.e_w.middleCols(Dt, G);
    gemm(ge, den.transpose(), st.numeric.view(st.E, G), true);
  }
  if (Pe > 0) {
    auto ge = Gd.e_w.middleCols(Dt + G, Pe);
    gemm(ge, dep.transpose(), st.priors.view(st.N, Pe), true);
  }
  gemm(Gd.q_w, dq.transpose(), X, true);
  gemm(Gd.k_w, dk.transpose(), X, true);
  gemm(Gd.v_w, dv.transpose(), X, true);
  gemm(Gd.skip_w, ds.transpose(), X, true);
  Gd.q_b.row(0) += dq.colwise().sum();
  Gd.k_b.row(0) += dk.colwise().sum();
  Gd.v_b.row(0) += dv.colwise().sum();
  Gd.skip_b.row(0) += ds.colwise().sum();
  gemm(dX, dq, P.q_w, false);
  gemm(dX, dk, P.k_w, true);
  gemm(dX, dv, P.v_w, true);
  gemm(dX, ds, P.skip_w, true);
}

#define CSG_TC_INSTANTIATE(S)                                                                                    \
  template void tc_load<S>(const ModelConfig&, const GraphInput&, TcState<S>&);                                  \
  template void tc_forward<S>(const ModelConfig&, const TcTensors<CMatMap<S>>&, const MatMap<S>&, const Graph&,  \
      TcState<S>&, const S*, StageClock*) noexcept;                                                              \
  template void tc_target_row<S>(const ModelConfig&, const TcTensors<CMatMap<S>>&, const MatMap<S>&,             \
      const TcState<S>&, std::span<const std::int32_t>, const Eigen::MatrixXf&, TcRowScratch<S>&,                \
      MatMap<S>&) noexcept;                                                                                      \
  template void tc_backward<S>(const ModelConfig&, const TcTensors<CMatMap<S>>&, const MatMap<S>&, const Graph&, \
      TcState<S>&, const MatMap<S>&, TcTensors<MatMap<S>>&, TcScratch<S>&, MatMap<S>&, const S*) noexcept;
CSG_TC_INSTANTIATE(float)
CSG_TC_INSTANTIATE(double)
#undef CSG_TC_INSTANTIATE

}  // namespace csg::model::detail
