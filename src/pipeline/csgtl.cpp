#include "csg/pipeline/csgtl.hpp"

#include "csg/error.hpp"

#include <algorithm>
#include <span>

namespace csg {

namespace {

// The constructors know the weights only as "weights file"; their callers know the path.
template <class F>
auto naming(const std::string& weights_path, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    if (e.file() == "weights file") throw Error(e.code(), weights_path, e.field(), e.problem());
    throw;
  }
}

}  // namespace

CsgTlScorer::CsgTlScorer(std::shared_ptr<const text::KnowledgeBundle> knowledge, Weights weights, std::string name)
    : knowledge_(std::move(knowledge)), model_(std::move(weights.model)), name_(std::move(name)) {
  if (!knowledge_ || !knowledge_->encoder) throw Error(ErrorCode::usage, "", "knowledge", "no knowledge loaded");
  features_ =
      std::make_unique<model::FeatureBuilder>(knowledge_->kb, *knowledge_->encoder, std::move(weights.features));
  // Items the knowledge base lacks get their resolution's texts, as in training (run_training).
  features_->set_resolver(knowledge_->resolver.get());
  check_widths();
  check_vocabulary(weights);
}

void CsgTlScorer::check_vocabulary(const Weights& weights) const {
  // Any vector file of the right width passes check_widths(). The vectors a model was trained
  // with cover the words of the knowledge base's names (scripts/make-vectors.sh keeps them), so
  // far fewer is another file, said in those terms; any other file of theirs is caught by the
  // digest the weights file records (older weights files have none).
  const std::string& trained = weights.vectors;
  const std::string trained_with = trained.empty() ? std::string("other vectors") : "'" + trained + "'";
  std::size_t words = 0, known = 0;
  for (const text::CategoryKnowledge& c : knowledge_->kb.categories()) {
    auto count = [&](const std::string& name) {
      for (std::size_t b = 0; b < name.size();) {
        std::size_t e = name.find(' ', b);
        if (e == std::string::npos) e = name.size();
        if (e > b) {
          ++words;
          known += knowledge_->vectors.index(std::string_view(name).substr(b, e - b)).has_value();
        }
        b = e + 1;
      }
    };
    count(c.key);
    for (const std::string& a : c.aliases) count(a);
  }
  if (words >= 20 && 2 * known < words)
    throw Error(ErrorCode::invalid, "word vectors", "",
        "cover only " + std::to_string(known) + " of the " + std::to_string(words) +
            " words of the knowledge base's names; this model was trained with " + trained_with +
            " (give --vectors that file, or the model trained with these vectors)");
  const std::string& digest = weights.vectors_digest;
  if (!digest.empty() && knowledge_->vectors.digest() != 0) {
    const std::string have = text::vectors_digest_string(knowledge_->vectors.digest());
    if (have != digest)
      throw Error(ErrorCode::invalid, "word vectors", "vectors_digest",
          "are not the file this model was trained with: " + trained_with + " had digest " + digest + ", these have " +
              have + " (give --vectors that file, or the model trained with these vectors)");
  }
}

void CsgTlScorer::check_widths() const {
  const auto& cfg = model_.model.config();
  auto check = [&](const char* field, int want, int have) {
    if (want != have)
      throw Error(ErrorCode::invalid, "weights file", std::string("architecture.") + field,
          "the model expects " + std::to_string(want) + " but the word vectors and feature options give " +
              std::to_string(have) + " (a model trained with other vectors?)");
  };
  check("node_features", cfg.node_features, features_->node_width());
  check("edge_text_features", cfg.edge_text_features, features_->edge_text_width());
  check("edge_numeric_features", cfg.edge_numeric_features, features_->edge_numeric_width());
  check("node_attributes", cfg.node_attributes, features_->attribute_width());
  check("pair_priors", cfg.pair_priors, features_->pair_width());
  check("knowledge_features", cfg.knowledge_features, features_->knowledge_width() + features_->context_width());
}

