// Backward pass of CSG-TL (reverse of model.cpp's full-graph forward) and Adam.
#include <cmath>

#include "csg/error.hpp"
#include "csg/model/training.hpp"
#include "model_internal.hpp"

namespace csg::model {

using detail::CMatMap;
using detail::Index;
using detail::MatMap;

namespace {

template <typename S> inline S softplus(S x) noexcept { return x > S(0) ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }

/// Reverse of gat_forward: from dX (gradient of the ELU output, n x HC) to the parameter
/// gradients and, if dXin is non-null, the gradient of the layer input.
template <typename S>
void gat_backward(const CMatMap<S>& W, const CMatMap<S>& as, const CMatMap<S>& ad, const MatMap<S>& Xin,
                  const detail::Graph& g, detail::GatState<S>& st, MatMap<S>& dx, MatMap<S>& dW, MatMap<S>& das,
                  MatMap<S>& dad, MatMap<S>& db, detail::WorkspaceImpl<S>& w, MatMap<S>* dXin,
                  const S* amask) {
  const Index n = g.n, H = as.rows(), C = as.cols(), HC = H * C;
  auto h = st.h.mat(n, HC), ss = st.ssrc.mat(n, H), sd = st.sdst.mat(n, H), z = st.z.mat(n, HC), x = st.x.mat(n, HC);
  const Index Eg = g.goff[static_cast<std::size_t>(n)];
  auto al = st.alpha.mat(Eg, H);
  auto dz = w.d_z.mat(n, HC);
  for (Index i = 0; i < n; ++i)
    for (Index c = 0; c < HC; ++c) dz(i, c) = dx(i, c) * (z(i, c) > S(0) ? S(1) : x(i, c) + S(1));
  db.row(0) += dz.colwise().sum();
  auto dh = w.d_h.zeros(n, HC);
  auto dss = w.d_ss.zeros(n, H), dsd = w.d_sd.zeros(n, H);
  auto dal = w.d_alpha.mat(Eg, H);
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
      S dot = 0;
      for (Index k = b; k < e; ++k) dot += al(k, hh) * dal(k, hh);
      for (Index k = b; k < e; ++k) {
        const Index j = g.gsrc[static_cast<std::size_t>(k)];
        const S pre = ss(j, hh) + sd(i, hh);
        const S de = al(k, hh) * (dal(k, hh) - dot) * (pre > S(0) ? S(1) : S(0.2));
        dss(j, hh) += de;
        dsd(i, hh) += de;
      }
    }
  }
  for (Index j = 0; j < n; ++j)
    for (Index hh = 0; hh < H; ++hh) {
      das.row(hh) += dss(j, hh) * h.row(j).segment(hh * C, C);
      dad.row(hh) += dsd(j, hh) * h.row(j).segment(hh * C, C);
      dh.row(j).segment(hh * C, C) += dss(j, hh) * as.row(hh) + dsd(j, hh) * ad.row(hh);
    }
  dW.noalias() += dh.transpose() * Xin;
  if (dXin) dXin->noalias() = dh * W;
}

