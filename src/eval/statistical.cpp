#include "csg/eval/statistical.hpp"

#include "csg/io/json.hpp"
#include "csg/text/tokenize.hpp"

namespace csg::eval {

using text::normalize_name;

StatisticalScorer::StatisticalScorer(model::CooccurrenceTable table, model::Unseen unseen, std::string name)
    : table_(std::move(table)), unseen_(unseen), name_(std::move(name)) {}

StatisticalScorer::StatisticalScorer(model::ReceptaclePrior prior, std::string name)
    : receptacles_(true), prior_(std::move(prior)), name_(std::move(name)) {}

std::unique_ptr<StatisticalScorer> StatisticalScorer::load(
    const std::string& path, model::Unseen unseen, const Limits& limits) {
  const std::string text = io::read_file(path, limits);
  const io::json doc = io::parse_json(text, path);
  if (doc.is_object() && doc.contains("format"))
    return std::make_unique<StatisticalScorer>(model::CooccurrenceTable::parse(text, path, limits), unseen);
  return std::make_unique<StatisticalScorer>(model::ReceptaclePrior::parse(text, path, limits));
}

std::string StatisticalScorer::resolve_target(const TargetQuery& target) const {
  // The tables are keyed by the sources' own names; a query's category may be a knowledge-base
  // key reached through an alias, while a plain-category request still carries the source name.
  const auto known = [&](const std::string& c) {
    return receptacles_ ? prior_.has_object(c) : table_.targets().count(c) > 0;
  };
  if (!target.request.empty()) {
    std::string req = normalize_name(target.request);
    if (known(req)) return req;
  }
  return normalize_name(target.category);
}

std::vector<double> StatisticalScorer::score(
    const Scene& /*scene*/, const SceneGraph& graph, const TargetQuery& target) const {
  const std::string cat = resolve_target(target);
  std::vector<double> p;
  p.reserve(graph.num_stationary());
  for (const GraphNode& n : graph.nodes())
    if (n.type == NodeType::stationary)  // known movable nodes are never scored
      p.push_back(receptacles_ ? prior_.probability(cat, n.category) : table_.probability(cat, n.category, unseen_));
  return p;
}

}  // namespace csg::eval