CsgTlScorer::Weights CsgTlScorer::read_weights(const std::string& weights_path, const Limits& limits) {
  model::LoadedModel m = model::load_model(weights_path, model::Verify::integrity, limits);
  nlohmann::json doc;
  model::FeatureOptions f =
      naming(weights_path, [&] { return model::FeatureOptions::parse(m.features_json, "weights file", limits, &doc); });
  auto field = [&](const char* key) {
    const auto it = doc.find(key);
    return it != doc.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  return {std::move(m), std::move(f), weights_path, field("vectors"), field("vectors_digest")};
}

std::unique_ptr<CsgTlScorer> CsgTlScorer::load(
    std::shared_ptr<const text::KnowledgeBundle> knowledge, Weights weights, std::string name, const Limits& limits) {
  const std::string path = weights.path;
  auto s = naming(path, [&] {
    return std::unique_ptr<CsgTlScorer>(new CsgTlScorer(std::move(knowledge), std::move(weights), std::move(name)));
  });
  s->limits_ = limits;
  return s;
}

std::unique_ptr<CsgTlScorer> CsgTlScorer::load(std::shared_ptr<const text::KnowledgeBundle> knowledge,
    const std::string& weights_path, std::string name, const Limits& limits) {
  return load(std::move(knowledge), read_weights(weights_path, limits), std::move(name), limits);
}

double CsgTlScorer::work_bytes(const SceneGraph& graph) const noexcept {
  const model::ModelConfig& c = model_.model.config();
  // Per directed edge: its inputs (ids, table index, numeric features), the TransformerConv's
  // edge embedding, message and attention, and every GATConv layer's attention. Measured with the
  // shipped model: 1 M edges take about 0.95 GB, this estimates 1.4 GB.
  const double per_edge = 4.0 * (4 + c.edge_numeric_features + c.tc_edge_width() + c.tc_width() + 2.0 * c.tc_heads +
                                    c.gat_layers * 2.0 * c.gat_heads);
  const double per_node = 4.0 * (c.input_width() + c.gat_layers * 3.0 * c.gat_width() + 4.0 * c.tc_width() +
                                    2.0 * c.fused_width() + c.mlp_hidden);
  return per_edge * static_cast<double>(graph.num_edges()) + per_node * static_cast<double>(graph.num_nodes());
}

void CsgTlScorer::check_work(const Scene& scene, const SceneGraph& graph) const {
  const double need = work_bytes(graph);
  if (need > static_cast<double>(limits_.max_work_bytes))
    throw Error(ErrorCode::limit, scene.id, "edges",
        "scoring the graph's " + std::to_string(graph.num_edges()) + " directed edges (" +
            std::to_string(graph.num_nodes()) + " stationary items) needs about " +
            std::to_string(static_cast<long long>(need / (1 << 20))) + " MiB, more than max_work_bytes (" +
            std::to_string(limits_.max_work_bytes >> 20) + " MiB); items this close together make every pair an edge");
}

std::vector<double> CsgTlScorer::score(const Scene& scene, const SceneGraph& graph, const TargetQuery& target) const {
  // A model without a node-type input scores a graph with known movable nodes as its stationary
  // part, exactly as without them.
  if (graph.num_known() && !reads_known_nodes()) return score(scene, graph.stationary_part(), target);
  if (graph.num_stationary() == 0) return {};
  check_work(scene, graph);
  const model::GraphInput in = features_->build(scene, graph, target);
  model::Workspace<float> ws;
  const auto p = model_.model.forward(in, ws);
  return {p.begin(), p.begin() + static_cast<std::ptrdiff_t>(graph.num_stationary())};
}

namespace {

class CsgTlSceneScorer final : public SceneScorer {
 public:
  CsgTlSceneScorer(const CsgTlScorer& owner, std::shared_ptr<const Scene> scene, const SceneGraph& graph)
      : owner_(owner),
        scene_(std::move(scene)),
        own_(graph.num_known() && !owner.reads_known_nodes() ? graph.stationary_part() : SceneGraph()),
        graph_(graph.num_known() && !owner.reads_known_nodes() ? own_ : graph) {}
  void score(const TargetQuery& target, std::vector<double>& out) override {
    out.clear();
    if (graph_.num_stationary() == 0) return;
    // The same input and model pass as CsgTlScorer::score(), so the two agree to the bit.
    const model::GraphInput in = owner_.features().build(*scene_, graph_, target);
    const auto p = owner_.model().forward(in, ws_);
    out.assign(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(graph_.num_stationary()));
  }

 private:
  const CsgTlScorer& owner_;
  std::shared_ptr<const Scene> scene_;
  SceneGraph own_;  // the stationary part of a graph given with known movable nodes
  const SceneGraph& graph_;
  model::Workspace<float> ws_;
};

}  // namespace

std::unique_ptr<SceneScorer> CsgTlScorer::prepare(std::shared_ptr<const Scene> scene, const SceneGraph& graph) const {
  if (!scene) throw Error(ErrorCode::usage, "", "scene", "no scene to prepare");
  check_work(*scene, graph);  // with known nodes an overestimate; the stationary part is what is scored
  return std::make_unique<CsgTlSceneScorer>(*this, std::move(scene), graph);
}

std::vector<std::vector<double>> CsgTlScorer::score_many(
    const Scene& scene, const SceneGraph& graph, const std::vector<TargetQuery>& targets) const {
  if (graph.num_known() && !reads_known_nodes()) return score_many(scene, graph.stationary_part(), targets);
  if (targets.size() < 2 || graph.num_stationary() == 0) return ItemScorer::score_many(scene, graph, targets);
  check_work(scene, graph);
  model::GraphInput in = features_->build_scene(scene, graph);
  std::vector<model::TargetInput> inputs;
  inputs.reserve(targets.size());
  for (const TargetQuery& t : targets) inputs.push_back(features_->add_target(graph, t, in));
  std::vector<std::vector<double>> out;
  out.reserve(targets.size());
  if (!model_.model.config().scene_cacheable()) {
    // Scene nodes depend on the target: the targets go through the layers together, in groups
    // whose memory stays within max_work_bytes (a group of g costs about g queries) and of at
    // most 8: with 16 or 30 the activations leave the caches (csg_bench_model
    // ShippedTargetsGroups: per target at N = 50 / 1000, groups of 8: 168 µs / 7.0 ms, of 16:
    // 186 µs / 8.1 ms, all 30: 229 µs / 12.4 ms, one by one: 339 µs / 10.3 ms).
    const double one = std::max(work_bytes(graph), 1.0);
    const std::size_t kGroup =
        static_cast<std::size_t>(std::clamp(static_cast<double>(limits_.max_work_bytes) / one, 1.0, 8.0));
    model::Workspace<float> ws;
    const auto N = static_cast<std::size_t>(in.num_nodes()), S = graph.num_stationary();
    for (std::size_t b = 0; b < inputs.size(); b += kGroup) {
      const auto group = std::span(inputs).subspan(b, std::min(kGroup, inputs.size() - b));
      const auto p = model_.model.forward_many(in, group, ws);
      for (std::size_t t = 0; t < group.size(); ++t) out.emplace_back(p.begin() + t * N, p.begin() + t * N + S);
    }
    return out;
  }
  // Scene node states do not depend on the target: compute them once, then one cheap pass per target.
  model::SceneCache<float> cache;
  model_.model.prepare_scene(in, cache);
  model::Workspace<float> ws;
  for (const model::TargetInput& t : inputs) {
    const auto p = model_.model.forward_target(cache, t, ws);
    out.emplace_back(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(graph.num_stationary()));
  }
  return out;
}

}  // namespace csg