template <typename S>
S loss_and_gradient_impl(const BasicModel<S>& model, const GraphInput& in, std::span<const float> labels, S pos_weight,
                    Workspace<S>& ws, std::span<S> grad, const TrainingNoise& noise) {
  if (grad.size() != model.num_parameters())
    throw Error(ErrorCode::invalid, "loss_and_gradient", "grad", "must have num_parameters() entries");
  if (labels.size() != static_cast<std::size_t>(in.num_nodes()))
    throw Error(ErrorCode::invalid, "loss_and_gradient", "labels", "must have one entry per scene node");
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (!(labels[i] >= 0.0f && labels[i] <= 1.0f))
      throw Error(ErrorCode::invalid, "loss_and_gradient", "labels[" + std::to_string(i) + "]", "must be in [0, 1]");
  auto check_rate = [](float p, const char* field) {
    if (!(p >= 0.0f && p < 1.0f))
      throw Error(ErrorCode::invalid, "TrainingNoise", field, "must be in [0, 1), got " + std::to_string(p));
  };
  check_rate(noise.attention_dropout, "attention_dropout");
  check_rate(noise.feature_dropout, "feature_dropout");
  model.validate(in);
  auto& w = ws.impl();
  detail::forward_graph(model, in, w, noise);
  const auto mul_mask = [](MatMap<S>& d, detail::Buf<S>& mask) {
    for (Index i = 0; i < d.size(); ++i) d.data()[i] *= mask.v[static_cast<std::size_t>(i)];
  };
  const ModelConfig& cfg = model.config();
  const auto P = detail::make_view<detail::Params<S>>(model.tensors(), model.parameters().data());
  auto Gd = detail::make_view<detail::Grads<S>>(model.tensors(), grad.data());
  const Index N = w.N, n = w.g.n, F = cfg.node_features, G1 = cfg.gat_width(), H = cfg.tc_heads,
              C = cfg.tc_channels, T = H * C, D = T + F, M = cfg.mlp_hidden, Dt = cfg.edge_text_features,
              G = cfg.edge_numeric_features;
  if (N == 0) return S(0);
  // Loss (Eq. 4) and its gradient w.r.t. the logits.
  auto logits = w.logits.mat(N, 1), prob = w.prob.mat(N, 1);
  S loss = 0;
  auto dlog = w.d_hz.mat(N, 1);
  for (Index i = 0; i < N; ++i) {
    const S y = static_cast<S>(labels[static_cast<std::size_t>(i)]), zl = logits(i, 0);
    loss += pos_weight * y * softplus(-zl) + (S(1) - y) * softplus(zl);
    dlog(i, 0) = ((pos_weight * y + S(1) - y) * prob(i, 0) - pos_weight * y) / static_cast<S>(N);
  }
  loss /= static_cast<S>(N);
  // Link head.
  auto hz = w.hz.mat(N, M);
  auto out = w.out.mat(n, T), x0 = w.x0.mat(n, F);
  auto dhz = w.d_m.mat(N, M);  // scratch
  for (Index i = 0; i < N; ++i) {
    Gd.h2_b(0, 0) += dlog(i, 0);
    Gd.h2_w.row(0) += dlog(i, 0) * hz.row(i).cwiseMax(S(0));
    for (Index c = 0; c < M; ++c) dhz(i, c) = hz(i, c) > S(0) ? dlog(i, 0) * P.h2_w(0, c) : S(0);
  }
  const auto dat = dhz.colwise().sum().eval();
  Gd.h1_b.row(0) += dat;
  Gd.h1_w.middleCols(D, T).noalias() += dhz.transpose() * out.topRows(N);
  Gd.h1_w.middleCols(D + T, F).noalias() += dhz.transpose() * x0.topRows(N);
  Gd.h1_w.leftCols(T).noalias() += dat.transpose() * out.row(N);
  Gd.h1_w.middleCols(T, F).noalias() += dat.transpose() * x0.row(N);
  auto dout = w.d_out.mat(n, T);
  dout.topRows(N).noalias() = dhz * P.h1_w.middleCols(D, T);
  dout.row(N).noalias() = dat * P.h1_w.leftCols(T);
  if (w.drop_feat) mul_mask(dout, w.out_mask);
  // TransformerConv.
  const detail::Graph& g = w.g;
  auto X2 = w.drop_feat ? w.gat2.xd.mat(n, G1) : w.gat2.x.mat(n, G1);
  const S* amt = w.drop_att ? w.tc_amask.v.data() : nullptr;
  auto q = w.q.mat(n, T), k = w.k.mat(n, T), v = w.v.mat(n, T), s = w.s.mat(n, T), m = w.m.mat(n, T);
  auto beta = w.beta.mat(n, 1), ptab = w.ptab.mat(w.U, T);
  auto en = w.enum_.mat(G > 0 ? w.E : 0, T);
  const Index Et = g.off[static_cast<std::size_t>(n)];
  auto al = w.alpha.mat(Et, H);
  auto dm = w.d_m.mat(n, T), ds = w.d_s.mat(n, T);
  if (cfg.beta) {
    for (Index i = 0; i < n; ++i) {
      const S bt = beta(i, 0);
      const S dzb = dout.row(i).dot(s.row(i) - m.row(i)) * bt * (S(1) - bt);
      const auto w1 = P.beta_w.row(0).segment(0, T), w2 = P.beta_w.row(0).segment(T, T), w3 = P.beta_w.row(0).segment(2 * T, T);
      dm.row(i) = (S(1) - bt) * dout.row(i) + dzb * (w1 + w3);
      ds.row(i) = bt * dout.row(i) + dzb * (w2 - w3);
      Gd.beta_w.row(0).segment(0, T) += dzb * m.row(i);
      Gd.beta_w.row(0).segment(T, T) += dzb * s.row(i);
      Gd.beta_w.row(0).segment(2 * T, T) += dzb * (m.row(i) - s.row(i));
    }
  } else {
    dm = dout;
    ds = dout;
  }
  auto dq = w.d_q.zeros(n, T), dk = w.d_k.zeros(n, T), dv = w.d_v.zeros(n, T);
  auto dptab = w.d_ptab.zeros(w.U, T);
  auto den = w.d_enum.zeros(G > 0 ? w.E : 0, T);
  auto dal = w.d_alpha.mat(Et, H);
  const S scale = S(1) / std::sqrt(static_cast<S>(C));
  for (Index i = 0; i < n; ++i) {
    const Index b = g.off[static_cast<std::size_t>(i)], e = g.off[static_cast<std::size_t>(i) + 1];
    for (Index kk = b; kk < e; ++kk) {
      const auto j = g.src[static_cast<std::size_t>(kk)], r = g.row[static_cast<std::size_t>(kk)];
      const auto nu = g.num[static_cast<std::size_t>(kk)];
      for (Index h = 0; h < H; ++h) {
        const auto dmh = dm.row(i).segment(h * C, C);
        S d = dmh.dot(v.row(j).segment(h * C, C) + ptab.row(r).segment(h * C, C));
        if (nu >= 0 && G > 0) d += dmh.dot(en.row(nu).segment(h * C, C));
        const S mk = amt ? amt[kk * H + h] : S(1);
        dal(kk, h) = d * mk;
        const S a = al(kk, h) * mk;
        dv.row(j).segment(h * C, C) += a * dmh;
        dptab.row(r).segment(h * C, C) += a * dmh;
        if (nu >= 0 && G > 0) den.row(nu).segment(h * C, C) += a * dmh;
      }
    }
    for (Index h = 0; h < H; ++h) {
      S dot = 0;
      for (Index kk = b; kk < e; ++kk) dot += al(kk, h) * dal(kk, h);
      for (Index kk = b; kk < e; ++kk) {
        const auto j = g.src[static_cast<std::size_t>(kk)], r = g.row[static_cast<std::size_t>(kk)];
        const auto nu = g.num[static_cast<std::size_t>(kk)];
        const S dsc = al(kk, h) * (dal(kk, h) - dot) * scale;
        auto keyj = (k.row(j).segment(h * C, C) + ptab.row(r).segment(h * C, C)).eval();
        if (nu >= 0 && G > 0) keyj += en.row(nu).segment(h * C, C);
        dq.row(i).segment(h * C, C) += dsc * keyj;
        dk.row(j).segment(h * C, C) += dsc * q.row(i).segment(h * C, C);
        dptab.row(r).segment(h * C, C) += dsc * q.row(i).segment(h * C, C);
        if (nu >= 0 && G > 0) den.row(nu).segment(h * C, C) += dsc * q.row(i).segment(h * C, C);
      }
    }
  }
  auto table = w.table.mat(w.U, Dt);
  Gd.e_w.leftCols(Dt).noalias() += dptab.transpose() * table;
  if (G > 0) Gd.e_w.rightCols(G).noalias() += den.transpose() * w.numeric.mat(w.E, G);
  Gd.q_w.noalias() += dq.transpose() * X2;
  Gd.k_w.noalias() += dk.transpose() * X2;
  Gd.v_w.noalias() += dv.transpose() * X2;
  Gd.s_w.noalias() += ds.transpose() * X2;
  Gd.q_b.row(0) += dq.colwise().sum();
  Gd.k_b.row(0) += dk.colwise().sum();
  Gd.v_b.row(0) += dv.colwise().sum();
  Gd.s_b.row(0) += ds.colwise().sum();
  auto dx2 = w.d_x2.mat(n, G1);
  dx2.noalias() = dq * P.q_w;
  dx2.noalias() += dk * P.k_w;
  dx2.noalias() += dv * P.v_w;
  dx2.noalias() += ds * P.s_w;
  if (w.drop_feat) mul_mask(dx2, w.gat2.fmask);
  // GATConv 2 and 1.
  auto dx1 = w.d_x1.mat(n, G1);
  auto X1 = w.drop_feat ? w.gat1.xd.mat(n, G1) : w.gat1.x.mat(n, G1);
  gat_backward(P.g2_w, P.g2_as, P.g2_ad, X1, g, w.gat2, dx2, Gd.g2_w, Gd.g2_as, Gd.g2_ad, Gd.g2_b, w, &dx1,
               w.drop_att ? w.gat2.amask.v.data() : nullptr);
  if (w.drop_feat) mul_mask(dx1, w.gat1.fmask);
  auto X0 = w.x0.mat(n, F);
  gat_backward(P.g1_w, P.g1_as, P.g1_ad, X0, g, w.gat1, dx1, Gd.g1_w, Gd.g1_as, Gd.g1_ad, Gd.g1_b, w,
               static_cast<MatMap<S>*>(nullptr), w.drop_att ? w.gat1.amask.v.data() : nullptr);
  return loss;
}

}  // namespace

