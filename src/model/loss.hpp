#pragma once
// Internal to the model component: the per-graph loss of LossOptions from the logits, shared by
// the backward pass and the evaluation of the trainer.

#include <span>

#include "csg/model/gradients.hpp"

namespace csg::model::detail {

/// The loss of one graph from its logits z (N) and labels y (N); with `dlogits` (N, or empty)
/// also writes dL/dz. N = 0 gives 0.
template <typename S>
S graph_loss(
    std::span<const S> logits, std::span<const float> labels, const LossOptions& lo, std::span<S> dlogits) noexcept;

/// loss_and_gradient for an input that BasicModel::validate has already accepted: the trainer
/// checks each example once before the first epoch instead of at every one of its steps.
float loss_and_gradient_validated(const BasicModel<float>& model, const GraphInput& in, std::span<const float> labels,
    const LossOptions& lo, Workspace<float>& ws, std::span<float> grad, const TrainingNoise& noise);

}  // namespace csg::model::detail
