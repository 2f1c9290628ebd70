#include "csg/train/dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <thread>
#include <unordered_set>

#include "csg/error.hpp"
#include "csg/known.hpp"
#include "csg/text/target.hpp"

namespace csg::train {

namespace {

std::string base_id(const std::string& id) { return id.substr(0, id.find('/')); }

std::string placement_key(const Scene& s, const Object& o) {
  auto cm = [](double v) { return std::to_string(std::llround(v * 100.0)); };
  return base_id(s.id) + '|' + o.id + '|' + cm(o.box.center.x()) + ',' + cm(o.box.center.y()) + ',' +
         cm(o.box.center.z()) + '|' + o.parent;
}

struct Job {
  std::size_t scene = 0, object = 0;
};

}  // namespace

std::vector<model::TrainingExample> make_examples(
    const std::vector<Scene>& scenes, const model::FeatureBuilder& features, const ExampleOptions& opts) {
  if (opts.threads < 1 || opts.threads > 256)
    throw Error(ErrorCode::usage, "", "threads", "must be in 1..256, got " + std::to_string(opts.threads));
  if (opts.known_context && !features.options().known_nodes)
    throw Error(ErrorCode::usage, "", "known_context", "the features have no node-type input (known_nodes)");
  if (!(opts.known_none >= 0.0 && opts.known_none <= 1.0))
    throw Error(ErrorCode::usage, "", "known_none", "must be in [0, 1]");
  // Dedup is decided serially, in scene order, so the kept set does not depend on threads.
  std::vector<Job> jobs;
  std::unordered_set<std::string> seen;
  const bool placement = opts.labels == Labels::placement;
  for (std::size_t s = 0; s < scenes.size(); ++s)
    for (std::size_t o = 0; o < scenes[s].objects.size(); ++o) {
      const Object& obj = scenes[s].objects[o];
      if (obj.role != Role::movable) continue;
      if (placement && obj.acceptable.empty()) continue;
      if (opts.keep_target && !opts.keep_target(features.category_key(obj.category))) continue;
      const std::string key =
          placement ? base_id(scenes[s].id) + '|' + features.category_key(obj.category) : placement_key(scenes[s], obj);
      if (opts.deduplicate && !seen.insert(key).second) continue;
      jobs.push_back({s, o});
    }

  std::vector<SceneGraph> graphs(scenes.size());
  std::vector<model::GraphInput> bases(scenes.size());
  std::vector<std::vector<const model::CooccurrenceTable*>> excluded(scenes.size());
  std::vector<std::optional<model::TrainingExample>> out(jobs.size());
  auto work = [&](unsigned t, unsigned nt) {
    for (std::size_t s = t; s < scenes.size(); s += nt) {
      graphs[s] = build_graph(scenes[s], opts.edges);
      bases[s] = features.build_scene(scenes[s], graphs[s]);
      if (opts.exclude) excluded[s] = opts.exclude(scenes[s]);
    }
  };
  auto work2 = [&](unsigned t, unsigned nt) {
    for (std::size_t j = t; j < jobs.size(); j += nt) {
      const Scene& sc = scenes[jobs[j].scene];
      const SceneGraph& g = graphs[jobs[j].scene];
      if (g.num_nodes() == 0) continue;
      const Object& obj = sc.objects[jobs[j].object];
      std::vector<float> labels(g.num_nodes(), 0.0f);
      if (placement) {
        for (std::size_t i = 0; i < g.num_nodes(); ++i) {
          const std::string& id = sc.objects[g.nodes()[i].object].id;
          labels[i] = std::find(obj.acceptable.begin(), obj.acceptable.end(), id) != obj.acceptable.end() ? 1.0f : 0.0f;
        }
      } else {
        const TargetLinks gt = ground_truth_links(sc, g, jobs[j].object, opts.edges);
        for (std::size_t i = 0; i < gt.reasons.size(); ++i) labels[i] = gt.reasons[i] ? 1.0f : 0.0f;
      }
      if (opts.skip_unlinked && std::find(labels.begin(), labels.end(), 1.0f) == labels.end()) continue;
      model::TrainingExample ex;
      // With known context the graph is this target's own: the stationary part, then the
      // movable objects drawn as known.
      SceneGraph own;
      if (opts.known_context) {
        std::uint64_t s = known_seed(opts.known_seed, sc.id, obj.id);
        auto uniform = [&s] {
          s = s * 6364136223846793005ull + 1442695040888963407ull;
          return static_cast<double>(s >> 11) * 0x1.0p-53;
        };
        const double u = uniform();
        if (u >= opts.known_none) {
          const double f = 1.0 - uniform();  // (0, 1]
          Scene copy = sc;
          if (mark_known_fraction(copy, jobs[j].object, f, s) > 0) {
            own = build_graph_with_known(copy, opts.edges);
            ex.input = features.build_scene(copy, own);
          }
        }
      }
      const SceneGraph& gi = own.num_known() ? own : g;
      if (!own.num_known()) ex.input = bases[jobs[j].scene];
      const TargetQuery query = opts.resolver ? text::category_target(obj.category, *opts.resolver)
                                              : text::category_target(obj.category, features.knowledge_base());
      model::TargetInput ti = features.add_target(gi, query, ex.input, excluded[jobs[j].scene]);
      if (opts.blurred) ex.blurred = features.blur(ti, gi, query, excluded[jobs[j].scene]);
      ex.input.target_features = std::move(ti.features);
      ex.input.target_edge_feature = std::move(ti.edge_feature);
      ex.input.pair_priors = std::move(ti.pair_priors);
      ex.labels = std::move(labels);
      ex.name = sc.id + "/" + obj.id;
      ex.category = features.category_key(obj.category);
      ex.weight = opts.weight;
      out[j] = std::move(ex);
    }
  };
  // A worker's exception is rethrown here (the first by thread index), never lost to terminate().
  auto run = [&](auto& fn) {
    const unsigned nt = static_cast<unsigned>(opts.threads);
    std::vector<std::exception_ptr> errors(nt);
    auto guarded = [&](unsigned t) {
      try {
        fn(t, nt);
      } catch (...) {
        errors[t] = std::current_exception();
      }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < nt; ++t) pool.emplace_back(guarded, t);
    guarded(0u);
    for (auto& th : pool) th.join();
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
  };
  run(work);
  run(work2);
  std::vector<model::TrainingExample> result;
  result.reserve(out.size());
  for (auto& e : out)
    if (e) result.push_back(std::move(*e));
  return result;
}

PriorCounter::PriorCounter(
    const model::FeatureBuilder& keys, EdgeRuleOptions edges, std::function<bool(std::string_view)> keep_target)
    : keys_(&keys), edges_(edges), keep_target_(std::move(keep_target)) {}

void PriorCounter::add(const std::string& table, const std::vector<Scene>& scenes, int threads) {
  if (threads < 1 || threads > 256)
    throw Error(ErrorCode::usage, "", "threads", "must be in 1..256, got " + std::to_string(threads));
  auto it = std::find_if(sources_.begin(), sources_.end(), [&](const Source& s) { return s.name == table; });
  if (it == sources_.end()) {
    sources_.push_back({table, {}, {}});
    it = sources_.end() - 1;
  }
  const auto key = [this](std::string_view c) { return keys_->category_key(c); };
  // Per-scene tables in parallel, then merged in scene order: the same sums for any thread count.
  std::vector<model::CooccurrenceTable> per(scenes.size());
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  auto count = [&](unsigned t) {
    try {
      for (std::size_t s = t; s < scenes.size(); s += static_cast<std::size_t>(threads)) {
        const SceneGraph g = build_graph(scenes[s], edges_);
        // Held-out categories are left out of the counts, as if no training scene had them.
        per[s].add_scene(scenes[s], g, edges_, key, keep_target_);
      }
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < static_cast<unsigned>(threads); ++t) pool.emplace_back(count, t);
  count(0u);
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    it->all.merge(per[s]);
    it->own[base_id(scenes[s].id)].merge(per[s]);
  }
  it->all.set_edge_rule(edges_);
}

model::PriorTables PriorCounter::tables(double smoothing) const {
  std::vector<model::PriorTables::Table> t;
  for (const Source& s : sources_) t.push_back({s.name, s.all});
  return model::PriorTables(std::move(t), smoothing);
}

std::vector<const model::CooccurrenceTable*> PriorCounter::exclusion(
    const std::string& table, const Scene& scene) const {
  std::vector<const model::CooccurrenceTable*> out(sources_.size(), nullptr);
  for (std::size_t k = 0; k < sources_.size(); ++k) {
    if (sources_[k].name != table) continue;
    const auto it = sources_[k].own.find(base_id(scene.id));
    if (it != sources_[k].own.end()) out[k] = &it->second;
  }
  return out;
}

}  // namespace csg::train
