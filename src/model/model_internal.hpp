#pragma once
// Internal to the model component: the workspace / scene-cache layouts and the tensor views
// shared by the forward pass, the backward pass and the weights file.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "csg/model/model.hpp"
#include "csg/model/training.hpp"

namespace csg::model::detail {

using Index = Eigen::Index;
template <typename S> using RowMat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename S> using MatMap = Eigen::Map<RowMat<S>>;
template <typename S> using CMatMap = Eigen::Map<const RowMat<S>>;

/// A buffer that only grows, so that reuse at the same or a smaller size never allocates.
template <typename S>
struct Buf {
  std::vector<S> v;
  MatMap<S> mat(Index rows, Index cols) {
    const auto n = static_cast<std::size_t>(rows * cols);
    if (v.size() < n) v.resize(n);
    return MatMap<S>(v.data(), rows, cols);
  }
  MatMap<S> zeros(Index rows, Index cols) {
    auto m = mat(rows, cols);
    m.setZero();
    return m;
  }
};

/// Y (+)= X * W^T for row-major X (n x K) and W (M x K), in blocks small enough that Eigen's GEMM
/// keeps its packing buffers on the stack (EIGEN_STACK_ALLOCATION_LIMIT, 128 KiB): without this
/// the hot path would malloc for N or K beyond a few hundred.
template <typename Y, typename X, typename W>
void gemm_nt(Y&& y, const X& x, const W& w, bool accumulate) noexcept {
  constexpr Index kRows = 96, kDepth = 128, kCols = 128;
  const Index n = x.rows(), K = x.cols(), M = w.rows();
  if (!accumulate) y.setZero();
  for (Index r = 0; r < n; r += kRows) {
    const Index nr = std::min(kRows, n - r);
    for (Index c = 0; c < M; c += kCols) {
      const Index nc = std::min(kCols, M - c);
      for (Index k = 0; k < K; k += kDepth) {
        const Index nk = std::min(kDepth, K - k);
        y.block(r, c, nr, nc).noalias() += x.block(r, k, nr, nk) * w.block(c, k, nc, nk).transpose();
      }
    }
  }
}

/// Message-passing graph of one query, as incoming-edge lists (CSR by destination).
struct Graph {
  Index n = 0;                      // nodes of the graph (N scene nodes [+ target])
  std::vector<std::int32_t> off;    // n+1, TransformerConv edges (no self-loops)
  std::vector<std::int32_t> src, row, num;  // per edge: source, edge_table row, edge_numeric row or -1
  std::vector<std::int32_t> goff, gsrc;     // GATConv edges: one self-loop first, then off's edges
};

/// Views of the named tensors of one model (row-major, [out, in]): read-only over the parameters,
/// mutable over a gradient vector of the same layout.
template <typename Map>
struct TensorViews {
  using M = Map;
  M g1_w, g1_as, g1_ad, g1_b, g2_w, g2_as, g2_ad, g2_b;
  M q_w, q_b, k_w, k_b, v_w, v_b, e_w, s_w, s_b, beta_w;
  M h1_w, h1_b, h2_w, h2_b;
};
template <typename S>
using Params = TensorViews<CMatMap<S>>;
template <typename S>
using Grads = TensorViews<MatMap<S>>;

/// Tensor order of tensor_layout(); lin_beta (only with cfg.beta) is last.
enum TensorId : int {
  t_g1_w, t_g1_as, t_g1_ad, t_g1_b, t_g2_w, t_g2_as, t_g2_ad, t_g2_b,
  t_q_w, t_q_b, t_k_w, t_k_b, t_v_w, t_v_b, t_e_w, t_s_w, t_s_b,
  t_h1_w, t_h1_b, t_h2_w, t_h2_b, t_beta_w, t_count
};

template <typename View, typename Ptr>
View make_view(const std::vector<TensorInfo>& layout, Ptr p) {
  auto at = [&](int id) {
    if (id >= static_cast<int>(layout.size())) return typename View::M(p, 0, 0);
    const TensorInfo& t = layout[static_cast<std::size_t>(id)];
    return typename View::M(p + t.offset, t.rows, t.cols);
  };
  return View{at(t_g1_w), at(t_g1_as), at(t_g1_ad), at(t_g1_b), at(t_g2_w), at(t_g2_as), at(t_g2_ad),
              at(t_g2_b), at(t_q_w),  at(t_q_b),   at(t_k_w),   at(t_k_b),  at(t_v_w),  at(t_v_b),
              at(t_e_w),  at(t_s_w),  at(t_s_b),   at(t_beta_w), at(t_h1_w), at(t_h1_b), at(t_h2_w),
              at(t_h2_b)};
}

/// Forward state of one GATConv layer.
template <typename S>
struct GatState {
  Buf<S> h, ssrc, sdst, alpha, z, x;  // h = W x; scores; alpha per (edge, head); z pre-ELU; x = ELU(z)
  // Training noise only: attention mask (edge, head) and feature mask / dropped output (n x HC).
  // Masks hold 0 or 1/(1-p), so that the dropped value is a product the backward pass can reuse.
  Buf<S> amask, fmask, xd;
};

template <typename S>
struct WorkspaceImpl {
  Graph g;
  Index N = 0, U = 0, E = 0;
  Buf<S> x0, table, numeric;
  GatState<S> gat1, gat2;
  Buf<S> q, k, v, s, ptab, enum_, alpha, m, beta, out;  // TransformerConv
  Buf<S> a, hz, logits, prob;                         // link head
  // per-target scratch of forward_target
  Buf<S> t_x0, t_h, t_ss, t_sd, t_alpha, t_z, t_x1, t_x2, t_q, t_s, t_m, t_out, t_pq, t_w, t_a;
  // backward scratch
  // training noise (TrainingNoise): flags of the last forward_graph and the masks it drew
  bool drop_att = false, drop_feat = false;
  Buf<S> x0_mask, tc_amask, out_mask;
  Buf<S> d_hz, d_out, d_m, d_q, d_k, d_v, d_s, d_ptab, d_enum, d_x, d_z, d_h, d_ss, d_sd, d_alpha, d_x2, d_x1;
};

/// The full-graph forward pass (scene + target) into `w`, with optional training noise (dropout
/// masks drawn from `noise.seed`; none when both rates are 0). `in` must be validated already.
template <typename S>
void forward_graph(const BasicModel<S>& model, const GraphInput& in, WorkspaceImpl<S>& w, const TrainingNoise& noise);

template <typename S>
struct SceneCacheImpl {
  WorkspaceImpl<S> ws;  // scene-only forward state (graph of the N scene nodes)
  bool ready = false;
};

}  // namespace csg::model::detail
