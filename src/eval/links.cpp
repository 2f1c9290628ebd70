#include "csg/eval/links.hpp"
#include "csg/io/graph_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "checks.hpp"
#include "csg/error.hpp"
#include "csg/graph.hpp"
#include "csg/known.hpp"
#include "csg/text/tokenize.hpp"
#include "parallel.hpp"

namespace csg::eval {

namespace {

/// One graph's outcome: its group and a LinkMetrics per method.
struct CaseResult {
  std::string group;
  std::vector<LinkMetrics> metrics;
};

std::string case_name(const Scene& s, const Object& o) { return s.id + "/" + o.id; }

/// All cases of one scene, scored by every method.
std::vector<CaseResult> run_scene(const Scene& scene, const std::vector<std::size_t>& targets,
    const std::vector<const ItemScorer*>& scorers, const LinkEvalOptions& opts, const QueryFn& query, double known) {
  const SceneGraph graph = build_graph(scene, opts.edges, opts.limits);
  const std::string group = link_group(scene);
  std::vector<TargetQuery> queries;
  std::vector<TargetLinks> truth;
  queries.reserve(targets.size());
  truth.reserve(targets.size());
  for (const std::size_t t : targets) {
    queries.push_back(query(scene, scene.objects[t]));
    truth.push_back(ground_truth_links(scene, graph, t, opts.edges));
  }
  std::vector<CaseResult> out(targets.size());
  for (CaseResult& c : out) {
    c.group = group;
    c.metrics.resize(scorers.size());
  }
  if (targets.empty()) return out;

  std::vector<std::uint8_t> gt(graph.num_nodes());
  if (known > 0) {
    // Each target's own graph: the stationary items, then its draw of known movable objects.
    for (std::size_t c = 0; c < targets.size(); ++c) {
      Scene copy = scene;
      const Object& obj = scene.objects[targets[c]];
      mark_known_fraction(copy, targets[c], known, known_seed(opts.known_seed, scene.id, obj.id));
      const SceneGraph with_known = build_graph_with_known(copy, opts.edges, opts.limits);
      for (std::size_t i = 0; i < gt.size(); ++i) gt[i] = truth[c].reasons[i] != kReasonNone ? 1 : 0;
      for (std::size_t m = 0; m < scorers.size(); ++m) {
        const SceneGraph& g = scorers[m]->reads_known_nodes() ? with_known : graph;
        const auto scores = detail::checked_scores(
            *scorers[m], copy, g, {queries[c]}, [&](std::size_t) { return case_name(scene, obj); });
        out[c].metrics[m] = link_metrics(scores.front(), gt, opts.threshold);
      }
    }
    return out;
  }
  for (std::size_t m = 0; m < scorers.size(); ++m) {
    const std::vector<std::vector<double>> scores = detail::checked_scores(
        *scorers[m], scene, graph, queries, [&](std::size_t c) { return case_name(scene, scene.objects[targets[c]]); });
    for (std::size_t c = 0; c < targets.size(); ++c) {
      const std::vector<double>& p = scores[c];
      for (std::size_t i = 0; i < gt.size(); ++i) gt[i] = truth[c].reasons[i] != kReasonNone ? 1 : 0;
      out[c].metrics[m] = link_metrics(p, gt, opts.threshold);
    }
  }
  return out;
}

std::string fmt(const MetricMean& m) {
  if (m.count == 0) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", m.mean());
  return buf;
}

}  // namespace

TargetQuery plain_query(const Scene& /*scene*/, const Object& target) {
  TargetQuery q;
  q.request = target.category;
  q.category = text::normalize_name(target.category);
  q.location = q.category;
  q.usage = q.category;
  q.matched_by = text::MatchKind::unknown;
  return q;
}

std::string link_group(const Scene& scene) {
  if (scene.rooms.size() > 1) return "house";
  if (scene.rooms.empty()) return "scene";
  std::string t = canonical_room_type(scene.rooms.front().type);
  return t.empty() ? "scene" : t;
}

const LinkGroupResult* LinkEvaluation::find(
    const std::string& method, const std::string& dataset, const std::string& group, double known) const {
  for (const LinkGroupResult& r : results)
    if (r.method == method && r.dataset == dataset && r.group == group && r.known == known) return &r;
  return nullptr;
}

LinkEvaluation evaluate_links(const std::vector<LinkDataset>& datasets, const std::vector<const ItemScorer*>& scorers,
    const LinkEvalOptions& opts) {
  LinkEvaluation ev;
  ev.methods = detail::method_names(scorers);
  ev.edges = opts.edges;
  ev.threshold = opts.threshold;
  const QueryFn query = opts.query ? opts.query : QueryFn(plain_query);
  for (const double f : opts.known_fractions)
    if (!(f >= 0 && f <= 1))
      throw Error(ErrorCode::usage, "", "known fractions", "must be in [0, 1], got " + std::to_string(f));
  ev.known_fractions = opts.known_fractions;
  const std::vector<double> fractions = opts.known_fractions.empty() ? std::vector<double>{0.0} : opts.known_fractions;

  // One fraction's sums over a dataset's cases, in case order.
  struct Sums {
    std::map<std::string, std::vector<LinkSummary>> groups;
    std::vector<LinkSummary> all;
    void add(const CaseResult& c) {
      auto& g = groups[c.group];
      if (g.empty()) g.resize(c.metrics.size());
      for (std::size_t m = 0; m < c.metrics.size(); ++m) {
        g[m].add(c.metrics[m]);
        all[m].add(c.metrics[m]);
      }
    }
  };
  const auto targets_of = [&](const Scene& s) {
    std::vector<std::size_t> t;
    for (std::size_t o = 0; o < s.objects.size(); ++o)
      if (s.objects[o].role == Role::movable && (!opts.keep_target || opts.keep_target(s.objects[o]))) t.push_back(o);
    return t;
  };

  for (const LinkDataset& ds : datasets) {
    std::vector<Sums> sums(fractions.size());
    for (Sums& f : sums) f.all.resize(scorers.size());
    if (ds.cases.empty()) {
      // Every movable object of every scene, scene by scene: a batch of scenes at a time, so that a
      // streamed dataset (`source`) holds one batch in memory. Workers take a batch's scenes in turn
      // and write into their own slot (the failure of the earliest scene is the one reported,
      // whatever `threads`); sums are added in scene order, so results do not depend on the batch.
      std::vector<const Scene*> batch;
      std::vector<Scene> owned;
      const auto run_batch = [&] {
        for (std::size_t f = 0; f < fractions.size(); ++f) {
          std::vector<std::vector<CaseResult>> per_scene(batch.size());
          detail::for_each_index(batch.size(), opts.threads, [&](std::size_t s) {
            const std::vector<std::size_t> t = targets_of(*batch[s]);
            if (!t.empty()) per_scene[s] = run_scene(*batch[s], t, scorers, opts, query, fractions[f]);
          });
          for (const auto& cases : per_scene)
            for (const CaseResult& c : cases) sums[f].add(c);
        }
        batch.clear();
        owned.clear();
      };
      if (ds.source) {
        const std::size_t size = std::max<std::size_t>(1, opts.stream_batch);
        owned.reserve(size);
        ds.source([&](Scene&& s) {
          owned.push_back(std::move(s));
          if (owned.size() == size) {
            for (const Scene& o : owned) batch.push_back(&o);
            run_batch();
          }
        });
        for (const Scene& o : owned) batch.push_back(&o);
      } else {
        for (const Scene& sc : ds.scenes) batch.push_back(&sc);
      }
      run_batch();
    } else {
      if (ds.source)
        throw Error(ErrorCode::usage, ds.name, "cases", "a streamed dataset (source) takes no explicit cases");
      // Targets per scene, in case order within each scene.
      std::vector<std::vector<std::size_t>> targets(ds.scenes.size());
      std::vector<std::pair<std::size_t, std::size_t>> order;  // (scene, position in targets[scene])
      for (std::size_t c = 0; c < ds.cases.size(); ++c) {
        const LinkCase& lc = ds.cases[c];
        const std::string field = "cases[" + std::to_string(c) + "]";
        if (lc.scene >= ds.scenes.size())
          throw Error(ErrorCode::invalid, ds.name, field + ".scene", "no scene " + std::to_string(lc.scene));
        const Scene& s = ds.scenes[lc.scene];
        if (lc.target >= s.objects.size())
          throw Error(ErrorCode::invalid, ds.name, field + ".target",
              "scene " + s.id + " has no object " + std::to_string(lc.target));
        if (s.objects[lc.target].role != Role::movable)
          throw Error(ErrorCode::invalid, ds.name, field + ".target",
              "object " + s.objects[lc.target].id + " of " + s.id + " is not movable");
        order.emplace_back(lc.scene, targets[lc.scene].size());
        targets[lc.scene].push_back(lc.target);
      }
      for (std::size_t f = 0; f < fractions.size(); ++f) {
        std::vector<std::vector<CaseResult>> per_scene(ds.scenes.size());
        detail::for_each_index(ds.scenes.size(), opts.threads, [&](std::size_t s) {
          if (!targets[s].empty())
            per_scene[s] = run_scene(ds.scenes[s], targets[s], scorers, opts, query, fractions[f]);
        });
        for (const auto& [s, k] : order) sums[f].add(per_scene[s][k]);
      }
    }
    for (std::size_t f = 0; f < fractions.size(); ++f) {
      auto emit = [&](const std::string& group, const std::vector<LinkSummary>& g) {
        for (std::size_t m = 0; m < scorers.size(); ++m)
          ev.results.push_back({ev.methods[m], ds.name, group, fractions[f], g[m]});
      };
      for (const auto& [name, g] : sums[f].groups) emit(name, g);
      if (sums[f].groups.size() != 1) emit("all", sums[f].all);
    }
  }
  return ev;
}

nlohmann::ordered_json LinkEvaluation::to_json() const {
  nlohmann::ordered_json doc;
  doc["format"] = "csg-eval-links";
  doc["version"] = 1;
  doc["threshold"] = threshold;
  doc["edge_rule"] = io::edge_rule_to_json(edges);
  doc["methods"] = methods;
  if (!known_fractions.empty()) doc["known_fractions"] = known_fractions;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const LinkGroupResult& r : results) {
    nlohmann::ordered_json row;
    row["method"] = r.method;
    row["dataset"] = r.dataset;
    row["group"] = r.group;
    if (!known_fractions.empty()) row["known"] = r.known;
    const nlohmann::ordered_json summary = r.summary.to_json();
    for (const auto& [k, v] : summary.items()) row[k] = v;
    rows.push_back(std::move(row));
  }
  doc["results"] = std::move(rows);
  return doc;
}

