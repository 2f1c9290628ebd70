#pragma once
// Internal to the model component: the forward state of one query (the layers' states, in
// order) and the full-graph forward pass shared by inference and training.

#include <array>
#include <span>

#include "csg/model/gradients.hpp"
#include "csg/model/model.hpp"
#include "gat.hpp"
#include "graph.hpp"
#include "kernels.hpp"
#include "layout.hpp"
#include "link_head.hpp"
#include "stage_clock.hpp"
#include "transformer_conv.hpp"

namespace csg::model::detail {

template <typename S>
struct WorkspaceImpl {
  StageClock clock;  // forward_graph's per-stage times (Workspace::time_stages)
  Graph g;
  Index N = 0;
  Buf<S> x0;                                   // n x input_width: [x, attributes, node-input priors]
  std::array<GatState<S>, kMaxGatLayers> gat;  // one state per GATConv layer
  TcState<S> tc;
  Buf<S> vhat;  // n x D: v̂ = [v*, x, attributes]
  HeadState<S> head;
  // forward_target: the target's rows through the layers
  Buf<S> t_x0, t_vhat;
  std::array<Buf<S>, kMaxGatLayers> t_x;
  GatRowScratch<S> t_gat;
  TcRowScratch<S> t_tc;
  // forward_many: one query graph, the cached [x, attributes] shares of the first projection
  // and of the head's node half, and the T x N probabilities
  Graph g1;
  Buf<S> b_hs, b_ax, b_bx, b_out;
  // training noise of the last forward_graph: which dropouts ran and their masks
  bool drop_in = false, drop_att = false, drop_feat = false, drop_out = false;  // drop_out: v* has a mask
  Buf<S> x0_mask, out_mask;
  // backward scratch
  GatScratch<S> d_gat;
  TcScratch<S> d_tc;
  HeadScratch<S> d_head;
  Buf<S> d_vhat, d_out, d_xa, d_xb, d_logits;
};

template <typename S>
struct SceneCacheImpl {
  WorkspaceImpl<S> ws;  // scene-only forward state (graph of the N scene nodes)
  Index scored = 0;     // GraphInput::num_scored of the prepared scene
  bool ready = false;
};

/// The full-graph forward pass (scene + target) into `w`, with optional training noise (dropout
/// masks drawn from `noise.seed`; none when every rate is 0). `in` must be validated already.
template <typename S>
void forward_graph(const BasicModel<S>& model, const GraphInput& in, WorkspaceImpl<S>& w, const TrainingNoise& noise);

/// BasicModel::forward without its input check, for inputs validated already (the trainer's
/// per-epoch evaluation): the probabilities p_i, pointing into `w`.
template <typename S>
std::span<const S> forward_validated(const BasicModel<S>& model, const GraphInput& in, WorkspaceImpl<S>& w) {
  forward_graph(model, in, w, TrainingNoise{});
  return {w.head.prob.v.data(), static_cast<std::size_t>(w.N)};
}

/// The input of the TransformerConv of the last forward_graph: the (dropped) output of the last
/// GATConv layer, or x0 without GATConv layers.
template <typename S>
MatMap<S> tc_input(const ModelConfig& cfg, WorkspaceImpl<S>& w) noexcept {
  const Index n = w.g.n;
  if (cfg.gat_layers == 0) return w.x0.view(n, cfg.input_width());
  auto& last = w.gat[static_cast<std::size_t>(cfg.gat_layers - 1)];
  return w.drop_feat ? last.xd.view(n, cfg.gat_width()) : last.x.view(n, cfg.gat_width());
}

}  // namespace csg::model::detail
