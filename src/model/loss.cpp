// The training loss (paper Eq. 4 + the listwise term), the backward pass through every layer in
// reverse order, and Adam.
#include <cmath>

#include "csg/error.hpp"
#include "csg/model/gradients.hpp"
#include "loss.hpp"
#include "workspace.hpp"

namespace csg::model {

using detail::CMatMap;
using detail::Index;
using detail::MatMap;

namespace {

void check_inputs(std::size_t grad_size, std::size_t params, std::span<const float> labels, int N,
    const LossOptions& lo, const TrainingNoise& noise) {
  if (grad_size != params)
    throw Error(ErrorCode::invalid, "loss_and_gradient", "grad", "must have num_parameters() entries");
  if (labels.size() != static_cast<std::size_t>(N))
    throw Error(ErrorCode::invalid, "loss_and_gradient", "labels",
        "must have one entry per scored node (GraphInput::num_scored() = " + std::to_string(N) + "), got " +
            std::to_string(labels.size()));
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (!(labels[i] >= 0.0f && labels[i] <= 1.0f))
      throw Error(ErrorCode::invalid, "loss_and_gradient", "labels[" + std::to_string(i) + "]", "must be in [0, 1]");
  auto finite_nonneg = [](double v, const char* field) {
    if (!(v >= 0 && std::isfinite(v)))
      throw Error(ErrorCode::invalid, "LossOptions", field, "must be a finite number >= 0");
  };
  finite_nonneg(lo.pos_weight, "pos_weight");
  finite_nonneg(lo.bce_weight, "bce_weight");
  finite_nonneg(lo.listwise_weight, "listwise_weight");
  auto check_rate = [](float p, const char* field) {
    if (!(p >= 0.0f && p < 1.0f))
      throw Error(ErrorCode::invalid, "TrainingNoise", field, "must be in [0, 1), got " + std::to_string(p));
  };
  check_rate(noise.attention_dropout, "attention_dropout");
  check_rate(noise.feature_dropout, "feature_dropout");
  check_rate(noise.input_dropout, "input_dropout");
  check_rate(noise.context_dropout, "context_dropout");
}

}  // namespace

template <typename S>
S detail::graph_loss(
    std::span<const S> z, std::span<const float> labels, const LossOptions& lo, std::span<S> dlog) noexcept {
  const std::size_t N = z.size();
  if (N == 0) return S(0);
  const bool grad = !dlog.empty();
  const S pw = static_cast<S>(lo.pos_weight), bw = static_cast<S>(lo.bce_weight),
          lw = static_cast<S>(lo.listwise_weight);
  // Eq. 4 with the positive-class weight, from the logits (softplus form: stable for any z).
  S bce = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const S y = static_cast<S>(labels[i]);
    bce += pw * y * softplus(-z[i]) + (S(1) - y) * softplus(z[i]);
    if (grad) dlog[i] = bw * ((pw * y + S(1) - y) * sigmoid(z[i]) - pw * y) / static_cast<S>(N);
  }
  S loss = bw * bce / static_cast<S>(N);
  if (lw > 0) {
    // Listwise: cross-entropy between softmax(z) and the labels normalised to sum 1.
    S ysum = 0, mx = z[0];
    for (std::size_t i = 0; i < N; ++i) {
      ysum += static_cast<S>(labels[i]);
      mx = std::max(mx, z[i]);
    }
    if (ysum > 0) {
      S se = 0;
      for (std::size_t i = 0; i < N; ++i) se += std::exp(z[i] - mx);
      const S lse = mx + std::log(se);
      S ce = 0;
      for (std::size_t i = 0; i < N; ++i) {
        const S y = static_cast<S>(labels[i]) / ysum;
        ce -= y * (z[i] - lse);
        if (grad) dlog[i] += lw * (std::exp(z[i] - lse) - y);
      }
      loss += lw * ce;
    }
  }
  return loss;
}

template float detail::graph_loss<float>(
    std::span<const float>, std::span<const float>, const LossOptions&, std::span<float>) noexcept;
template double detail::graph_loss<double>(
    std::span<const double>, std::span<const float>, const LossOptions&, std::span<double>) noexcept;

