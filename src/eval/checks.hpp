#pragma once
// Internal to csg_eval: what every evaluator checks of its methods and of the scores they return,
// written once so that links, placements and ORR refuse the same things with the same messages.

#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include "csg/error.hpp"
#include "csg/pipeline/scorer.hpp"

namespace csg::eval::detail {

/// The methods' names, in order. Error(usage) for no method, a null one, two of one name, or
/// (when the evaluation adds a random-ranking row, `reserved` not null) one named `reserved`.
inline std::vector<std::string> method_names(
    const std::vector<const ItemScorer*>& scorers, const char* reserved = nullptr) {
  if (scorers.empty()) throw Error(ErrorCode::usage, "", "methods", "no method to evaluate");
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const ItemScorer* s : scorers) {
    if (s == nullptr) throw Error(ErrorCode::usage, "", "methods", "a method is missing (null scorer)");
    if (reserved != nullptr && s->name() == reserved)
      throw Error(ErrorCode::usage, "", "methods",
          "'" + std::string(reserved) + "' names the baseline row; call the method otherwise");
    if (!seen.insert(s->name()).second)
      throw Error(ErrorCode::usage, "", "methods", "two methods are called '" + s->name() + "'");
    names.push_back(s->name());
  }
  return names;
}

/// `scorer.score_many` of the queries, checked: one list per query, one likelihood in [0, 1] per
/// stationary node of the graph (known movable nodes are never scored); Error(invalid) naming the scorer and
/// `case_name(c)` of the case that is wrong.
template <class CaseName>
std::vector<std::vector<double>> checked_scores(const ItemScorer& scorer, const Scene& scene, const SceneGraph& graph,
    const std::vector<TargetQuery>& queries, CaseName&& case_name) {
  std::vector<std::vector<double>> scores = scorer.score_many(scene, graph, queries);
  if (scores.size() != queries.size())
    throw Error(ErrorCode::invalid, scorer.name(), scene.id,
        "returned " + std::to_string(scores.size()) + " score lists for " + std::to_string(queries.size()) +
            " targets");
  for (std::size_t c = 0; c < scores.size(); ++c) {
    const std::vector<double>& p = scores[c];
    if (p.size() != graph.num_stationary())
      throw Error(ErrorCode::invalid, scorer.name(), case_name(c),
          "returned " + std::to_string(p.size()) + " likelihoods for " + std::to_string(graph.num_stationary()) +
              " items");
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!(p[i] >= 0.0 && p[i] <= 1.0))
        throw Error(ErrorCode::invalid, scorer.name(), case_name(c) + "[" + std::to_string(i) + "]",
            "likelihood " + std::to_string(p[i]) + " is not in [0, 1]");
  }
  return scores;
}

}  // namespace csg::eval::detail
