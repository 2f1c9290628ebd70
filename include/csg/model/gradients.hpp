#pragma once
/// @file model/gradients.hpp
/// Hand-written backward pass of CSG-TL and its loss (paper Eq. 4, plus an optional listwise
/// term), and the Adam optimiser: the building blocks of training. Three layers, one job each:
/// these gradients; the loop over epochs (model/trainer.hpp); and the end-to-end run from scenes to
/// a weights file (train/training_run.hpp, with the training-set assembly in train/dataset.hpp).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "csg/model/model.hpp"

namespace csg::model {

/// Dropout of one training step (PyG semantics: "attention dropout only in training").
/// `attention_dropout` zeroes softmax coefficients of every GATConv layer and of the
/// TransformerConv (PyG's `dropout=`); `feature_dropout` zeroes entries of every GATConv output
/// and of the TransformerConv output v* before the link head; `input_dropout` zeroes entries of
/// the input rows (target row included); `context_dropout` see below. Kept values are scaled by 1/(1-p). The masks are
/// a pure function of (`seed`, layer, position), so a run does not depend on threading; the trainer derives `seed` from
/// its own seed, the epoch and the graph. Rates must be in [0, 1); all 0 = no noise.
struct TrainingNoise {
  std::uint64_t seed = 0;
  float attention_dropout = 0.0f;
  float feature_dropout = 0.0f;
  float input_dropout = 0.0f;
  /// Per graph: with this probability the whole TransformerConv output v* is zeroed (else scaled
  /// by 1/(1-p)), so that the link head also learns to rank from each pair's own features
  /// (stochastic depth on the message-passing branch).
  float context_dropout = 0.0f;
};

/// The training loss of one graph (docs/method.md §4):
///   L = bce_weight · (1/N) Σ_i [w·y_i·softplus(−z_i) + (1−y_i)·softplus(z_i)]        (Eq. 4, w = pos_weight)
///     + listwise_weight · (−Σ_i y_i log softmax(z)_i / Σ_i y_i)
/// The listwise term (a softmax over the items of the graph) rewards ranking a true link first;
/// it is 0 for a graph without a true link.
struct LossOptions {
  double pos_weight = 1.0;
  double bce_weight = 1.0;
  double listwise_weight = 0.0;
};

/// Runs the forward pass on `in` (any configuration), then the backward pass, and ADDS the
/// gradient of the loss with respect to every parameter to `grad` (same layout as parameters();
/// size num_parameters(), Error(invalid) otherwise). `labels` has in.num_scored() entries in [0, 1]
/// (the loss reads the scored nodes; known movable nodes after them are context). Returns the
/// loss. A graph with N = 0 contributes 0. With `noise`, the forward pass uses the dropout masks
/// it draws and the gradient is exact for those masks. The model's calibration is not part of the
/// loss (it is fitted after training).
float loss_and_gradient(const BasicModel<float>& model, const GraphInput& in, std::span<const float> labels,
    const LossOptions& loss, Workspace<float>& ws, std::span<float> grad, const TrainingNoise& noise = {});
/// The same in double precision (gradient checks).
double loss_and_gradient(const BasicModel<double>& model, const GraphInput& in, std::span<const float> labels,
    const LossOptions& loss, Workspace<double>& ws, std::span<double> grad, const TrainingNoise& noise = {});

/// Adam (Kingma & Ba) with bias correction, as torch.optim.Adam; with weight_decay > 0 the
/// decoupled decay of torch.optim.AdamW (p ← p − lr·wd·p before the Adam step).
class Adam {
 public:
  explicit Adam(std::size_t num_parameters, double lr = 1e-3, double beta1 = 0.9, double beta2 = 0.999,
      double eps = 1e-8, double weight_decay = 0.0);
  /// One update of `params` from `grad` (both of the size given at construction).
  void step(std::span<float> params, std::span<const float> grad) noexcept;
  long steps() const noexcept { return t_; }
  double lr = 1e-3;  ///< may change between steps (learning-rate schedules)
  double weight_decay = 0.0;

 private:
  double b1_, b2_, eps_;
  std::vector<double> m_, v_;
  long t_ = 0;
};

}  // namespace csg::model
