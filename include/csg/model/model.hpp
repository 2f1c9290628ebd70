#pragma once
/// @file model/model.hpp
/// The CSG-TL model (paper Sec. IV-A, Eq. 2-3; docs/method.md §3): GATConv layers over the node
/// inputs, one TransformerConv with edge features, v̂ = [v*, v], and a link head with a sigmoid,
/// all with PyTorch Geometric semantics so that numbers can be cross-checked against PyTorch.
/// Beyond the paper, every addition is an option recorded in the weights file: map attributes of
/// the items, prior features of each (target, item) pair and where they enter, a bilinear term in
/// the head, the number of GATConv layers, and a calibration of the output.
///
/// Inference is `const` and thread-safe (one Workspace per thread); after the first call with
/// a given size the hot path allocates nothing.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "csg/model/graph_input.hpp"

namespace csg::model {

/// How messages flow on the target–node links.
enum class TargetFlow : std::uint8_t {
  into_target,  ///< node_i -> target only: scene node states do not depend on the target
  both_ways,    ///< node_i -> target and target -> node_i (the paper's figure)
};
const char* to_string(TargetFlow f) noexcept;
bool parse_target_flow(std::string_view s, TargetFlow& out) noexcept;

/// Where the pair priors (GraphInput::pair_priors) enter the model; a bit set.
enum PriorUse : std::uint8_t {
  kPriorNone = 0,
  kPriorNodeInput = 1,   ///< appended to each scene node's input row (the target's row gets zeros)
  kPriorTargetEdge = 2,  ///< appended to the TransformerConv feature of the target–node links
  kPriorHead = 4,        ///< appended to the link head's input [v̂_t, v̂_i, prior_i]
  kPriorLogit = 8,       ///< a learned linear term w·prior_i added to the logit
};
/// "node_input+target_edge+head+logit" style names; "none" for 0.
std::string prior_use_to_string(std::uint8_t use);
/// Inverse of prior_use_to_string() ("+" or "," separated); false on an unknown name.
bool parse_prior_use(std::string_view s, std::uint8_t& out) noexcept;

/// Architecture. Every field is recorded in the weights file.
struct ModelConfig {
  int node_features = 0;          ///< F, width of node_features / target_features rows
  int node_attributes = 0;        ///< A, width of node_attributes rows (0 = none)
  int pair_priors = 0;            ///< P, width of pair_priors rows (0 = none): blocks of 3 per prior table, then
                                  ///< the knowledge_features columns
  int knowledge_features = 0;     ///< K, the last K of the P columns: knowledge-match features (docs/method.md §2.4)
  int edge_text_features = 0;     ///< D_text, width of edge_table rows
  int edge_numeric_features = 0;  ///< G, width of edge_numeric rows (may be 0)
  int gat_layers = 2;             ///< GATConv layers before the TransformerConv (0..4; the paper: 2)
  int gat_heads = 4;              ///< heads of every GATConv layer (concatenated)
  int gat_channels = 32;          ///< channels per head of every GATConv layer
  int tc_heads = 4;               ///< heads of the TransformerConv (concatenated)
  int tc_channels = 32;           ///< channels per head of the TransformerConv
  int mlp_hidden = 64;            ///< hidden width of the link head
  int bilinear_rank = 0;          ///< rank R of the head's bilinear term (Bt v̂_t)·(Bi v̂_i)/√R; 0 = off
  bool beta = false;              ///< TransformerConv gate (PyG beta=True)
  TargetFlow flow = TargetFlow::into_target;
  std::uint8_t prior_use = kPriorNone;  ///< PriorUse bits; must be 0 when pair_priors is 0

