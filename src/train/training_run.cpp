#include "csg/train/training_run.hpp"

#include <algorithm>
#include <iterator>
#include <sstream>
#include <tuple>

#include "csg/error.hpp"
#include "csg/text/vectors.hpp"

namespace csg::train {

TrainingOutcome run_training(
    const text::KnowledgeBase& kb, const text::SentenceEncoder& encoder, const TrainingSpec& spec) {
  TrainingOutcome out;
  out.features = spec.features;
  if (out.features.attributes != model::NodeAttributes::none) {
    std::vector<Scene> all;
    for (const TrainingSource& s : spec.sources) all.insert(all.end(), s.train.begin(), s.train.end());
    std::tie(out.features.attribute_mean, out.features.attribute_scale) =
        model::FeatureBuilder::attribute_statistics(all, out.features.attributes);
  }
  // Priors are counted with the keys of a builder that has no priors yet.
  model::FeatureBuilder keys(kb, encoder, out.features);
  keys.set_resolver(spec.resolver);
  PriorCounter prior(keys, spec.edges, spec.keep_target);
  if (spec.priors) {
    for (const TrainingSource& s : spec.sources)
      if (s.count_priors && s.labels == Labels::links && !s.train.empty()) prior.add(s.name, s.train, spec.threads);
    out.features.priors = std::make_shared<const model::PriorTables>(prior.tables(spec.prior_smoothing));
    if (out.features.priors->empty())
      throw Error(ErrorCode::usage, "", "priors", "no source counts priors (every source has count_priors off)");
  }
  model::FeatureBuilder fb(kb, encoder, out.features);
  fb.set_resolver(spec.resolver);
  std::vector<model::TrainingExample> train, val;
  out.sources = nlohmann::ordered_json::array();
  for (const TrainingSource& s : spec.sources) {
    ExampleOptions eo;
    eo.edges = spec.edges;
    eo.threads = spec.threads;
    eo.resolver = spec.resolver;
    eo.weight = s.weight;
    eo.deduplicate = s.deduplicate;
    eo.labels = s.labels;
    eo.keep_target = spec.keep_target;
    eo.blurred = spec.train.category_dropout > 0 || spec.train.prior_dropout > 0;
    eo.known_context = spec.known_context;
    eo.known_none = spec.known_none;
    if (spec.priors)
      eo.exclude = [&prior, name = s.exclude_from.empty() ? s.name : s.exclude_from](
                       const Scene& sc) { return prior.exclusion(name, sc); };
    auto tr = make_examples(s.train, fb, eo);
    eo.exclude = nullptr;  // validation scenes were never counted
    eo.weight = 1.0f;
    eo.keep_target = nullptr;  // validation keeps every category, held out or not
    eo.blurred = false;
    auto va = make_examples(s.val, fb, eo);
    out.sources.push_back({{"name", s.name}, {"training_scenes", s.train.size()}, {"training_graphs", tr.size()},
        {"validation_scenes", s.val.size()}, {"validation_graphs", va.size()}, {"weight", s.weight},
        {"priors", spec.priors && s.count_priors && s.labels == Labels::links},
        {"labels", s.labels == Labels::links ? "links" : "placement"}});
    out.train_scenes += s.train.size();
    out.val_scenes += s.val.size();
    std::move(tr.begin(), tr.end(), std::back_inserter(train));
    std::move(va.begin(), va.end(), std::back_inserter(val));
  }
  out.train_graphs = train.size();
  out.val_graphs = val.size();
  if (train.empty()) throw Error(ErrorCode::invalid, "", "training scenes", "no training graph (no movable object?)");
  if (spec.on_examples) spec.on_examples(train, val);
  if (spec.examples_only) return out;
  out.model = std::make_unique<model::Model>(fb.model_config(spec.model));
  out.model->init_random(spec.init_seed);
  out.result = model::train(*out.model, train, val, spec.train);
  const auto& tests = val.empty() ? train : val;
  for (std::size_t i = 0; i < std::min<std::size_t>(2, tests.size()); ++i) out.self_tests.push_back(tests[i].input);
  return out;
}

TrainingSource& source(TrainingSpec& spec, const std::string& name) {
  for (TrainingSource& s : spec.sources)
    if (s.name == name) return s;
  spec.sources.push_back({});
  spec.sources.back().name = name;
  return spec.sources.back();
}

std::size_t add_split_scenes(TrainingSource& source, std::vector<Scene> scenes, bool train_only) {
  std::size_t added = 0;
  for (Scene& sc : scenes) {
    const auto sp = io::ithor_split(sc.id);
    if (train_only ? (sp && *sp == io::IthorSplit::train) : (!sp || *sp == io::IthorSplit::train)) {
      source.train.push_back(std::move(sc));
      ++added;
    } else if (!train_only && *sp == io::IthorSplit::val) {
      source.val.push_back(std::move(sc));
      ++added;
    }
  }
  return added;
}

nlohmann::ordered_json weights_metadata(const TrainingOutcome& res, const TrainingSpec& spec,
    const std::string& vectors_path, int vectors_dim, const std::string& tool) {
  nlohmann::ordered_json feat = res.features.to_json();
  feat["vectors"] = vectors_path.substr(vectors_path.find_last_of('/') + 1);
  feat["vectors_dim"] = vectors_dim;
  // The scorer refuses other vectors of the same width by this (CsgTlScorer::check_vocabulary).
  if (!vectors_path.empty())
    feat["vectors_digest"] = text::vectors_digest_string(text::VectorTable::read_info(vectors_path).digest);
  const model::TrainOptions& t = spec.train;
  feat["training"] = {{"tool", tool}, {"sources", res.sources}, {"epochs_run", res.result.history.size()},
      {"best_epoch", res.result.best_epoch}, {"pos_weight", res.result.pos_weight}, {"seed", t.seed},
      {"init_seed", spec.init_seed}, {"select", t.select}, {"validation", res.result.best.links.to_json()},
      {"seconds", res.result.seconds}};
  return feat;
}

std::string summary_line(const TrainingOutcome& res, const TrainingSpec& spec, const std::string& output) {
  std::ostringstream o;
  o << "wrote " << output << ": best epoch " << res.result.best_epoch << " of " << res.result.history.size() << " ("
    << spec.train.select << " " << res.result.best.criterion(spec.train.select) << "), calibration scale "
    << res.result.calibration.scale << " bias " << res.result.calibration.bias << " log_items "
    << res.result.calibration.log_items << ", " << res.result.seconds << " s";
  return o.str();
}

}  // namespace csg::train