namespace {

template <typename S>
S loss_and_gradient_impl(const BasicModel<S>& model, const GraphInput& in, std::span<const float> labels,
    const LossOptions& lo, Workspace<S>& ws, std::span<S> grad, const TrainingNoise& noise, bool validated = false) {
  check_inputs(grad.size(), model.num_parameters(), labels, in.num_scored(), lo, noise);
  if (!validated) model.validate(in);
  auto& w = ws.impl();
  detail::forward_graph(model, in, w, noise);
  const ModelConfig& cfg = model.config();
  const auto P = detail::make_tensors<CMatMap<S>>(cfg, model.parameters().data());
  auto Gd = detail::make_tensors<MatMap<S>>(cfg, grad.data());
  const Index N = w.N, n = w.g.n, T = cfg.tc_width(), D = cfg.fused_width();
  if (N == 0) return S(0);
  // Loss and dL/dz (the calibration is not trained) over the scored nodes; known movable nodes
  // (after them) are context only, their logits take no gradient.
  auto dlog = w.d_logits.mat(N, 1);
  dlog.setZero();
  const auto Ns = static_cast<std::size_t>(in.num_scored());
  const S loss =
      detail::graph_loss<S>(std::span<const S>(w.head.logits.v.data(), Ns), labels, lo, std::span<S>(dlog.data(), Ns));
  // Link head -> dL/dv̂ (n x D).
  auto dvhat = w.d_vhat.mat(n, D);
  detail::head_backward(cfg, P.head, w.vhat.view(n, D), N, in.pair_priors, w.head,
      std::span<const S>(dlog.data(), static_cast<std::size_t>(N)), Gd.head, w.d_head, dvhat);
  // v̂ = [v*, x, attributes]: only v* carries parameters.
  auto dout = w.d_out.mat(n, T);
  dout = dvhat.leftCols(T);
  if (w.drop_out) detail::apply_mask(dout, w.out_mask.v.data());
  // TransformerConv -> dL/d(its input).
  const MatMap<S> Xtc = detail::tc_input(cfg, w);
  auto dX = w.d_xa.mat(n, Xtc.cols());
  detail::tc_backward(cfg, P.tc, Xtc, w.g, w.tc, dout, Gd.tc, w.d_tc, dX, w.drop_att ? w.tc.amask.v.data() : nullptr);
  // GATConv layers, last to first; the first one's input is data.
  for (int l = cfg.gat_layers - 1; l >= 0; --l) {
    auto& st = w.gat[static_cast<std::size_t>(l)];
    if (w.drop_feat) detail::apply_mask(dX, st.fmask.v.data());
    MatMap<S> Xin = l == 0 ? w.x0.view(n, cfg.input_width())
                           : (w.drop_feat ? w.gat[static_cast<std::size_t>(l - 1)].xd.view(n, cfg.gat_width())
                                          : w.gat[static_cast<std::size_t>(l - 1)].x.view(n, cfg.gat_width()));
    auto& next = (cfg.gat_layers - 1 - l) % 2 == 0 ? w.d_xb : w.d_xa;
    auto dXin = next.mat(n, Xin.cols());
    detail::gat_backward(P.gat[static_cast<std::size_t>(l)], Xin, w.g, st, dX, Gd.gat[static_cast<std::size_t>(l)],
        w.d_gat, l > 0 ? &dXin : static_cast<MatMap<S>*>(nullptr), w.drop_att ? st.amask.v.data() : nullptr);
    new (&dX) MatMap<S>(dXin);
  }
  return loss;
}

}  // namespace

float loss_and_gradient(const BasicModel<float>& model, const GraphInput& in, std::span<const float> labels,
    const LossOptions& loss, Workspace<float>& ws, std::span<float> grad, const TrainingNoise& noise) {
  return loss_and_gradient_impl(model, in, labels, loss, ws, grad, noise);
}
float detail::loss_and_gradient_validated(const BasicModel<float>& model, const GraphInput& in,
    std::span<const float> labels, const LossOptions& loss, Workspace<float>& ws, std::span<float> grad,
    const TrainingNoise& noise) {
  return loss_and_gradient_impl(model, in, labels, loss, ws, grad, noise, true);
}
double loss_and_gradient(const BasicModel<double>& model, const GraphInput& in, std::span<const float> labels,
    const LossOptions& loss, Workspace<double>& ws, std::span<double> grad, const TrainingNoise& noise) {
  return loss_and_gradient_impl(model, in, labels, loss, ws, grad, noise);
}

Adam::Adam(std::size_t num_parameters, double lr_, double beta1, double beta2, double eps, double wd)
    : lr(lr_), weight_decay(wd), b1_(beta1), b2_(beta2), eps_(eps), m_(num_parameters, 0.0), v_(num_parameters, 0.0) {}

void Adam::step(std::span<float> params, std::span<const float> grad) noexcept {
  ++t_;
  const double c1 = 1.0 - std::pow(b1_, static_cast<double>(t_)), c2 = 1.0 - std::pow(b2_, static_cast<double>(t_));
  const double decay = 1.0 - lr * weight_decay;
  // One bound and unaliased pointers, so that the loop vectorises (it runs once per batch over
  // every parameter); each element's arithmetic is unchanged.
  const std::size_t n = std::min({m_.size(), v_.size(), params.size(), grad.size()});
  double* __restrict m = m_.data();
  double* __restrict v = v_.data();
  float* __restrict p = params.data();
  const float* __restrict g = grad.data();
  const double b1 = b1_, b2 = b2_, eps = eps_, rate = lr;
  for (std::size_t i = 0; i < n; ++i) {
    const double gi = static_cast<double>(g[i]);
    m[i] = b1 * m[i] + (1.0 - b1) * gi;
    v[i] = b2 * v[i] + (1.0 - b2) * gi * gi;
    const double upd = rate * (m[i] / c1) / (std::sqrt(v[i] / c2) + eps);
    p[i] = static_cast<float>(static_cast<double>(p[i]) * decay - upd);
  }
}

}  // namespace csg::model
