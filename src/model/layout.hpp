#pragma once
// Internal to the model component: the one table of parameter tensors. Every tensor of a
// configuration is a TensorSpec row; the file layout (tensor_layout), the typed views the layers
// read (Tensors), the initialisation and the weights file all come from this table.

#include <array>
#include <new>
#include <string>
#include <vector>

#include "csg/model/model.hpp"
#include "kernels.hpp"

namespace csg::model::detail {

inline constexpr int kMaxGatLayers = 4;

/// What a tensor is, i.e. which field of Tensors it fills.
enum class Slot : std::uint8_t {
  gat_w,
  gat_att_src,
  gat_att_dst,
  gat_bias,
  tc_q_w,
  tc_q_b,
  tc_k_w,
  tc_k_b,
  tc_v_w,
  tc_v_b,
  tc_e_w,
  tc_skip_w,
  tc_skip_b,
  head_w1,
  head_b1,
  head_w2,
  head_b2,
  tc_beta_w,
  head_bilinear_t,
  head_bilinear_i,
  head_prior_w,
};

/// How init_random fills a tensor.
enum class Init : std::uint8_t {
  glorot,       ///< uniform ±sqrt(6 / (rows + cols)) (PyG's glorot, also for att_src / att_dst)
  bias,         ///< uniform ±1/sqrt(fan_in), fan_in = columns of the preceding weight
  prior_logit,  ///< 1/K on each prior table's log-odds column, 0 elsewhere
};

struct TensorSpec {
  Slot slot;
  int layer = 0;  ///< GATConv layer (0-based) for the gat_* slots
  const char* name = "";
  int rows = 0, cols = 0;
  Init init = Init::glorot;
};

/// The specs of one configuration, without allocating (the forward pass builds its views from it).
struct TensorSpecs {
  std::array<TensorSpec, 4 * kMaxGatLayers + 20> items{};
  std::size_t count = 0;
  const TensorSpec* begin() const noexcept { return items.data(); }
  const TensorSpec* end() const noexcept { return items.data() + count; }
};

/// Whether gemm_nt multiplies by this tensor as [out, in] weights (BasicModel packs these).
bool is_projection(Slot s) noexcept;

/// The table, in file order. Order rule: the paper's tensors first (so a version-1 file, which
/// has only those, maps onto the same offsets), then the optional ones.
TensorSpecs tensor_specs(const ModelConfig& cfg) noexcept;

/// Typed views of every tensor of one model over a flat parameter (or gradient) vector.
/// Tensors a configuration lacks are empty maps; `packed` (parameter views of a float model
/// only) holds the weights' packed copy for gemm_nt.
template <typename Map>
struct GatTensors {
  Map w{nullptr, 0, 0}, att_src{nullptr, 0, 0}, att_dst{nullptr, 0, 0}, bias{nullptr, 0, 0};
  const PackedWeights* packed = nullptr;
};
template <typename Map>
struct TcTensors {
  Map q_w{nullptr, 0, 0}, q_b{nullptr, 0, 0}, k_w{nullptr, 0, 0}, k_b{nullptr, 0, 0}, v_w{nullptr, 0, 0},
      v_b{nullptr, 0, 0}, e_w{nullptr, 0, 0}, skip_w{nullptr, 0, 0}, skip_b{nullptr, 0, 0}, beta_w{nullptr, 0, 0};
  const PackedWeights* packed = nullptr;
};
template <typename Map>
struct HeadTensors {
  Map w1{nullptr, 0, 0}, b1{nullptr, 0, 0}, w2{nullptr, 0, 0}, b2{nullptr, 0, 0};
  Map bt{nullptr, 0, 0}, bi{nullptr, 0, 0}, prior_w{nullptr, 0, 0};
  const PackedWeights* packed = nullptr;
};
template <typename Map>
struct Tensors {
  std::array<GatTensors<Map>, kMaxGatLayers> gat;
  TcTensors<Map> tc;
  HeadTensors<Map> head;
};

template <typename Map, typename Ptr>
Tensors<Map> make_tensors(const ModelConfig& cfg, Ptr base, const PackedWeights* packed = nullptr) {
  Tensors<Map> t;
  for (auto& g : t.gat) g.packed = packed;
  t.tc.packed = t.head.packed = packed;
  std::size_t off = 0;
  for (const TensorSpec& s : tensor_specs(cfg)) {
    Map m(base + off, s.rows, s.cols);
    off += static_cast<std::size_t>(s.rows) * static_cast<std::size_t>(s.cols);
    auto& g = t.gat[static_cast<std::size_t>(s.layer)];
    auto put = [&](Map& dst) { new (&dst) Map(m); };  // Eigen::Map has no assignment of its pointer
    switch (s.slot) {
      case Slot::gat_w: put(g.w); break;
      case Slot::gat_att_src: put(g.att_src); break;
      case Slot::gat_att_dst: put(g.att_dst); break;
      case Slot::gat_bias: put(g.bias); break;
      case Slot::tc_q_w: put(t.tc.q_w); break;
      case Slot::tc_q_b: put(t.tc.q_b); break;
      case Slot::tc_k_w: put(t.tc.k_w); break;
      case Slot::tc_k_b: put(t.tc.k_b); break;
      case Slot::tc_v_w: put(t.tc.v_w); break;
      case Slot::tc_v_b: put(t.tc.v_b); break;
      case Slot::tc_e_w: put(t.tc.e_w); break;
      case Slot::tc_skip_w: put(t.tc.skip_w); break;
      case Slot::tc_skip_b: put(t.tc.skip_b); break;
      case Slot::tc_beta_w: put(t.tc.beta_w); break;
      case Slot::head_w1: put(t.head.w1); break;
      case Slot::head_b1: put(t.head.b1); break;
      case Slot::head_w2: put(t.head.w2); break;
      case Slot::head_b2: put(t.head.b2); break;
      case Slot::head_bilinear_t: put(t.head.bt); break;
      case Slot::head_bilinear_i: put(t.head.bi); break;
      case Slot::head_prior_w: put(t.head.prior_w); break;
    }
  }
  return t;
}

template <typename S>
using Params = Tensors<CMatMap<S>>;
template <typename S>
using Grads = Tensors<MatMap<S>>;

}  // namespace csg::model::detail
