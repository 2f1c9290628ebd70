#pragma once
// Internal to the model component: the TransformerConv with edge features (docs/method.md §3.2).
//
//   q_i = W_q x_i + b_q,  k_j = W_k x_j + b_k,  v_j = W_v x_j + b_v,  r_i = W_s x_i + b_s
//   E_ij = W_e e_ij                                  (no bias; e_ij = [table row, numeric, priors])
//   α_ij = softmax_j( q_i · (k_j + E_ij) / √C )      per head, j ∈ N(i) (no self-loops)
//   m_i  = Σ_j α_ij (v_j + E_ij)                      (heads concatenated; 0 without incoming edges)
//   out_i = m_i + r_i, or with the gate (PyG beta=True)
//   β_i = σ(w_β · [m_i, r_i, m_i − r_i]),  out_i = β_i r_i + (1 − β_i) m_i
//
// E_ij is computed per part, each once: the edge-table projection per table row (category pair),
// the numeric part per scene edge, the prior part per scene node (its target link).

#include <span>

#include "graph.hpp"
#include "kernels.hpp"
#include "layout.hpp"
#include "stage_clock.hpp"

namespace csg::model::detail {

template <typename S>
struct TcState {
  Index U = 0, E = 0, N = 0;      // table rows, scene edges, scene nodes (prior rows)
  Buf<S> table, numeric, priors;  // the layer's edge inputs
  // Float: the caller's edge table itself (column-major, which the product reads as it is),
  // in place of the copy `table`; valid while the GraphInput of the last tc_load lives.
  const Eigen::MatrixXf* table_in = nullptr;
  Buf<S> q, k, v, s, ptab, enumeric, epri, eall, alpha, m, beta, out;
  Buf<S> amask;  // training noise: attention mask (edge, head)
};

template <typename S>
struct TcScratch {
  Buf<S> dm, ds, dq, dk, dv, dptab, denum, depri, deall, dalpha;
};

template <typename S>
struct TcRowScratch {
  Buf<S> q, s, pq, alpha, wr, m, out, epri;
};

/// Copies the edge inputs of `in` into `st` (numeric, the pair priors when the model feeds them
/// to the target links, and the table unless it can be read in place: see table_in).
template <typename S>
void tc_load(const ModelConfig& cfg, const GraphInput& in, TcState<S>& st);

/// The layer over `g` for inputs X (n x Tin), into st.out (n x T).
template <typename S>
void tc_forward(const ModelConfig& cfg, const TcTensors<CMatMap<S>>& P, const MatMap<S>& X, const Graph& g,
    TcState<S>& st, const S* amask = nullptr, StageClock* clock = nullptr) noexcept;

/// The target's row when scene nodes do not depend on the target: incoming from every scene node
/// with the edge rows `tef` (N) and the target's pair priors `priors` (N x P, used when the model
/// feeds them to the target links). Keys, values and the table projection come from `scene`
/// (tc_forward over the N scene nodes). Writes the row into `out` (1 x T).
template <typename S>
void tc_target_row(const ModelConfig& cfg, const TcTensors<CMatMap<S>>& P, const MatMap<S>& xt, const TcState<S>& scene,
    std::span<const std::int32_t> tef, const Eigen::MatrixXf& priors, TcRowScratch<S>& w, MatMap<S>& out) noexcept;

/// Reverse of tc_forward: from dOut (n x T) adds the parameter gradients to `G` and writes the
/// gradient of the input into dX (n x Tin).
template <typename S>
void tc_backward(const ModelConfig& cfg, const TcTensors<CMatMap<S>>& P, const MatMap<S>& X, const Graph& g,
    TcState<S>& st, const MatMap<S>& dout, TcTensors<MatMap<S>>& G, TcScratch<S>& w, MatMap<S>& dX,
    const S* amask) noexcept;

}  // namespace csg::model::detail
