#pragma once
/// @file eval/placements.hpp
/// The placement evaluation (csg-eval placements, docs/eval.md): for every movable object with a
/// non-empty set of acceptable items (Object::acceptable — Housekeep's end_matrix), each method
/// ranks the scene's stationary items by its likelihood for the object as target, through the same
/// scorer path as the link evaluation (eval/links.hpp), and the ranking is scored against the
/// acceptable items: top-1, top-3 and average precision (eval/ranking.hpp), with the exact
/// expectations of a uniformly random ranking as the baseline. One case = one (scene, object).

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "csg/edge_rule.hpp"
#include "csg/eval/links.hpp"
#include "csg/eval/metrics.hpp"
#include "csg/eval/ranking.hpp"
#include "csg/limits.hpp"
#include "csg/pipeline/scorer.hpp"
#include "csg/scene.hpp"

namespace csg::eval {

/// The name of the baseline row: the expectations of a uniformly random ranking.
inline constexpr const char* kRandomMethod = "random";

/// Means of ranking metrics over cases (objects, or ORR's (object, room type) pairs), with counts.
/// Adding cases in the same order gives bit-identical sums.
struct RankingSummary {
  std::size_t cases = 0;                           ///< cases with at least one relevant item (the means' count)
  std::size_t items = 0;                           ///< items ranked, summed over those cases
  std::size_t relevant = 0;                        ///< relevant items, summed over those cases
  std::size_t skipped = 0;                         ///< cases without a relevant item (in no mean)
  MetricMean top1, top3, ap;                       ///< the method's
  MetricMean random_top1, random_top3, random_ap;  ///< a uniformly random ranking's, same cases

  void add(const RankingMetrics& m) noexcept;
  void merge(const RankingSummary& other) noexcept;
  /// The same cases with the random ranking's means as the method's (the kRandomMethod row).
  RankingSummary as_random() const;
  /// {"cases", "top1", "top3", "ap" (means, null without cases), "items_per_case",
  /// "relevant_per_case", "skipped"}.
  nlohmann::ordered_json to_json() const;
};

/// Options of evaluate_placements().
struct PlacementEvalOptions {
  EdgeRuleOptions edges;  ///< Eq. (1) for the graphs the scorers see
  unsigned threads = 1;   ///< worker threads over scenes (0 = all cores)
  Limits limits;
  QueryFn query;  ///< how an object becomes the query; empty: plain_query
  /// Evaluate only objects of these categories (compared as text::normalize_name); empty: all.
  std::vector<std::string> categories;
};

/// The metrics of one method (or of kRandomMethod) on one group of one dataset.
struct PlacementGroupResult {
  std::string method;
  std::string dataset;
  std::string group;  ///< link_group() of the scenes: a room type, "house", "scene", or "all"
  RankingSummary summary;
};

/// What evaluate_placements() returns.
struct PlacementEvaluation {
  std::vector<std::string> methods;  ///< the scorers' names (the random row is not listed)
  /// Per dataset (input order), group (sorted, "all" last when there are several), the methods in
  /// order, then kRandomMethod.
  std::vector<PlacementGroupResult> results;
  EdgeRuleOptions edges;
  std::vector<std::string> categories;  ///< the filter used (empty: every category)

  /// The result or nullptr.
  const PlacementGroupResult* find(
      const std::string& method, const std::string& dataset, const std::string& group) const;
  /// The "csg-eval-placements" v1 document (docs/eval.md).
  nlohmann::ordered_json to_json() const;
  /// A Markdown table: dataset, group, method, objects, top-1, top-3, AP, items / object,
  /// acceptable / object.
  std::string to_markdown() const;
};

/// The objects evaluated in `scene`: movable, with a non-empty Object::acceptable, and, when
/// `categories` is not empty, of a category it lists (normalised names). Indices into objects.
std::vector<std::size_t> placement_targets(const Scene& scene, const std::vector<std::string>& categories = {});

/// Evaluates every scorer on every placement target of every dataset (LinkDataset::cases must be
/// empty: the targets are placement_targets()). Items are the scene's stationary items (the Eq. 1
/// graph's nodes), relevant = acceptable. Results do not depend on `threads`. Throws
/// Error(invalid) naming the method, scene and object when a scorer returns the wrong number of
/// likelihoods or one that is not a finite number in [0, 1], Error(usage) for no method, duplicate
/// method names, a method called "random", or a dataset with cases.
PlacementEvaluation evaluate_placements(const std::vector<LinkDataset>& datasets,
    const std::vector<const ItemScorer*>& scorers, const PlacementEvalOptions& opts = {});

/// A list of category names, one per line (surrounding blanks trimmed; empty lines and lines
/// starting with '#' skipped), e.g. the objects of one Housekeep split. Error(io) when it cannot
/// be read, Error(invalid) naming `path` when it lists no name.
std::vector<std::string> load_category_list(const std::string& path, const Limits& limits = {});

}  // namespace csg::eval
