#pragma once
/// @file eval/ranking.hpp
/// Ranking metrics of one list of scored items against the set of relevant ones, and their exact
/// values for a uniformly random ranking: what the placement evaluation (eval/placements.hpp) and
/// Housekeep's ORR protocol (eval/orr.hpp) report (docs/eval.md).
///
/// The items are ranked by score, highest first. Ties are broken uniformly at random and the
/// **expected** value is reported, as for csg-eval links' top-k (eval/metrics.hpp: top_k_hit), so
/// that a constant scorer gets exactly the random baseline and no result depends on item order.
///  - top-k = 1 if a relevant item is among the k first (top_k_hit);
///  - AP (average precision) = (1/R) Σ over the ranks k of the relevant items of precision@k,
///    R = the number of relevant items (non-interpolated; without ties it equals scikit-learn's
///    average_precision_score, which Housekeep's evaluate_scores.py uses; on tied scores
///    scikit-learn counts a tied block as one threshold instead).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace csg::eval {

/// Expected average precision of the ranking by `scores` (highest first) under uniformly random
/// tie-breaking; `truth[i] != 0` marks a relevant item. For a block of t tied items at ranks
/// a+1..a+t holding r of the relevant items with c relevant items ranked above it, each rank k
/// of the block adds (r / t) · (c + 1 + (k − a − 1)(r − 1)/(t − 1)) / k to the sum (linearity of
/// expectation: P(rank k is relevant) times the expected relevant items in the top k given
/// that). Empty without a relevant item. Error(invalid) if the spans differ in length or a score
/// is not finite. O(N log N).
std::optional<double> average_precision(std::span<const double> scores, std::span<const std::uint8_t> truth);

/// The expected average precision of a uniformly random ranking of `n` items of which `r` are
/// relevant: (1/n) · (H_n + (r − 1)/(n − 1) · (n − H_n)), H_n the n-th harmonic number (1 for
/// n = 1). Empty for r = 0; Error(invalid) for r > n.
std::optional<double> random_average_precision(std::size_t n, std::size_t r);

/// The expected top-k hit of a uniformly random ranking of `n` items of which `r` are relevant:
/// 1 − C(n − r, k) / C(n, k) (1 when k ≥ n). Empty for r = 0; 0 for k = 0; Error(invalid) for r > n.
std::optional<double> random_top_k(std::size_t n, std::size_t r, std::size_t k);

/// The ranking metrics of one list, and the random ranking's for the same n and R.
struct RankingMetrics {
  std::size_t items = 0;                                      ///< n
  std::size_t relevant = 0;                                   ///< R
  std::optional<double> top1, top3, ap;                       ///< empty when R = 0
  std::optional<double> random_top1, random_top3, random_ap;  ///< the uniformly random ranking's expectations
};

/// All of the above for one list. Errors as average_precision().
RankingMetrics ranking_metrics(std::span<const double> scores, std::span<const std::uint8_t> truth);

}  // namespace csg::eval
