#include "csg/pipeline/scorer.hpp"

#include "csg/error.hpp"

namespace csg {

std::vector<std::vector<double>> ItemScorer::score_many(
    const Scene& scene, const SceneGraph& graph, const std::vector<TargetQuery>& targets) const {
  std::vector<std::vector<double>> out;
  out.reserve(targets.size());
  for (const auto& t : targets) out.push_back(score(scene, graph, t));
  return out;
}

namespace {

class DefaultSceneScorer final : public SceneScorer {
 public:
  DefaultSceneScorer(const ItemScorer& owner, std::shared_ptr<const Scene> scene, const SceneGraph& graph)
      : owner_(owner), scene_(std::move(scene)), graph_(graph) {}
  void score(const TargetQuery& target, std::vector<double>& out) override {
    out = owner_.score(*scene_, graph_, target);
  }

 private:
  const ItemScorer& owner_;
  std::shared_ptr<const Scene> scene_;
  const SceneGraph& graph_;
};

}  // namespace

std::unique_ptr<SceneScorer> ItemScorer::prepare(std::shared_ptr<const Scene> scene, const SceneGraph& graph) const {
  if (!scene) throw Error(ErrorCode::usage, "", "scene", "no scene to prepare");
  return std::make_unique<DefaultSceneScorer>(*this, std::move(scene), graph);
}

}  // namespace csg
