#pragma once
/// @file text/coverage.hpp
/// Which category pairs occur as Eq. (1) edges in a set of scenes, and how much of a scene set
/// the knowledge base covers with real texts rather than the fallback (docs/knowledge-format.md,
/// "Fallback"). Behind `csg-knowledge pairs` and `csg-knowledge check`.
///
/// Both tallies are accumulators: add() one scene at a time (a rearrangement file yields
/// thousands of scenes; none has to be kept), then read the result. Category names are
/// normalised with normalize_name(); pairs are unordered, stored with a <= b.

#include <cstddef>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "csg/edge_rule.hpp"
#include "csg/limits.hpp"
#include "csg/scene.hpp"
#include "csg/text/knowledge.hpp"

namespace csg::text {

/// How often one unordered category pair occurs as an Eq. (1) edge.
struct PairCount {
  std::string a;               ///< normalised name, a <= b
  std::string b;               ///< normalised name
  std::size_t count = 0;       ///< stationary + target
  std::size_t stationary = 0;  ///< stationary–stationary edges of build_graph
  std::size_t target = 0;      ///< movable–stationary links of ground_truth_links
};

/// Counts the category pairs of Eq. (1): every undirected stationary–stationary edge of
/// build_graph(scene, opts) and every (movable target, node) link of ground_truth_all().
class PairCounter {
 public:
  explicit PairCounter(EdgeRuleOptions opts = {}, Limits limits = {});
  /// Adds one (indexed) scene. Error(limit) from build_graph past Limits::max_edges.
  void add(const Scene& scene);
  /// Adds the counts of another counter (e.g. one per worker thread).
  void merge(const PairCounter& other);
  /// Pairs by decreasing count, ties by (a, b) ascending: deterministic for any add() order.
  std::vector<PairCount> result() const;
  std::size_t scenes() const noexcept { return scenes_; }

 private:
  EdgeRuleOptions opts_;
  Limits limits_;
  std::size_t scenes_ = 0;
  std::map<std::pair<std::string, std::string>, PairCount> counts_;
};

/// PairCounter over `scenes`.
std::vector<PairCount> count_pairs(
    std::span<const Scene> scenes, const EdgeRuleOptions& opts = {}, const Limits& limits = {});

/// Covered / total of one kind of item.
struct Share {
  std::size_t covered = 0;
  std::size_t total = 0;
  /// covered / total in percent; 100 for an empty set (nothing is missing).
  double percent() const noexcept {
    return total == 0 ? 100.0 : 100.0 * static_cast<double>(covered) / static_cast<double>(total);
  }
};

/// A category or pair that falls back, with how often it occurs.
struct Missing {
  std::string a;  ///< normalised category name (the category itself, or the pair's first name)
  std::string b;  ///< the pair's second name; empty for a category
  std::size_t count = 0;
};

/// What coverage() measures. A node or target is covered when its category (or an alias) is in
/// the knowledge base, which guarantees both a location and a usage text; an edge or link is
/// covered when the knowledge base has the pair's geometric and functional texts.
struct CoverageReport {
  std::size_t scenes = 0;
  Share nodes;              ///< stationary items (graph nodes), per instance
  Share targets;            ///< movable objects, per instance
  Share edges;              ///< undirected stationary–stationary Eq. (1) edges
  Share links;              ///< ground-truth (target, node) pairs GT[t, i] = 1
  Share node_categories;    ///< distinct stationary categories
  Share target_categories;  ///< distinct movable categories
  Share edge_pairs;         ///< distinct category pairs of the edges
  Share link_pairs;         ///< distinct category pairs of the links
  /// Categories (of nodes or targets) absent from the knowledge base, by decreasing count.
  std::vector<Missing> missing_categories;
  /// Pairs (of edges or links) without pair texts, by decreasing count (ties by name).
  std::vector<Missing> missing_pairs;
};

/// Accumulates a CoverageReport against one knowledge base (which must outlive the counter).
class CoverageCounter {
 public:
  explicit CoverageCounter(const KnowledgeBase& kb, EdgeRuleOptions opts = {}, Limits limits = {});
  void add(const Scene& scene);
  void merge(const CoverageCounter& other);
  CoverageReport report() const;

 private:
  const KnowledgeBase* kb_;
  EdgeRuleOptions opts_;
  Limits limits_;
  CoverageReport r_;
  // counts keyed by normalised name / pair, split by covered or not, for the distinct shares
  std::map<std::string, std::size_t> node_cats_, target_cats_;
  std::map<std::pair<std::string, std::string>, std::size_t> edge_pairs_, link_pairs_;
};

/// CoverageCounter over `scenes` (paper Sec. IV-A: the share of node features [x_loc, x_usage]
/// and edge features [e_geo, e_fun] built from real texts).
CoverageReport coverage(std::span<const Scene> scenes, const KnowledgeBase& kb, const EdgeRuleOptions& opts = {},
    const Limits& limits = {});

/// The unordered pair (normalize_name(x), normalize_name(y)) with first <= second.
std::pair<std::string, std::string> normalized_pair(std::string_view x, std::string_view y);

}  // namespace csg::text
