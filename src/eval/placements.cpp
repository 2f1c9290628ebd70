#include "csg/eval/placements.hpp"
#include "csg/io/graph_json.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "checks.hpp"
#include "csg/error.hpp"
#include "csg/graph.hpp"
#include "csg/io/json.hpp"
#include "csg/text/tokenize.hpp"
#include "parallel.hpp"

namespace csg::eval {

void RankingSummary::add(const RankingMetrics& m) noexcept {
  if (m.relevant == 0) {
    ++skipped;
    return;
  }
  ++cases;
  items += m.items;
  relevant += m.relevant;
  top1.add(m.top1);
  top3.add(m.top3);
  ap.add(m.ap);
  random_top1.add(m.random_top1);
  random_top3.add(m.random_top3);
  random_ap.add(m.random_ap);
}

void RankingSummary::merge(const RankingSummary& o) noexcept {
  cases += o.cases;
  items += o.items;
  relevant += o.relevant;
  skipped += o.skipped;
  for (auto [a, b] : {std::pair{&top1, &o.top1}, std::pair{&top3, &o.top3}, std::pair{&ap, &o.ap},
           std::pair{&random_top1, &o.random_top1}, std::pair{&random_top3, &o.random_top3},
           std::pair{&random_ap, &o.random_ap}}) {
    a->sum += b->sum;
    a->count += b->count;
  }
}

RankingSummary RankingSummary::as_random() const {
  RankingSummary r = *this;
  r.top1 = random_top1;
  r.top3 = random_top3;
  r.ap = random_ap;
  return r;
}

nlohmann::ordered_json RankingSummary::to_json() const {
  auto value = [](const MetricMean& m) -> nlohmann::ordered_json {
    if (m.count == 0) return nullptr;
    return m.mean();
  };
  auto per_case = [&](std::size_t total) -> nlohmann::ordered_json {
    if (cases == 0) return nullptr;
    return static_cast<double>(total) / static_cast<double>(cases);
  };
  nlohmann::ordered_json j;
  j["cases"] = cases;
  j["top1"] = value(top1);
  j["top3"] = value(top3);
  j["ap"] = value(ap);
  j["items_per_case"] = per_case(items);
  j["relevant_per_case"] = per_case(relevant);
  j["skipped"] = skipped;
  return j;
}

namespace {

std::string case_name(const Scene& s, const Object& o) { return s.id + "/" + o.id; }

/// One case's group and its metrics per method.
struct CaseResult {
  std::string group;
  std::vector<RankingMetrics> metrics;
};

std::vector<CaseResult> run_scene(const Scene& scene, const std::vector<std::size_t>& targets,
    const std::vector<const ItemScorer*>& scorers, const PlacementEvalOptions& opts, const QueryFn& query) {
  const SceneGraph graph = build_graph(scene, opts.edges, opts.limits);
  std::unordered_map<std::string, std::size_t> node_of;  // object id -> node
  for (std::size_t k = 0; k < graph.num_nodes(); ++k) node_of.emplace(graph.nodes()[k].id, k);
  std::vector<TargetQuery> queries;
  std::vector<std::vector<std::uint8_t>> truth;
  for (const std::size_t t : targets) {
    const Object& o = scene.objects[t];
    queries.push_back(query(scene, o));
    std::vector<std::uint8_t> gt(graph.num_nodes(), 0);
    for (const std::string& a : o.acceptable) {
      const auto it = node_of.find(a);
      if (it == node_of.end())
        throw Error(ErrorCode::invalid, scene.id, case_name(scene, o) + ".acceptable",
            "'" + a + "' is not a stationary item of the scene");
      gt[it->second] = 1;
    }
    truth.push_back(std::move(gt));
  }
  const std::string group = link_group(scene);
  std::vector<CaseResult> out(targets.size());
  for (CaseResult& c : out) {
    c.group = group;
    c.metrics.resize(scorers.size());
  }
  for (std::size_t m = 0; m < scorers.size(); ++m) {
    const std::vector<std::vector<double>> scores = detail::checked_scores(
        *scorers[m], scene, graph, queries, [&](std::size_t c) { return case_name(scene, scene.objects[targets[c]]); });
    for (std::size_t c = 0; c < targets.size(); ++c) {
      const std::vector<double>& p = scores[c];
      out[c].metrics[m] = ranking_metrics(p, truth[c]);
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

std::string per_object(std::size_t total, std::size_t cases) {
  if (cases == 0) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", static_cast<double>(total) / static_cast<double>(cases));
  return buf;
}

}  // namespace

std::vector<std::size_t> placement_targets(const Scene& scene, const std::vector<std::string>& categories) {
  std::set<std::string> wanted;
  for (const std::string& c : categories) wanted.insert(text::normalize_name(c));
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    if (o.role != Role::movable || o.acceptable.empty()) continue;
    if (!wanted.empty() && !wanted.count(text::normalize_name(o.category))) continue;
    out.push_back(i);
  }
  return out;
}

const PlacementGroupResult* PlacementEvaluation::find(
    const std::string& method, const std::string& dataset, const std::string& group) const {
  for (const PlacementGroupResult& r : results)
    if (r.method == method && r.dataset == dataset && r.group == group) return &r;
  return nullptr;
}

PlacementEvaluation evaluate_placements(const std::vector<LinkDataset>& datasets,
    const std::vector<const ItemScorer*>& scorers, const PlacementEvalOptions& opts) {
  PlacementEvaluation ev;
  ev.methods = detail::method_names(scorers, kRandomMethod);
  ev.edges = opts.edges;
  ev.categories = opts.categories;
  const QueryFn query = opts.query ? opts.query : QueryFn(plain_query);
  for (const LinkDataset& ds : datasets) {
    if (!ds.cases.empty())
      throw Error(ErrorCode::usage, ds.name, "cases",
          "the placement evaluation chooses its own cases (objects with acceptable items); leave cases empty");
    std::vector<std::vector<std::size_t>> targets(ds.scenes.size());
    for (std::size_t s = 0; s < ds.scenes.size(); ++s) targets[s] = placement_targets(ds.scenes[s], opts.categories);
    std::vector<std::vector<CaseResult>> per_scene(ds.scenes.size());
    detail::for_each_index(ds.scenes.size(), opts.threads, [&](std::size_t s) {
      if (!targets[s].empty()) per_scene[s] = run_scene(ds.scenes[s], targets[s], scorers, opts, query);
    });
    std::map<std::string, std::vector<RankingSummary>> groups;
    std::vector<RankingSummary> all(scorers.size());
    for (const std::vector<CaseResult>& scene_cases : per_scene)
      for (const CaseResult& c : scene_cases) {
        auto& g = groups[c.group];
        if (g.empty()) g.resize(scorers.size());
        for (std::size_t m = 0; m < scorers.size(); ++m) {
          g[m].add(c.metrics[m]);
          all[m].add(c.metrics[m]);
        }
      }
    auto emit = [&](const std::string& group, const std::vector<RankingSummary>& sums) {
      for (std::size_t m = 0; m < scorers.size(); ++m) ev.results.push_back({ev.methods[m], ds.name, group, sums[m]});
      ev.results.push_back({kRandomMethod, ds.name, group, sums.front().as_random()});
    };
    for (const auto& [name, sums] : groups) emit(name, sums);
    if (groups.size() != 1) emit("all", all);
  }
  return ev;
}

nlohmann::ordered_json PlacementEvaluation::to_json() const {
  nlohmann::ordered_json doc;
  doc["format"] = "csg-eval-placements";
  doc["version"] = 1;
  doc["edge_rule"] = io::edge_rule_to_json(edges);
  doc["methods"] = methods;
  doc["categories"] = categories;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const PlacementGroupResult& r : results) {
    nlohmann::ordered_json row;
    row["method"] = r.method;
    row["dataset"] = r.dataset;
    row["group"] = r.group;
    const nlohmann::ordered_json summary = r.summary.to_json();
    row["objects"] = summary["cases"];
    for (const char* k : {"top1", "top3", "ap", "items_per_case", "relevant_per_case"}) row[k] = summary[k];
    rows.push_back(std::move(row));
  }
  doc["results"] = std::move(rows);
  return doc;
}

std::string PlacementEvaluation::to_markdown() const {
  std::ostringstream out;
  out << "| dataset | group | method | objects | top-1 | top-3 | AP | items / object | acceptable / object |\n"
      << "|---|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const PlacementGroupResult& r : results) {
    const RankingSummary& s = r.summary;
    out << "| " << r.dataset << " | " << r.group << " | " << r.method << " | " << s.cases << " | " << fmt(s.top1)
        << " | " << fmt(s.top3) << " | " << fmt(s.ap) << " | " << per_object(s.items, s.cases) << " | "
        << per_object(s.relevant, s.cases) << " |\n";
  }
  return out.str();
}

std::vector<std::string> load_category_list(const std::string& path, const Limits& limits) {
  const std::string text = io::read_file(path, limits);
  io::check_utf8(text, path);
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto last = line.find_last_not_of(" \t\r");
    out.push_back(line.substr(first, last - first + 1));
  }
  if (out.empty()) throw Error(ErrorCode::invalid, path, "", "lists no category name (one name per line)");
  return out;
}

}  // namespace csg::eval
