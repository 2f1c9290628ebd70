#pragma once
/// @file model/model.hpp
/// The CSG-TL model (paper Sec. IV-A, Eq. 2-3; method.md §3): two GATConv layers, one
/// TransformerConv with edge features, v̂ = [v*, v], and an MLP link head with a sigmoid,
/// all with PyTorch Geometric semantics so that numbers can be cross-checked against PyTorch.
///
/// Inference is `const` and thread-safe (one Workspace per thread); after the first call with
/// a given size the hot path allocates nothing.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "csg/model/graph_input.hpp"

namespace csg::model {

/// How messages flow on the target–node links (issue 4).
enum class TargetFlow : std::uint8_t {
  into_target,  ///< node_i -> target only: scene node states do not depend on the target
  both_ways,    ///< node_i -> target and target -> node_i
};

const char* to_string(TargetFlow f) noexcept;

/// Architecture. Every field is recorded in the weights file.
struct ModelConfig {
  int node_features = 0;          ///< F, width of node_features / target_features rows
  int edge_text_features = 0;     ///< D_text, width of edge_table rows
  int edge_numeric_features = 0;  ///< G, width of edge_numeric rows (may be 0)
  int gat_heads = 4;              ///< heads of both GATConv layers (concatenated)
  int gat_channels = 32;          ///< channels per head of both GATConv layers
  int tc_heads = 4;               ///< heads of the TransformerConv (concatenated)
  int tc_channels = 32;           ///< channels per head of the TransformerConv
  int mlp_hidden = 64;            ///< hidden width of the link head
  bool beta = false;              ///< TransformerConv gate (PyG beta=True)
  TargetFlow flow = TargetFlow::into_target;

  int gat_width() const noexcept { return gat_heads * gat_channels; }
  int tc_width() const noexcept { return tc_heads * tc_channels; }
  int edge_features() const noexcept { return edge_text_features + edge_numeric_features; }
  /// Width D of v̂ = [v*, v].
  int fused_width() const noexcept { return tc_width() + node_features; }
  /// Throws Error(invalid) naming the field if a width is out of range (1..65536).
  void validate(const std::string& file) const;
  bool operator==(const ModelConfig&) const = default;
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

/// The tensors of a model with configuration `cfg`, in file order.
std::vector<TensorInfo> tensor_layout(const ModelConfig& cfg);

namespace detail {
template <typename Scalar> struct WorkspaceImpl;
template <typename Scalar> struct SceneCacheImpl;
}  // namespace detail

/// Scratch memory of one thread's forward passes; reuse it so that the hot path allocates
/// nothing after warm-up. Not shareable between threads running at the same time.
template <typename Scalar>
class Workspace {
 public:
  Workspace();
  ~Workspace();
  Workspace(Workspace&&) noexcept;
  Workspace& operator=(Workspace&&) noexcept;
  detail::WorkspaceImpl<Scalar>& impl() noexcept { return *impl_; }
 private:
  std::unique_ptr<detail::WorkspaceImpl<Scalar>> impl_;
};

/// Per-scene states for TargetFlow::into_target: every scene node's layer states, the edge-table
/// projection and the link head's node half, so that one more target costs only its own rows.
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

/// The CSG-TL model with parameters of type Scalar (float for inference, double for gradient
/// checks).
template <typename Scalar>
class BasicModel {
 public:
  /// A model with all parameters zero.
  explicit BasicModel(ModelConfig cfg);

  const ModelConfig& config() const noexcept { return cfg_; }
  const std::vector<TensorInfo>& tensors() const noexcept { return layout_; }
  /// All parameters, flat, in tensors() order.
  std::span<Scalar> parameters() noexcept { return params_; }
  std::span<const Scalar> parameters() const noexcept { return params_; }
  /// The tensor called `name`, or nullptr.
  const TensorInfo* find_tensor(const std::string& name) const noexcept;
  std::size_t num_parameters() const noexcept { return params_.size(); }

  /// Seeded initialisation like PyG: Glorot-uniform weights and attention vectors, biases
  /// uniform in ±1/sqrt(fan_in) (non-zero so that tests exercise them). Same seed, same model
  /// on every platform.
  void init_random(std::uint64_t seed);

  /// The same model with parameters converted to another scalar type.
  template <typename Other>
  BasicModel<Other> cast() const {
    BasicModel<Other> m(cfg_);
    auto dst = m.parameters();
    for (std::size_t i = 0; i < params_.size(); ++i) dst[i] = static_cast<Other>(params_[i]);
    return m;
  }

  /// Throws Error(invalid) (file "GraphInput", field e.g. "edge_dst[4]") if `in` does not fit
  /// this model: widths, index ranges, self-loops, non-finite values.
  void validate(const GraphInput& in) const;

  /// Likelihood p_i that the target is linked to scene node i (Eq. 2), for i < N. The span
  /// points into `ws` and stays valid until its next use. Validates `in` first.
  std::span<const Scalar> forward(const GraphInput& in, Workspace<Scalar>& ws) const;
  /// The logits of the last forward() / forward_target() with `ws` (before the sigmoid).
  std::span<const Scalar> last_logits(const Workspace<Scalar>& ws) const noexcept;

  /// TargetFlow::into_target only (Error(unsupported) otherwise): computes the scene's node
  /// states once. The target fields of `in` are ignored.
  void prepare_scene(const GraphInput& in, SceneCache<Scalar>& cache) const;
  /// One target against a prepared scene; equal to forward() on the full input.
  /// `target_edge_feature` has N entries (rows of the scene's edge_table).
  std::span<const Scalar> forward_target(const SceneCache<Scalar>& cache,
                                         const Eigen::RowVectorXf& target_features,
                                         std::span<const std::int32_t> target_edge_feature,
                                         Workspace<Scalar>& ws) const;

 private:
  ModelConfig cfg_;
  std::vector<TensorInfo> layout_;
  std::vector<Scalar> params_;
};

using Model = BasicModel<float>;

extern template class BasicModel<float>;
extern template class BasicModel<double>;
extern template class Workspace<float>;
extern template class Workspace<double>;
extern template class SceneCache<float>;
extern template class SceneCache<double>;

}  // namespace csg::model