std::string LinkEvaluation::to_markdown() const {
  std::ostringstream out;
  const bool with_known = !known_fractions.empty();
  out << "| dataset | group | " << (with_known ? "known | " : "")
      << "method | graphs | recall@0.5 | precision | F1 | AUROC | top-1 | top-3 | MAP | Brier | ECE |\n"
      << "|---|---|" << (with_known ? "---:|" : "") << "---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  const auto num = [](double v) {
    if (std::isnan(v)) return std::string("–");
    char b[16];
    std::snprintf(b, sizeof b, "%.3f", v);
    return std::string(b);
  };
  for (const LinkGroupResult& r : results) {
    const LinkSummary& s = r.summary;
    out << "| " << table_cell(r.dataset) << " | " << table_cell(r.group) << " | ";
    if (with_known) out << num(r.known).substr(0, 4) << " | ";
    out << table_cell(r.method) << " | " << s.graphs << " | " << fmt(s.recall) << " | " << fmt(s.precision) << " | "
        << fmt(s.f1) << " | " << fmt(s.auroc) << " | " << fmt(s.top1) << " | " << fmt(s.top3) << " | " << fmt(s.ap)
        << " | " << num(s.calibration.brier()) << " | " << num(s.calibration.ece()) << " |\n";
  }
  return out.str();
}

