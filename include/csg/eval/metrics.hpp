#pragma once
/// @file eval/metrics.hpp
/// Link-prediction metrics of one graph (method.md §7) and their mean over graphs.
///
/// One graph = one target t against the stationary items i of a scene: a likelihood p_i per
/// item and the ground truth GT[t, i] of Eq. (1). An item is predicted linked when
/// p_i >= threshold (0.5, the paper's H). Definitions (docs/eval.md):
///  - recall = TP / P: the paper's link-prediction accuracy (Eq. 5-1 read literally);
///  - precision = TP / PP, and 0 when nothing is predicted (PP = 0) while P > 0;
///  - F1 = 2 TP / (P + PP);
///  - AUROC = Pr(p_pos > p_neg) + ½ Pr(p_pos = p_neg) over all (positive, negative) pairs,
///    undefined when the graph has no negative;
///  - top-k hit = is a true link among the k highest likelihoods; ties at the k-th place are
///    broken uniformly at random and the expected hit is reported (so a constant scorer gets
///    the chance rate, not a rate that depends on node order).
/// A graph without positives (P = 0) has none of these metrics; it is counted, not averaged.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include <nlohmann/json.hpp>

namespace csg::eval {

/// The paper's H: an item is predicted linked when its likelihood reaches this value.
inline constexpr double kLinkThreshold = 0.5;

/// Calibration of likelihoods pooled over items: the Brier score (mean squared error of p against
/// the 0/1 truth) and the expected calibration error over 10 equal-width bins of p,
/// ECE = Σ_b (n_b / n) · |mean p in b − share of true links in b|. Likelihoods are clamped to [0, 1].
struct CalibrationStats {
  static constexpr int kBins = 10;
  std::array<double, kBins> count{}, p_sum{}, y_sum{};
  double squared_error = 0.0;
  std::size_t items = 0;
  void add(double p, bool linked) noexcept;
  void merge(const CalibrationStats& other) noexcept;
  /// NaN without items.
  double brier() const noexcept;
  double ece() const noexcept;
};

/// Metrics of one graph. A metric is empty where it is undefined (see the file comment).
struct LinkMetrics {
  std::size_t nodes = 0;
  std::size_t positives = 0;       ///< P: items linked in the ground truth
  std::size_t predicted = 0;       ///< PP: items with p_i >= threshold
  std::size_t true_positives = 0;  ///< TP
  std::optional<double> recall, precision, f1, auroc, top1, top3;
  /// Average precision of the linked items in the ranking by score, ties broken uniformly at
  /// random and the expectation taken (eval/ranking.hpp); empty without a positive.
  std::optional<double> ap;
  CalibrationStats calibration;  ///< of every item, also in graphs without positives
};

/// AUROC by the Mann-Whitney statistic with ties counted ½; empty without a positive or a negative.
/// `truth[i] != 0` means linked. O(N log N).
std::optional<double> auroc(std::span<const double> scores, std::span<const std::uint8_t> truth);

/// Expected top-k hit under uniformly random tie-breaking: 1 if a positive scores strictly above
/// the k-th highest score, otherwise the chance that a random choice of the remaining places among
/// the items tied at that score includes a positive. With k >= N: 1 iff there is a positive.
/// Empty without a positive; 0 for k = 0.
std::optional<double> top_k_hit(std::span<const double> scores, std::span<const std::uint8_t> truth, std::size_t k);

/// All metrics of one graph. Throws Error(invalid) if the spans differ in length or a score is
/// not finite.
LinkMetrics link_metrics(
    std::span<const double> scores, std::span<const std::uint8_t> truth, double threshold = kLinkThreshold);

/// A mean over the graphs where a metric is defined.
struct MetricMean {
  double sum = 0.0;
  std::size_t count = 0;  ///< graphs that contributed
  void add(const std::optional<double>& v) noexcept {
    if (v) {
      sum += *v;
      ++count;
    }
  }
  /// The mean, or NaN when no graph contributed.
  double mean() const noexcept;
};

/// Means over graphs (the paper averages per graph), with counts. Adding graphs in the same
/// order gives bit-identical sums.
struct LinkSummary {
  std::size_t graphs = 0;                                                   ///< graphs seen
  std::size_t graphs_without_positives = 0;                                 ///< excluded from every mean
  std::size_t graphs_without_predictions = 0;                               ///< P > 0 but PP = 0 (precision 0)
  std::size_t positives = 0, predicted = 0, true_positives = 0, nodes = 0;  ///< totals (micro)
  MetricMean recall, precision, f1, auroc, top1, top3, ap;
  CalibrationStats calibration;  ///< pooled over every item of every graph

  void add(const LinkMetrics& m) noexcept;
  void merge(const LinkSummary& other) noexcept;
  /// {"graphs":…, "recall": mean or null, …, "brier", "ece", "counts": {…}}.
  nlohmann::ordered_json to_json() const;
};

}  // namespace csg::eval
