#pragma once
/// @file eval/statistical.hpp
/// The statistical baselines of the link-prediction evaluation (paper Table I, "statistical",
/// docs/eval.md): an ItemScorer over a co-occurrence table or ProcTHOR's receptacle prior
/// (model/cooccurrence.hpp), which ignores the scene's layout.

#include <memory>
#include <string>
#include <vector>

#include "csg/limits.hpp"
#include "csg/model/cooccurrence.hpp"
#include "csg/pipeline/scorer.hpp"

namespace csg::eval {

/// An ItemScorer over one of the tables above. The target is looked up as
/// normalize_name(target.request) when the table knows that name (a plain category request: the
/// source's own spelling), else as normalize_name(target.category).
class StatisticalScorer final : public ItemScorer {
 public:
  StatisticalScorer(
      model::CooccurrenceTable table, model::Unseen unseen = model::Unseen::marginal, std::string name = "statistical");
  StatisticalScorer(model::ReceptaclePrior prior, std::string name = "receptacles");

  /// Loads either kind from a file: a "csg-cooccurrence" document (named "statistical",
  /// `unseen` applies) or, for any other JSON object, ProcTHOR's receptacles.json (named
  /// "receptacles"). Errors as CooccurrenceTable::load / ReceptaclePrior::load.
  static std::unique_ptr<StatisticalScorer> load(
      const std::string& path, model::Unseen unseen = model::Unseen::marginal, const Limits& limits = {});

  /// True for the receptacle prior, false for the co-occurrence table.
  bool uses_receptacles() const noexcept { return receptacles_; }
  const model::CooccurrenceTable& table() const noexcept { return table_; }
  const model::ReceptaclePrior& prior() const noexcept { return prior_; }

  std::string name() const override { return name_; }
  std::vector<double> score(const Scene& scene, const SceneGraph& graph, const TargetQuery& target) const override;

 private:
  std::string resolve_target(const TargetQuery& target) const;
  bool receptacles_ = false;
  model::CooccurrenceTable table_;
  model::ReceptaclePrior prior_;
  model::Unseen unseen_ = model::Unseen::marginal;
  std::string name_;
};

}  // namespace csg::eval
