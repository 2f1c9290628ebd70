#pragma once
// Internal to the model component: the link head (paper Eq. 2; docs/method.md §3.3).
//
//   a_i = W1 [v̂_t, v̂_i, π_i] + b1            (π_i = pair priors of (t, i), only with kPriorHead)
//   z_i = w2 · ReLU(a_i) + b2
//         + (Bt v̂_t) · (Bi v̂_i) / √R          (bilinear term, rank R > 0)
//         + w_π · π_i                          (prior logit term, kPriorLogit)
//   p_i = σ(scale · z_i + bias + log_items · ln N)   (Calibration; identity while training)
//
// W1 splits into a target half, a node half and a prior part, so that the node half
// A_i = W1[:, D:2D] v̂_i (and Bi v̂_i) can be computed once per scene.

#include <span>

#include "kernels.hpp"
#include "layout.hpp"

namespace csg::model::detail {

template <typename S>
struct HeadState {
  Buf<S> a, bi;             // node half A (N x M) and Bi v̂ (N x R): per scene
  Buf<S> at, bt;            // target half a_t = W1[:, :D] v̂_t + b1 (1 x M) and Bt v̂_t (1 x R)
  Buf<S> hz, logits, prob;  // pre-ReLU (N x M), z (N), p (N)
};

template <typename S>
struct HeadScratch {
  Buf<S> dhz, dat, dbt, dbi;
};

/// Node half for the N scene rows of `vhat` (N x D).
template <typename S>
void head_nodes(
    const ModelConfig& cfg, const HeadTensors<CMatMap<S>>& P, const MatMap<S>& vhat, HeadState<S>& st) noexcept;

/// Target half from v̂_t (1 x D), then logits and probabilities of every scene node from the node
/// half in `nodes` (which may be `st` itself or a scene cache's state); `priors` is N x P (used
/// with kPriorHead / kPriorLogit). `scored`: the number of scored items, the N of the
/// calibration's ln N term (GraphInput::num_scored). Results go to `st`.
template <typename S>
void head_target(const ModelConfig& cfg, const HeadTensors<CMatMap<S>>& P, const MatMap<S>& vhat_t,
    const HeadState<S>& nodes, Index N, const Eigen::MatrixXf& priors, const Calibration& calib, Index scored,
    HeadState<S>& st) noexcept;

/// head_target with the node half given as N x M rows `a_rows` (and N x R rows `bi_rows` with
/// a bilinear term), e.g. one target's block of a batched forward.
template <typename S>
void head_target_rows(const ModelConfig& cfg, const HeadTensors<CMatMap<S>>& P, const MatMap<S>& vhat_t,
    const S* a_rows, const S* bi_rows, Index N, const Eigen::MatrixXf& priors, const Calibration& calib, Index scored,
    HeadState<S>& st) noexcept;

/// Reverse of head_nodes + head_target with the full-graph state `st` (calibration is not part
/// of training): from dL/dz (N) adds the parameter gradients to `G` and writes dL/dv̂ for the N
/// scene rows and the target row (rows 0..N of dvhat, (N+1) x D).
template <typename S>
void head_backward(const ModelConfig& cfg, const HeadTensors<CMatMap<S>>& P, const MatMap<S>& vhat, Index N,
    const Eigen::MatrixXf& priors, const HeadState<S>& st, std::span<const S> dlogits, HeadTensors<MatMap<S>>& G,
    HeadScratch<S>& w, MatMap<S>& dvhat) noexcept;

}  // namespace csg::model::detail
