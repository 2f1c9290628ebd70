#include "layout.hpp"

namespace csg::model::detail {

namespace {
// Names of the GATConv tensors per layer (the layer count is at most kMaxGatLayers).
constexpr const char* kGatNames[kMaxGatLayers][4] = {{"gat1.lin.weight", "gat1.att_src", "gat1.att_dst", "gat1.bias"},
    {"gat2.lin.weight", "gat2.att_src", "gat2.att_dst", "gat2.bias"},
    {"gat3.lin.weight", "gat3.att_src", "gat3.att_dst", "gat3.bias"},
    {"gat4.lin.weight", "gat4.att_src", "gat4.att_dst", "gat4.bias"}};
}  // namespace

TensorSpecs tensor_specs(const ModelConfig& c) noexcept {
  const int H = c.gat_heads, Cg = c.gat_channels, G1 = c.gat_width(), T = c.tc_width(), Tin = c.tc_input_width();
  const int M = c.mlp_hidden, D = c.fused_width();
  struct List {
    TensorSpecs s;
    void push_back(const TensorSpec& x) noexcept { s.items[s.count++] = x; }
  } t;
  for (int l = 0; l < c.gat_layers && l < kMaxGatLayers; ++l) {
    const auto& n = kGatNames[l];
    const int in = l == 0 ? c.input_width() : G1;
    t.push_back({Slot::gat_w, l, n[0], G1, in, Init::glorot});
    t.push_back({Slot::gat_att_src, l, n[1], H, Cg, Init::glorot});
    t.push_back({Slot::gat_att_dst, l, n[2], H, Cg, Init::glorot});
    t.push_back({Slot::gat_bias, l, n[3], 1, G1, Init::bias});
  }
  t.push_back({Slot::tc_q_w, 0, "tc.lin_query.weight", T, Tin, Init::glorot});
  t.push_back({Slot::tc_q_b, 0, "tc.lin_query.bias", 1, T, Init::bias});
  t.push_back({Slot::tc_k_w, 0, "tc.lin_key.weight", T, Tin, Init::glorot});
  t.push_back({Slot::tc_k_b, 0, "tc.lin_key.bias", 1, T, Init::bias});
  t.push_back({Slot::tc_v_w, 0, "tc.lin_value.weight", T, Tin, Init::glorot});
  t.push_back({Slot::tc_v_b, 0, "tc.lin_value.bias", 1, T, Init::bias});
  t.push_back({Slot::tc_e_w, 0, "tc.lin_edge.weight", T, c.tc_edge_width(), Init::glorot});
  t.push_back({Slot::tc_skip_w, 0, "tc.lin_skip.weight", T, Tin, Init::glorot});
  t.push_back({Slot::tc_skip_b, 0, "tc.lin_skip.bias", 1, T, Init::bias});
  t.push_back({Slot::head_w1, 0, "head.lin1.weight", M, c.head_input_width(), Init::glorot});
  t.push_back({Slot::head_b1, 0, "head.lin1.bias", 1, M, Init::bias});
  t.push_back({Slot::head_w2, 0, "head.lin2.weight", 1, M, Init::glorot});
  t.push_back({Slot::head_b2, 0, "head.lin2.bias", 1, 1, Init::bias});
  if (c.beta) t.push_back({Slot::tc_beta_w, 0, "tc.lin_beta.weight", 1, 3 * T, Init::glorot});
  if (c.bilinear_rank > 0) {
    t.push_back({Slot::head_bilinear_t, 0, "head.bilinear_target.weight", c.bilinear_rank, D, Init::glorot});
    t.push_back({Slot::head_bilinear_i, 0, "head.bilinear_item.weight", c.bilinear_rank, D, Init::glorot});
  }
  if (c.uses(kPriorLogit))
    t.push_back({Slot::head_prior_w, 0, "head.prior.weight", 1, c.pair_priors, Init::prior_logit});
  return t.s;
}

bool is_projection(Slot s) noexcept {
  switch (s) {
    case Slot::gat_w:
    case Slot::tc_q_w:
    case Slot::tc_k_w:
    case Slot::tc_v_w:
    case Slot::tc_e_w:
    case Slot::tc_skip_w:
    case Slot::head_w1:
    case Slot::head_bilinear_t:
    case Slot::head_bilinear_i: return true;
    default: return false;
  }
}

}  // namespace csg::model::detail
