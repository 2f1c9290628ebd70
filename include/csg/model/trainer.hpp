#pragma once
/// @file model/trainer.hpp
/// The CSG-TL training loop (paper Eq. 4, docs/method.md §4): seeded shuffling, batches of
/// graphs, Adam(W) with a learning-rate schedule, dropout, an exponential moving average of the
/// weights, train and validation metrics every epoch (the ranking metrics of docs/eval.md),
/// selection of the best epoch by a configurable criterion, early stopping, and a fit of the
/// output calibration on the validation graphs. Results are identical for any thread count.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "csg/eval/metrics.hpp"
#include "csg/model/gradients.hpp"
#include "csg/model/graph_input.hpp"
#include "csg/model/model.hpp"

namespace csg::model {

/// One training graph: one scene's items plus one target (docs/method.md §4), and the ground
/// truth GT[t, i] (Eq. 1) of every scene node.
struct TrainingExample {
  GraphInput input;
  std::vector<float> labels;  ///< input.num_scored() entries in [0, 1]: the stationary items, not known movables
  std::string name;           ///< e.g. "FloorPlan1/Mug_3"; used in error messages
  std::string category;       ///< the target's knowledge-base key (FeatureBuilder::category_key), for reports
  float weight = 1.0f;        ///< weight of the graph in the batch loss (e.g. < 1 for noisy placements)
  /// The target part of `input` with the target's category blurred (FeatureBuilder::blur): what
  /// TrainOptions::category_dropout substitutes; empty = never.
  std::optional<TargetInput> blurred;
};

/// The figures of one set of graphs after an epoch: the link metrics of eval/metrics.hpp
/// (means over graphs) and the mean per-graph training loss (without dropout).
struct SetFigures {
  eval::LinkSummary links;
  double loss = 0;
  /// The value of a selection criterion (higher is better; the loss enters negated).
  double criterion(std::string_view by) const;
};

/// What picks the best epoch: "top1", "top3", "auroc", "f1", "recall", "loss", or "rank" (the
/// mean of top-1, top-3 and AUROC).
bool valid_criterion(std::string_view by) noexcept;

/// The learning rate over training: constant, or cosine decay to 0 after a linear warm-up.
enum class Schedule : std::uint8_t { constant, cosine };
bool parse_schedule(std::string_view s, Schedule& out) noexcept;

/// One epoch of the history.
struct EpochRecord {
  int epoch = 0;
  double lr = 0;                 ///< learning rate at the epoch's last step
  double train_loss = 0;         ///< mean weighted per-graph loss of the epoch's steps (with dropout)
  double grad_norm = 0;          ///< mean L2 norm of the batch gradients
  SetFigures train;              ///< on (a fixed subset of) the training graphs, without dropout
  SetFigures val;                ///< on the validation graphs (empty set: zeros)
  bool improved = false;         ///< this epoch is the new best
  double seconds = 0;            ///< wall time of the epoch (training + evaluation)
  double graphs_per_second = 0;  ///< training graphs (forward + backward) per second of the epoch's steps
  /// One JSON Lines record (csg-train --log).
  nlohmann::ordered_json to_json() const;
};

/// What the progress callback gets after every epoch.
struct TrainProgress {
  const EpochRecord* record = nullptr;
  int max_epochs = 0;
  int best_epoch = 0;
  double elapsed_s = 0;    ///< since train() started
  double remaining_s = 0;  ///< estimate for the remaining epochs (early stopping may end sooner)
};
using ProgressCallback = std::function<void(const TrainProgress&)>;

/// Writes one line per epoch to stderr:
/// `epoch  3/60 lr 1.2e-03 | train loss 0.4123 top1 0.51 top3 0.70 | val loss … top1 … top3 … AUROC … F1 … *  12.3 s,
/// ~4m05s left`.
void print_progress(const TrainProgress& p);

/// Options of train(). Defaults are the ones the shipped weights are meant to use.
struct TrainOptions {
  int epochs = 60;      ///< maximum number of epochs
  int batch_size = 32;  ///< graphs per Adam step (docs/method.md §4)
  double lr = 1e-3;     ///< peak learning rate
  Schedule schedule = Schedule::cosine;
  double warmup_epochs = 1.0;  ///< linear warm-up (cosine schedule only)
  double weight_decay = 0.0;   ///< AdamW's decoupled weight decay
  /// Positive-class weight of the BCE (Eq. 4). 0 = auto: sqrt(negatives / positives) of the
  /// training labels, clamped to [1, `max_auto_pos_weight`].
  float pos_weight = 0.0f;
  float max_auto_pos_weight = 10.0f;
  double bce_weight = 1.0;         ///< see LossOptions
  double listwise_weight = 0.0;    ///< see LossOptions
  float attention_dropout = 0.0f;  ///< see TrainingNoise
  float feature_dropout = 0.0f;    ///< see TrainingNoise
  float input_dropout = 0.0f;      ///< see TrainingNoise
  float context_dropout = 0.0f;    ///< see TrainingNoise
  /// Per graph and epoch: with this probability the target's x_cat is replaced by the blurred
  /// form's (TrainingExample::blurred: zero), so that the model cannot lean on the category's
  /// identity alone (docs/method.md §4.4).
  float category_dropout = 0.0f;
  /// Per graph and epoch, independently of category_dropout: with this probability the target's
  /// prior columns are the blurred form's (those of a category the tables never saw, backing off
  /// to a broader one): what a category held out from training, or a name no data set has, sees.
  float prior_dropout = 0.0f;
  double ema = 0.0;             ///< decay of the weights' moving average (0 = off); evaluation uses the average
  std::uint64_t seed = 1;       ///< shuffling and dropout seed (not the initialisation)
  int patience = 0;             ///< stop after this many epochs without improvement; 0 = never
  std::string select = "rank";  ///< criterion that picks the best epoch (ties: the earlier one); see valid_criterion
  std::size_t train_eval_graphs = 2000;  ///< training graphs evaluated per epoch (a fixed seeded subset; 0 = all)
  bool calibrate = true;                 ///< fit the Calibration on the validation graphs at the end
  int threads = 1;                       ///< threads computing the graphs of a batch (0 = all cores, max 256)
  ProgressCallback progress;             ///< called after each epoch; empty = silent
};

struct TrainResult {
  std::vector<EpochRecord> history;
  int best_epoch = 0;       ///< 1-based; the model holds its parameters
  SetFigures best;          ///< validation figures of the best epoch (before calibration)
  float pos_weight = 1.0f;  ///< the weight actually used
  Calibration calibration;  ///< fitted (identity if not calibrated)
  bool stopped_early = false;
  double seconds = 0;
};

/// Trains `model` in place (its current parameters are the start; call init_random first).
/// Each epoch: a seeded shuffle of `train`, batches of `batch_size` graphs whose gradient is the
/// weighted mean of the per-graph losses (LossOptions), one Adam step per batch; then the figures
/// on the training subset and on `val`. The parameters of the best epoch (by `select` on `val`;
/// with an empty `val`, by the training loss) are restored at the end, and with `calibrate` the
/// model's Calibration is fitted on `val` by maximum likelihood (Platt scaling). Per-graph
/// gradients are summed in a fixed order, so the result is bit-identical for any `threads`.
/// Throws Error(invalid) for bad options or examples (file "TrainOptions" / "TrainingExample",
/// field e.g. "train[4].labels" or "train[4].blurred.features"), before any training: every
/// example is checked once (BasicModel::validate), not again at each step.
TrainResult train(Model& model, const std::vector<TrainingExample>& train, const std::vector<TrainingExample>& val,
    const TrainOptions& options);

/// The figures of `model` on `examples` (no dropout), with `threads` threads (0 = all cores);
/// the loss uses `loss`.
SetFigures evaluate_set(
    const Model& model, const std::vector<TrainingExample>& examples, const LossOptions& loss, int threads = 1);

/// The calibration that maximises the likelihood of the labels of `examples` under
/// p = σ(scale·z + bias + log_items·ln N), z the model's logits and N the graph's item count
/// (Newton's method on the three parameters; log_items stays 0 when every graph has one size).
Calibration fit_calibration(const Model& model, const std::vector<TrainingExample>& examples, int threads = 1);

/// The auto positive-class weight of TrainOptions::pos_weight for these examples.
float auto_pos_weight(const std::vector<TrainingExample>& examples, float max_weight = 10.0f);

}  // namespace csg::model
