#include "csg/pipeline/scorer.hpp"

namespace csg {

std::vector<std::vector<double>> ItemScorer::score_many(const Scene& scene, const SceneGraph& graph,
                                                        const std::vector<TargetQuery>& targets) const {
  std::vector<std::vector<double>> out;
  out.reserve(targets.size());
  for (const auto& t : targets) out.push_back(score(scene, graph, t));
  return out;
}

}  // namespace csg