  bool uses(PriorUse u) const noexcept { return pair_priors > 0 && (prior_use & u) != 0; }
  int gat_width() const noexcept { return gat_heads * gat_channels; }
  int tc_width() const noexcept { return tc_heads * tc_channels; }
  /// Width of the first layer's input rows: [x, attributes, priors if kPriorNodeInput].
  int input_width() const noexcept {
    return node_features + node_attributes + (uses(kPriorNodeInput) ? pair_priors : 0);
  }
  /// Width of the TransformerConv's input rows.
  int tc_input_width() const noexcept { return gat_layers > 0 ? gat_width() : input_width(); }
  /// Width of a TransformerConv edge feature: [edge_table row, numeric, priors if kPriorTargetEdge].
  int tc_edge_width() const noexcept {
    return edge_text_features + edge_numeric_features + (uses(kPriorTargetEdge) ? pair_priors : 0);
  }
  /// Width D of v̂ = [v*, x, attributes].
  int fused_width() const noexcept { return tc_width() + node_features + node_attributes; }
  /// Width of the link head's input: [v̂_t, v̂_i, priors if kPriorHead].
  int head_input_width() const noexcept { return 2 * fused_width() + (uses(kPriorHead) ? pair_priors : 0); }
  /// Per-scene caching (prepare_scene) is possible: scene nodes never depend on the target.
  bool scene_cacheable() const noexcept { return flow == TargetFlow::into_target && !uses(kPriorNodeInput); }
  /// Throws Error(invalid) naming the field if a width is out of range or options conflict.
  void validate(const std::string& file) const;
  bool operator==(const ModelConfig&) const = default;
};

/// The paper's CSG-TL: two GATConv layers (4 × 32, ELU), a TransformerConv (4 × 32), v̂ = [v*, v]
/// and an MLP head (64, ReLU) on [v̂_t, v̂_i]; no attributes, priors or bilinear term.
ModelConfig paper_config(
    int node_features, int edge_text_features, int edge_numeric_features, TargetFlow flow = TargetFlow::both_ways);

/// An affine map of the logit before the sigmoid, p = σ(scale·z + bias + log_items·ln N), with N
/// the number of scored items of the graph (Platt scaling with the scene size as a second input;
/// a pure temperature when bias = log_items = 0), fitted on validation data after training.
/// Identity by default. The ln N term is there because a ranking (listwise) loss fixes the logits
/// only up to a per-graph shift: the chance that one given item holds the target falls with the
/// number of items, so one (scale, bias) cannot fit a 20-item room and a 150-item house at once.
struct Calibration {
  double scale = 1.0;
  double bias = 0.0;
  double log_items = 0.0;
  bool operator==(const Calibration&) const = default;
};

/// One named parameter tensor inside the flat parameter vector (row-major, PyTorch's
/// `[out, in]` convention for linear weights).
struct TensorInfo {
  std::string name;
  int rows = 0;
  int cols = 0;
  std::size_t offset = 0;  ///< in elements
  std::size_t size() const noexcept { return static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols); }
};

/// The tensors of a model with configuration `cfg`, in file order (docs/model-format.md).
std::vector<TensorInfo> tensor_layout(const ModelConfig& cfg);

namespace detail {
template <typename Scalar>
struct WorkspaceImpl;
template <typename Scalar>
struct SceneCacheImpl;
}  // namespace detail

/// Seconds one full forward pass (BasicModel::forward) spent per stage, for profiling
/// (docs/performance.md, "Where the forward's time goes").
struct ForwardStageTimes {
  double inputs = 0;       ///< input rows and the message-passing graph (CSR) built from the GraphInput
  double projections = 0;  ///< the dense products: GAT W, TransformerConv q, k, v, skip and edge projections
  double gathers = 0;      ///< TransformerConv's per-edge rows e_ij (table + numeric + prior parts), double
                           ///< precision; float gathers them inside the attention kernel (in `attention`)
  double attention = 0;    ///< scores, grouped softmax and weighted aggregation (GAT and TransformerConv)
  double head = 0;         ///< v̂ fusion and the link head (Eq. 2)
  double total() const noexcept { return inputs + projections + gathers + attention + head; }
};

/// Scratch memory of one thread's forward passes; reuse it so that the hot path allocates
/// nothing after warm-up. Not shareable between threads running at the same time.
template <typename Scalar>
class Workspace {
 public:
  Workspace();
  ~Workspace();
  Workspace(Workspace&&) noexcept;
  Workspace& operator=(Workspace&&) noexcept;
  /// Times forward()'s stages from now on (off by default: a clock read per stage when on).
  void time_stages(bool on) noexcept;
  /// The last forward()'s stage times; zeros unless time_stages(true).
  ForwardStageTimes stage_times() const noexcept;
  detail::WorkspaceImpl<Scalar>& impl() noexcept { return *impl_; }

 private:
  std::unique_ptr<detail::WorkspaceImpl<Scalar>> impl_;
};

/// Per-scene states for a scene_cacheable() model: every scene node's layer states, the
/// edge-table projection and the link head's node half, so that one more target costs only its
/// own rows.
template <typename Scalar>
class SceneCache {
 public:
  SceneCache();
  ~SceneCache();
  SceneCache(SceneCache&&) noexcept;
  SceneCache& operator=(SceneCache&&) noexcept;
  detail::SceneCacheImpl<Scalar>& impl() noexcept { return *impl_; }
  const detail::SceneCacheImpl<Scalar>& impl() const noexcept { return *impl_; }
  /// Number of scene nodes the cache was built for (0 if empty).
  int num_nodes() const noexcept;

 private:
  std::unique_ptr<detail::SceneCacheImpl<Scalar>> impl_;
};

namespace detail {
struct PackedWeights;  // src/model/packed_weights.cpp

/// A float model's weight matrices in the layout of the dense-product kernel (docs/method.md
/// §3.5), made by the first forward pass after the parameters were last handed out for
/// writing, so that inference does not repack the same weights on every call. Copies start
/// empty (they pack again on first use).
class WeightPackSlot {
 public:
  WeightPackSlot() noexcept = default;
  WeightPackSlot(const WeightPackSlot&) noexcept {}
  WeightPackSlot& operator=(const WeightPackSlot&) noexcept {
    reset();
    return *this;
  }
  ~WeightPackSlot();
  /// Drops the packed copy (the parameters may change).
  void reset() noexcept;
  /// The packed copy of `params` (laid out as `cfg`'s tensors), made on the first call after a
  /// reset; thread-safe.
  const PackedWeights& get(const ModelConfig& cfg, const float* params) const;

