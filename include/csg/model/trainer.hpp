#pragma once
/// @file model/trainer.hpp
/// The CSG-TL training loop (paper Eq. 4, method.md §4): seeded shuffling, batches of graphs,
/// Adam, dropout, validation each epoch with the link metrics of method.md §7 at threshold 0.5,
/// early stopping and a progress display. Results are identical for any thread count.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "csg/model/graph_input.hpp"
#include "csg/model/model.hpp"

namespace csg::model {

/// One training graph: one scene's items plus one target (method.md §4), and the ground truth
/// GT[t, i] (Eq. 1) of every scene node.
struct TrainingExample {
  GraphInput input;
  std::vector<float> labels;  ///< N entries in [0, 1]
  std::string name;           ///< e.g. "FloorPlan1/Mug_3"; used in error messages
};

/// Link-prediction figures over a set of graphs at threshold 0.5, each a mean over graphs.
/// Per graph: recall = TP / #true links (the paper's metric, Eq. 5-1), precision = TP /
/// #predicted links (0 when nothing is predicted), F1 = 2PR / (P + R) (0 when P + R = 0).
/// Graphs without any true link have no recall; they count only in `loss` and `graphs`.
struct LinkMetrics {
  double loss = 0;          ///< mean per-graph BCE (with the training pos_weight)
  double recall = 0;
  double precision = 0;
  double f1 = 0;
  std::size_t graphs = 0;   ///< all graphs
  std::size_t scored = 0;   ///< graphs with at least one true link (the means above are over these)
};

/// Which validation figure picks the best epoch.
enum class SelectBy : std::uint8_t { f1, recall, loss };

/// What the progress callback gets after every epoch.
struct TrainProgress {
  int epoch = 0;              ///< 1-based
  int max_epochs = 0;
  double train_loss = 0;      ///< mean per-graph loss of the epoch (with dropout)
  LinkMetrics val;            ///< on the validation set (empty set: all 0)
  bool improved = false;      ///< this epoch is the new best
  int best_epoch = 0;
  double elapsed_s = 0;       ///< since train() started
  double remaining_s = 0;     ///< estimate for the remaining epochs (early stopping may end sooner)
};

using ProgressCallback = std::function<void(const TrainProgress&)>;

/// Writes one line per epoch to stderr:
/// `epoch  3/60  train 0.4123 | val loss 0.3801 recall 0.812 prec 0.551 F1 0.641 *  12.3 s, ~4m05s left`.
void print_progress(const TrainProgress& p);

/// Options of train(). Defaults are the ones the shipped weights are meant to use.
struct TrainOptions {
  int epochs = 60;                ///< maximum number of epochs
  int batch_size = 32;            ///< graphs per Adam step (method.md §4)
  double lr = 1e-3;               ///< Adam learning rate
  /// Positive-class weight of the BCE (Eq. 4). 0 = auto: sqrt(negatives / positives) of the
  /// training labels, clamped to [1, `max_auto_pos_weight`]. Why the square root: with weight w
  /// the 0.5 threshold corresponds to a calibrated probability of 1/(1+w), and the F1-optimal
  /// threshold is about half the attainable F1 (0.25-0.4), i.e. w of about 1.5-3; the full
  /// ratio (5-30 here) would push precision below 0.5.
  float pos_weight = 0.0f;
  float max_auto_pos_weight = 10.0f;
  float attention_dropout = 0.1f;  ///< see TrainingNoise
  float feature_dropout = 0.1f;    ///< see TrainingNoise
  std::uint64_t seed = 1;          ///< shuffling and dropout masks (not the initialisation)
  int patience = 8;                ///< stop after this many epochs without improvement; 0 = never
  SelectBy select = SelectBy::f1;  ///< figure that picks the best epoch (ties: the earlier one)
  int threads = 1;                 ///< threads computing the graphs of a batch (0 = all cores, max 256)
  ProgressCallback progress;       ///< called after each epoch; empty = silent
};

/// One epoch of the history.
struct EpochRecord {
  int epoch = 0;
  double train_loss = 0;
  LinkMetrics val;
  double seconds = 0;  ///< wall time of the epoch (training + validation)
};

struct TrainResult {
  std::vector<EpochRecord> history;
  int best_epoch = 0;        ///< 1-based; the model holds its parameters
  LinkMetrics best;          ///< validation figures of the best epoch
  float pos_weight = 1.0f;   ///< the weight actually used
  bool stopped_early = false;
  double seconds = 0;
};

/// Trains `model` in place (its current parameters are the start; call init_random first).
/// Each epoch: a seeded shuffle of `train`, batches of `batch_size` graphs whose gradient is the
/// mean of the per-graph mean BCE (Eq. 4), one Adam step per batch; then validation on `val`.
/// The parameters of the best epoch (by `select`; with an empty `val`, by training loss) are
/// restored at the end. Per-graph gradients are summed in a fixed order, so the result is
/// bit-identical for any `threads`.
/// Throws Error(invalid) for bad options or examples (file "TrainOptions" / "TrainingExample",
/// field e.g. "train[4].labels"), before any training.
TrainResult train(Model& model, const std::vector<TrainingExample>& train, const std::vector<TrainingExample>& val,
                  const TrainOptions& options);

/// The validation figures of `model` on `examples` (no dropout), computed with `threads`
/// threads (0 = all cores); the loss uses `pos_weight`.
LinkMetrics evaluate_links(const Model& model, const std::vector<TrainingExample>& examples, float pos_weight,
                           int threads = 1);

/// The auto positive-class weight of TrainOptions::pos_weight for these examples.
float auto_pos_weight(const std::vector<TrainingExample>& examples, float max_weight = 10.0f);

}  // namespace csg::model
