#include "gat.hpp"

namespace csg::model::detail {

template <typename S>
void gat_forward(const GatTensors<CMatMap<S>>& P, const MatMap<S>& X, const Graph& g, GatState<S>& st, const S* amask,
    StageClock* clock) noexcept {
  auto h = st.h.mat(g.n, P.w.rows());
  gemm_nt(h, X, P.w, false, P.packed);
  if (clock) clock->lap(StageClock::projections);
  gat_attend_all(P, g, st, amask);
  if (clock) clock->lap(StageClock::attention);
}

template <typename S>
void gat_attend_all(const GatTensors<CMatMap<S>>& P, const Graph& g, GatState<S>& st, const S* amask) noexcept {
  const Index n = g.n, H = P.att_src.rows(), C = P.att_src.cols(), HC = H * C;
  const auto h = st.h.view(n, HC);
  auto ss = st.ssrc.mat(n, H);
  auto sd = st.sdst.mat(n, H);
  for (Index i = 0; i < n; ++i)
    for (Index hh = 0; hh < H; ++hh) {
      ss(i, hh) = h.row(i).segment(hh * C, C).dot(P.att_src.row(hh));
      sd(i, hh) = h.row(i).segment(hh * C, C).dot(P.att_dst.row(hh));
    }
  const Index Eg = g.goff[static_cast<std::size_t>(n)];
  auto al = st.alpha.mat(Eg, H);
  auto z = st.z.mat(n, HC);
  auto x = st.x.mat(n, HC);
  for (Index i = 0; i < n; ++i) {
    const Index b = g.goff[static_cast<std::size_t>(i)], e = g.goff[static_cast<std::size_t>(i) + 1];
    if constexpr (std::is_same_v<S, float>) {
      kernels().gat_attend(H, C, ss.data(), sd.row(i).data(), h.data(), HC, g.gsrc.data() + b, e - b, P.bias.data(),
          al.data() + b * H, amask ? amask + b * H : nullptr, z.row(i).data(), x.row(i).data());
      continue;
    }
    for (Index hh = 0; hh < H; ++hh) {
      for (Index k = b; k < e; ++k) al(k, hh) = leaky(ss(g.gsrc[static_cast<std::size_t>(k)], hh) + sd(i, hh));
      softmax_group(al, b, e, hh);
    }
    z.row(i) = P.bias.row(0);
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

template <typename S>
void gat_target_row(const GatTensors<CMatMap<S>>& P, const MatMap<S>& xt, const GatState<S>& scene, Index N,
    GatRowScratch<S>& w, MatMap<S>& out) noexcept {
  const Index H = P.att_src.rows(), C = P.att_src.cols(), HC = H * C;
  const auto hs = scene.h.view(N, HC);
  const auto ss = scene.ssrc.view(N, H);
  auto ht = w.h.mat(1, HC);
  ht.noalias() = xt * P.w.transpose();
  auto al = w.alpha.mat(H, N + 1);  // per head: [self, node 0..N-1]
  auto z = w.z.mat(1, HC);
  z = P.bias;
  for (Index h = 0; h < H; ++h) {
    const S sdt = ht.row(0).segment(h * C, C).dot(P.att_dst.row(h));
    const S sst = ht.row(0).segment(h * C, C).dot(P.att_src.row(h));
    al(h, 0) = leaky(sst + sdt);
    for (Index i = 0; i < N; ++i) al(h, i + 1) = leaky(ss(i, h) + sdt);
    // The same grouped softmax, on the transposed layout (one row per head).
    auto col = al.row(h).transpose();
    softmax_group(col, 0, N + 1, 0);
    z.row(0).segment(h * C, C) += al(h, 0) * ht.row(0).segment(h * C, C);
    z.row(0).segment(h * C, C).noalias() += al.row(h).tail(N) * hs.middleCols(h * C, C);
  }
  out = z.unaryExpr([](S v) { return elu(v); });
}

template <typename S>
void gat_backward(const GatTensors<CMatMap<S>>& P, const MatMap<S>& Xin, const Graph& g, GatState<S>& st,
    const MatMap<S>& dx, GatTensors<MatMap<S>>& G, GatScratch<S>& w, MatMap<S>* dXin, const S* amask) noexcept {
  const Index n = g.n, H = P.att_src.rows(), C = P.att_src.cols(), HC = H * C;
  const auto h = st.h.view(n, HC), ss = st.ssrc.view(n, H), sd = st.sdst.view(n, H), z = st.z.view(n, HC),
             x = st.x.view(n, HC);
  const Index Eg = g.goff[static_cast<std::size_t>(n)];
  const auto al = st.alpha.view(Eg, H);
  auto dz = w.dz.mat(n, HC);
  for (Index i = 0; i < n; ++i)
    for (Index c = 0; c < HC; ++c) dz(i, c) = dx(i, c) * elu_slope(z(i, c), x(i, c));
  G.bias.row(0) += dz.colwise().sum();
  auto dh = w.dh.zeros(n, HC);
  auto dss = w.dss.zeros(n, H), dsd = w.dsd.zeros(n, H);
  auto dal = w.dalpha.mat(Eg, H);
  for (Index i = 0; i < n; ++i) {
    const Index b = g.goff[static_cast<std::size_t>(i)], e = g.goff[static_cast<std::size_t>(i) + 1];
    for (Index k = b; k < e; ++k) {
      const Index j = g.gsrc[static_cast<std::size_t>(k)];
      for (Index hh = 0; hh < H; ++hh) {
        // dal is the gradient of the undropped coefficient (the softmax output).
        const S mk = amask ? amask[k * H + hh] : S(1);
        dal(k, hh) = mk * dz.row(i).segment(hh * C, C).dot(h.row(j).segment(hh * C, C));
        dh.row(j).segment(hh * C, C) += mk * al(k, hh) * dz.row(i).segment(hh * C, C);
      }
    }
    for (Index hh = 0; hh < H; ++hh) {
      softmax_group_backward(al, dal, b, e, hh);
      for (Index k = b; k < e; ++k) {
        const Index j = g.gsrc[static_cast<std::size_t>(k)];
        const S de = dal(k, hh) * leaky_slope(ss(j, hh) + sd(i, hh));
        dss(j, hh) += de;
        dsd(i, hh) += de;
      }
    }
  }
  for (Index j = 0; j < n; ++j)
    for (Index hh = 0; hh < H; ++hh) {
      G.att_src.row(hh) += dss(j, hh) * h.row(j).segment(hh * C, C);
      G.att_dst.row(hh) += dsd(j, hh) * h.row(j).segment(hh * C, C);
      dh.row(j).segment(hh * C, C) += dss(j, hh) * P.att_src.row(hh) + dsd(j, hh) * P.att_dst.row(hh);
    }
  gemm(G.w, dh.transpose(), Xin, true);
  if (dXin) gemm(*dXin, dh, P.w, false);
}

template void gat_attend_all<float>(
    const GatTensors<CMatMap<float>>&, const Graph&, GatState<float>&, const float*) noexcept;
template void gat_attend_all<double>(
    const GatTensors<CMatMap<double>>&, const Graph&, GatState<double>&, const double*) noexcept;
template void gat_forward<float>(const GatTensors<CMatMap<float>>&, const MatMap<float>&, const Graph&,
    GatState<float>&, const float*, StageClock*) noexcept;
template void gat_forward<double>(const GatTensors<CMatMap<double>>&, const MatMap<double>&, const Graph&,
    GatState<double>&, const double*, StageClock*) noexcept;
template void gat_target_row<float>(const GatTensors<CMatMap<float>>&, const MatMap<float>&, const GatState<float>&,
    Index, GatRowScratch<float>&, MatMap<float>&) noexcept;
template void gat_target_row<double>(const GatTensors<CMatMap<double>>&, const MatMap<double>&, const GatState<double>&,
    Index, GatRowScratch<double>&, MatMap<double>&) noexcept;
template void gat_backward<float>(const GatTensors<CMatMap<float>>&, const MatMap<float>&, const Graph&,
    GatState<float>&, const MatMap<float>&, GatTensors<MatMap<float>>&, GatScratch<float>&, MatMap<float>*,
    const float*) noexcept;
template void gat_backward<double>(const GatTensors<CMatMap<double>>&, const MatMap<double>&, const Graph&,
    GatState<double>&, const MatMap<double>&, GatTensors<MatMap<double>>&, GatScratch<double>&, MatMap<double>*,
    const double*) noexcept;

}  // namespace csg::model::detail