 private:
  mutable std::mutex mu_;
  mutable std::atomic<const PackedWeights*> packed_{nullptr};
};
}  // namespace detail

/// The CSG-TL model with parameters of type Scalar (float for inference, double for gradient
/// checks).
template <typename Scalar>
class BasicModel {
 public:
  /// A model with all parameters zero.
  explicit BasicModel(ModelConfig cfg);

  const ModelConfig& config() const noexcept { return cfg_; }
  const std::vector<TensorInfo>& tensors() const noexcept { return layout_; }
  /// All parameters, flat, in tensors() order. The span is for writes before the next forward
  /// pass: each call drops the float kernels' packed copy of the weights, which the next forward
  /// makes from the new values, so write through a span taken after the last forward.
  std::span<Scalar> parameters() noexcept {
    pack_.reset();
    return params_;
  }
  std::span<const Scalar> parameters() const noexcept { return params_; }
  /// The tensor called `name`, or nullptr.
  const TensorInfo* find_tensor(const std::string& name) const noexcept;
  std::size_t num_parameters() const noexcept { return params_.size(); }

  const Calibration& calibration() const noexcept { return calib_; }
  /// Throws Error(invalid) unless scale > 0 and both are finite.
  void set_calibration(const Calibration& c);

  /// Seeded initialisation like PyG: Glorot-uniform weights and attention vectors, biases
  /// uniform in ±1/sqrt(fan_in) (non-zero so that tests exercise them). The prior logit term
  /// starts at 1/K on each prior table's log-odds column (K = P/3) and 0 elsewhere, so an
  /// untrained model ranks like the priors. Same seed, same model on every platform.
  void init_random(std::uint64_t seed);

  /// The same model with parameters converted to another scalar type.
  template <typename Other>
  BasicModel<Other> cast() const {
    BasicModel<Other> m(cfg_);
    auto dst = m.parameters();
    for (std::size_t i = 0; i < params_.size(); ++i) dst[i] = static_cast<Other>(params_[i]);
    m.set_calibration(calib_);
    return m;
  }

  /// Throws Error(invalid) (file "GraphInput", field e.g. "edge_dst[4]") if `in` does not fit
  /// this model: widths, index ranges, self-loops, non-finite values.
  void validate(const GraphInput& in) const;

  /// Likelihood p_i that the target is linked to scene node i (Eq. 2), calibrated, for i < N.
  /// The span points into `ws` and stays valid until its next use. Validates `in` first.
  std::span<const Scalar> forward(const GraphInput& in, Workspace<Scalar>& ws) const;
  /// The logits z_i of the last forward() / forward_target() with `ws` (before calibration).
  std::span<const Scalar> last_logits(const Workspace<Scalar>& ws) const noexcept;

  /// scene_cacheable() models only (Error(unsupported) otherwise): computes the scene's node
  /// states once. The target fields of `in` are ignored.
  void prepare_scene(const GraphInput& in, SceneCache<Scalar>& cache) const;
  /// One target against a prepared scene; equal to forward() on the full input.
  std::span<const Scalar> forward_target(
      const SceneCache<Scalar>& cache, const TargetInput& target, Workspace<Scalar>& ws) const;

  /// Several targets of one scene in one pass, for any configuration (with TargetFlow::both_ways
  /// the scene nodes depend on the target, so prepare_scene() does not apply): row t of the
  /// returned T x N row-major block holds p_i of targets[t] (Eq. 2), equal to forward() on the
  /// full input of that target up to float rounding (the same products, summed in other
  /// groupings). The work that does not depend on the target runs once (the edge-table and
  /// numeric edge projections, the [x, attributes] shares of the first layer's projection and of
  /// the head's node half); the rest runs for all targets together through the same products
  /// (docs/method.md §3). The target fields of `scene` are ignored. The span points into `ws`;
  /// last_logits() does not apply. Memory grows with T x (N + 1) nodes: batch large target
  /// lists in groups.
  std::span<const Scalar> forward_many(
      const GraphInput& scene, std::span<const TargetInput> targets, Workspace<Scalar>& ws) const;

  /// The packed weights of the float kernels (null for double), made on first use.
  const detail::PackedWeights* packed_weights() const;

 private:
  ModelConfig cfg_;
  std::vector<TensorInfo> layout_;
  std::vector<Scalar> params_;
  Calibration calib_;
  detail::WeightPackSlot pack_;
};

using Model = BasicModel<float>;

extern template class BasicModel<float>;
extern template class BasicModel<double>;
extern template class Workspace<float>;
extern template class Workspace<double>;
extern template class SceneCache<float>;
extern template class SceneCache<double>;

}  // namespace csg::model
