#include "csg/pipeline/training_run.hpp"

#include <algorithm>
#include <iterator>
#include <tuple>

#include "csg/error.hpp"

namespace csg {

TrainingOutcome run_training(const text::KnowledgeBase& kb, const text::SentenceEncoder& encoder, const TrainingSpec& spec) {
  TrainingOutcome out;
  out.features = spec.features;
  if (out.features.attributes != NodeAttributes::none) {
    std::vector<Scene> all;
    for (const TrainingSource& s : spec.sources) all.insert(all.end(), s.train.begin(), s.train.end());
    std::tie(out.features.attribute_mean, out.features.attribute_scale) = FeatureBuilder::attribute_statistics(all);
  }
  // Priors are counted with the keys of a builder that has no priors yet.
  const FeatureBuilder keys(kb, encoder, out.features);
  PriorCounter prior(keys, spec.edges);
  if (spec.priors) {
    for (const TrainingSource& s : spec.sources)
      if (s.count_priors && !s.train.empty()) prior.add(s.name, s.train, spec.threads);
    out.features.priors = std::make_shared<const PriorTables>(prior.tables(spec.prior_smoothing));
    if (out.features.priors->empty())
      throw Error(ErrorCode::usage, "", "priors", "no source counts priors (every source has count_priors off)");
  }
  const FeatureBuilder fb(kb, encoder, out.features);
  std::vector<model::TrainingExample> train, val;
  out.sources = nlohmann::ordered_json::array();
  for (const TrainingSource& s : spec.sources) {
    ExampleOptions eo;
    eo.edges = spec.edges;
    eo.threads = spec.threads;
    eo.resolver = spec.resolver;
    eo.weight = s.weight;
    eo.deduplicate = s.deduplicate;
    if (spec.priors)
      eo.exclude = [&prior, name = s.exclude_from.empty() ? s.name : s.exclude_from](const Scene& sc) {
        return prior.exclusion(name, sc);
      };
    auto tr = make_examples(s.train, fb, eo);
    eo.exclude = nullptr;  // validation scenes were never counted
    eo.weight = 1.0f;
    auto va = make_examples(s.val, fb, eo);
    out.sources.push_back({{"name", s.name}, {"training_scenes", s.train.size()}, {"training_graphs", tr.size()},
                           {"validation_scenes", s.val.size()}, {"validation_graphs", va.size()},
                           {"weight", s.weight}, {"priors", spec.priors && s.count_priors}});
    out.train_scenes += s.train.size();
    out.val_scenes += s.val.size();
    std::move(tr.begin(), tr.end(), std::back_inserter(train));
    std::move(va.begin(), va.end(), std::back_inserter(val));
  }
  out.train_graphs = train.size();
  out.val_graphs = val.size();
  if (train.empty()) throw Error(ErrorCode::invalid, "", "training scenes", "no training graph (no movable object?)");
  out.model = std::make_unique<model::Model>(fb.model_config(spec.model));
  out.model->init_random(spec.init_seed);
  out.result = model::train(*out.model, train, val, spec.train);
  const auto& tests = val.empty() ? train : val;
  for (std::size_t i = 0; i < std::min<std::size_t>(2, tests.size()); ++i) out.self_tests.push_back(tests[i].input);
  return out;
}

}  // namespace csg
