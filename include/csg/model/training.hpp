#pragma once
/// @file model/training.hpp
/// Hand-written backward pass of CSG-TL and its loss (paper Eq. 4), and the Adam optimiser.
/// Training loops live elsewhere; these are their building blocks.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "csg/model/model.hpp"

namespace csg::model {

/// Dropout of one training step (PyG semantics, method.md §3: "attention dropout only in
/// training"). `attention_dropout` zeroes softmax coefficients of both GATConv layers and the
/// TransformerConv (PyG's `dropout=`); `feature_dropout` zeroes entries of the input node
/// features (target row included), of both GATConv outputs and of the TransformerConv output v*
/// before the link head. Kept values are scaled by 1/(1-p). The masks are a pure function of
/// (`seed`, layer, position), so a run does not depend on threading; the trainer derives `seed`
/// from its own seed, the epoch and the graph. Rates must be in [0, 1); both 0 = no noise.
struct TrainingNoise {
  std::uint64_t seed = 0;
  float attention_dropout = 0.0f;
  float feature_dropout = 0.0f;
};

/// Binary cross-entropy of the link likelihoods (paper Eq. 4) averaged over the N scene nodes,
/// `-(1/N) Σ_i [w·y_i·log p_i + (1-y_i)·log(1-p_i)]` with w = `pos_weight` (1 = plain BCE),
/// computed from the logits in a numerically stable way.
///
/// Runs the forward pass on `in` (any TargetFlow), then the backward pass, and ADDS the
/// gradient with respect to every parameter to `grad` (same layout as parameters(); size
/// num_parameters(), Error(invalid) otherwise). `labels` has N entries in [0, 1]. Returns the
/// loss. A graph with N = 0 contributes 0. With `noise`, the forward pass uses the dropout masks
/// it draws and the gradient is exact for those masks; the default is the plain model.
float loss_and_gradient(const BasicModel<float>& model, const GraphInput& in, std::span<const float> labels,
                        float pos_weight, Workspace<float>& ws, std::span<float> grad,
                        const TrainingNoise& noise = {});
/// The same in double precision (gradient checks).
double loss_and_gradient(const BasicModel<double>& model, const GraphInput& in, std::span<const float> labels,
                         double pos_weight, Workspace<double>& ws, std::span<double> grad,
                         const TrainingNoise& noise = {});

/// Adam (Kingma & Ba) with bias correction, as torch.optim.Adam without weight decay.
class Adam {
 public:
  explicit Adam(std::size_t num_parameters, double lr = 1e-3, double beta1 = 0.9, double beta2 = 0.999,
                double eps = 1e-8);
  /// One update of `params` from `grad` (both of the size given at construction).
  void step(std::span<float> params, std::span<const float> grad) noexcept;
  long steps() const noexcept { return t_; }
  double lr = 1e-3;

 private:
  double b1_, b2_, eps_;
  std::vector<double> m_, v_;
  long t_ = 0;
};

}  // namespace csg::model