void check_disjoint(const std::vector<Scene>& train, const std::vector<LinkDataset>& tests, const std::string& field) {
  for (const LinkDataset& ds : tests)
    for (const Scene& t : ds.scenes)
      for (const Scene& s : train)
        if (s.id == t.id && s.source == t.source)
          throw Error(
              ErrorCode::usage, s.id, field, "scene is in both the training set and test set '" + ds.name + "'");
}

TimedScorer::TimedScorer(std::unique_ptr<ItemScorer> inner) : inner_(std::move(inner)) {
  if (!inner_) throw Error(ErrorCode::usage, "", "scorer", "no scorer to time");
}

std::vector<double> TimedScorer::score(const Scene& scene, const SceneGraph& graph, const TargetQuery& t) const {
  const auto t0 = std::chrono::steady_clock::now();
  auto r = inner_->score(scene, graph, t);
  add(t0, 1);
  return r;
}

std::vector<std::vector<double>> TimedScorer::score_many(
    const Scene& scene, const SceneGraph& graph, const std::vector<TargetQuery>& targets) const {
  const auto t0 = std::chrono::steady_clock::now();
  auto r = inner_->score_many(scene, graph, targets);
  add(t0, targets.size());
  return r;
}

void TimedScorer::add(std::chrono::steady_clock::time_point t0, std::size_t n) const {
  ns_ += static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count());
  graphs_ += n;
}

std::string TimedScorer::report() const {
  char line[200];
  std::snprintf(line, sizeof line, "%s: %zu graphs scored in %.3f s (%.1f us per graph, summed over threads)",
      name().c_str(), graphs(), seconds(), graphs() ? 1e6 * seconds() / static_cast<double>(graphs()) : 0.0);
  return line;
}

}  // namespace csg::eval
