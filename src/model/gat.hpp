#pragma once
// Internal to the model component: the GATConv layer (docs/method.md §3.1) followed by ELU.
//
//   h_j    = W x_j                                              (no bias)
//   e_ij   = LeakyReLU_0.2( a_src · h_j + a_dst · h_i )          per head, j ∈ N(i) ∪ {i}
//   α_ij   = softmax_j(e_ij)                                     (softmax_group)
//   z_i    = Σ_j α_ij h_j  (heads concatenated)  + bias
//   x'_i   = ELU(z_i)

#include "graph.hpp"
#include "kernels.hpp"
#include "layout.hpp"
#include "stage_clock.hpp"

namespace csg::model::detail {

/// Forward state of one GATConv layer over a graph of n nodes.
template <typename S>
struct GatState {
  Buf<S> h, ssrc, sdst, alpha, z, x;  // h = W x; scores per (node, head); α per (edge, head); z pre-ELU; x = ELU(z)
  // Training noise only: the attention mask (edge, head), the output mask and the dropped output.
  Buf<S> amask, fmask, xd;
};

/// Backward scratch shared by all GATConv layers (they run one after another).
template <typename S>
struct GatScratch {
  Buf<S> dz, dh, dss, dsd, dalpha;
};

/// Scratch of one target row (forward_target).
template <typename S>
struct GatRowScratch {
  Buf<S> h, alpha, z;
};

/// The layer over `g` for inputs X (n x in). `amask` (Eg x H, or null) multiplies the attention
/// coefficients (dropout); the undropped coefficients stay in st.alpha. `clock`, if given, takes
/// a lap after the projection (StageClock::projections) and after the attention.
template <typename S>
void gat_forward(const GatTensors<CMatMap<S>>& P, const MatMap<S>& X, const Graph& g, GatState<S>& st,
    const S* amask = nullptr, StageClock* clock = nullptr) noexcept;

/// gat_forward after its projection: st.h (n x HC) must hold W x already (the batched forward
/// assembles it from cached parts).
template <typename S>
void gat_attend_all(
    const GatTensors<CMatMap<S>>& P, const Graph& g, GatState<S>& st, const S* amask = nullptr) noexcept;

/// The target's row of the layer when the scene nodes do not depend on the target
/// (TargetFlow::into_target): its incoming list is itself and every scene node, whose projected
/// states h_j and source scores come from `scene` (computed by gat_forward over the N scene
/// nodes). Writes ELU(z_t) into `out` (1 x HC).
template <typename S>
void gat_target_row(const GatTensors<CMatMap<S>>& P, const MatMap<S>& xt, const GatState<S>& scene, Index N,
    GatRowScratch<S>& w, MatMap<S>& out) noexcept;

/// Reverse of gat_forward: from dX (gradient of the layer's ELU output, n x HC) adds the
/// parameter gradients to `G` and, if `dXin` is non-null, writes the gradient of the input.
template <typename S>
void gat_backward(const GatTensors<CMatMap<S>>& P, const MatMap<S>& Xin, const Graph& g, GatState<S>& st,
    const MatMap<S>& dx, GatTensors<MatMap<S>>& G, GatScratch<S>& w, MatMap<S>* dXin, const S* amask) noexcept;

}  // namespace csg::model::detail