float loss_and_gradient(const BasicModel<float>& model, const GraphInput& in, std::span<const float> labels,
                        float pos_weight, Workspace<float>& ws, std::span<float> grad, const TrainingNoise& noise) {
  return loss_and_gradient_impl(model, in, labels, pos_weight, ws, grad, noise);
}
double loss_and_gradient(const BasicModel<double>& model, const GraphInput& in, std::span<const float> labels,
                         double pos_weight, Workspace<double>& ws, std::span<double> grad,
                         const TrainingNoise& noise) {
  return loss_and_gradient_impl(model, in, labels, pos_weight, ws, grad, noise);
}

Adam::Adam(std::size_t num_parameters, double lr_, double beta1, double beta2, double eps)
    : lr(lr_), b1_(beta1), b2_(beta2), eps_(eps), m_(num_parameters, 0.0), v_(num_parameters, 0.0) {}

void Adam::step(std::span<float> params, std::span<const float> grad) noexcept {
  ++t_;
  const double c1 = 1.0 - std::pow(b1_, static_cast<double>(t_)), c2 = 1.0 - std::pow(b2_, static_cast<double>(t_));
  for (std::size_t i = 0; i < m_.size() && i < params.size() && i < grad.size(); ++i) {
    const double gi = static_cast<double>(grad[i]);
    m_[i] = b1_ * m_[i] + (1.0 - b1_) * gi;
    v_[i] = b2_ * v_[i] + (1.0 - b2_) * gi * gi;
    const double upd = lr * (m_[i] / c1) / (std::sqrt(v_[i] / c2) + eps_);
    params[i] = static_cast<float>(static_cast<double>(params[i]) - upd);
  }
}

}  // namespace csg::model
