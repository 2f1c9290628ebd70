#include "csg/eval/orr.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <unordered_map>

#include "checks.hpp"
#include "csg/error.hpp"
#include "csg/graph.hpp"
#include "csg/io/housekeep.hpp"
#include "parallel.hpp"

namespace csg::eval {

// ---- the votes file ---------------------------------------------------------------------------

OrmVotes OrmVotes::load(const std::string& path, const Limits& limits) {
  return from_json(io::read_json_file(path, limits), path, limits);
}

OrmVotes OrmVotes::from_json(const io::json& doc, const std::string& file, const Limits& limits) {
  const io::JsonField top(doc, file, "", &limits);
  if (!top.is_object()) top.expected("an object (Housekeep's ORM votes)");
  OrmVotes v;
  const io::JsonField ann = top["annotators"];
  const long long a = ann.integer();
  if (a < 1 || a > 1'000'000) ann.fail(ErrorCode::invalid, "the number of annotators must be in 1..1000000");
  v.annotators = static_cast<int>(a);
  const io::JsonField rr = top["room_receptacles"];
  const std::size_t n = rr.array_size(limits.max_objects);
  if (n == 0) rr.fail(ErrorCode::invalid, "lists no room|receptacle pair");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < n; ++i) {
    const io::JsonField f = rr.at(i);
    std::string pair = f.string();
    const auto bar = pair.find('|');
    if (bar == std::string::npos || bar == 0 || bar + 1 == pair.size() || pair.find('|', bar + 1) != std::string::npos)
      f.fail(ErrorCode::invalid, "'" + pair + "' is not room|receptacle");
    if (!seen.insert(pair).second) f.fail(ErrorCode::invalid, "'" + pair + "' is listed twice");
    v.room_receptacles.push_back(std::move(pair));
  }
  const io::JsonField objs = top["objects"];
  if (!objs.is_object()) objs.expected("an object (object name -> its votes)");
  for (auto it = doc["objects"].begin(); it != doc["objects"].end(); ++it) {
    const io::JsonField o = objs[it.key()];
    if (!o.is_object()) o.expected("an object {split, correct, misplaced}");
    ObjectVotes ov;
    ov.name = it.key();
    if (ov.name.empty()) o.fail(ErrorCode::invalid, "object name is empty");
    const io::JsonField sp = o["split"];
    ov.split = sp.string();
    if (ov.split.empty()) sp.fail(ErrorCode::invalid, "split is empty");
    for (auto [key, out] : {std::pair{"correct", &ov.correct}, std::pair{"misplaced", &ov.misplaced}}) {
      const io::JsonField list = o[key];
      const std::size_t m = list.array_size(limits.max_objects);
      if (m != n)
        list.fail(ErrorCode::invalid,
            "has " + std::to_string(m) + " counts; room_receptacles has " + std::to_string(n) + " pairs");
      for (std::size_t k = 0; k < m; ++k) {
        const io::JsonField c = list.at(k);
        const long long x = c.integer();
        if (x < 0 || x > v.annotators)
          c.fail(ErrorCode::invalid,
              "count " + std::to_string(x) + " is not in [0, " + std::to_string(v.annotators) + "] (annotators)");
        out->push_back(static_cast<int>(x));
      }
    }
    for (std::size_t k = 0; k < n; ++k)
      if (ov.correct[k] + ov.misplaced[k] > v.annotators)
        o["misplaced"].at(k).fail(
            ErrorCode::invalid, "correct + misplaced = " + std::to_string(ov.correct[k] + ov.misplaced[k]) +
                                    " exceeds the " + std::to_string(v.annotators) + " annotators");
    if (v.objects.size() >= limits.max_objects)
      o.fail(ErrorCode::limit, "more than " + std::to_string(limits.max_objects) + " objects");
    v.objects.push_back(std::move(ov));
  }
  return v;
}

std::vector<std::string> OrmVotes::room_types() const {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const std::string& p : room_receptacles) {
    std::string room = p.substr(0, p.find('|'));
    if (seen.insert(room).second) out.push_back(std::move(room));
  }
  return out;
}

std::vector<std::pair<std::string, std::size_t>> OrmVotes::receptacles_of(const std::string& room_type) const {
  std::vector<std::pair<std::string, std::size_t>> out;
  for (std::size_t i = 0; i < room_receptacles.size(); ++i) {
    const std::string& p = room_receptacles[i];
    const auto bar = p.find('|');
    if (p.compare(0, bar, room_type) == 0 && bar == room_type.size()) out.emplace_back(p.substr(bar + 1), i);
  }
  return out;
}

std::vector<std::string> OrmVotes::splits() const {
  std::set<std::string> s;
  for (const ObjectVotes& o : objects) s.insert(o.split);
  return {s.begin(), s.end()};
}

// ---- the synthetic scenes ---------------------------------------------------------------------

Vec3 orr_item_size(std::string_view category) {
  // Typical sizes (m) of the receptacle categories of Housekeep's room_recep.txt.
  static const std::unordered_map<std::string_view, Vec3> kSizes = {
      {"basket", {0.4, 0.4, 0.4}},
      {"bathtub", {1.7, 0.75, 0.55}},
      {"bed", {2.0, 1.6, 0.6}},
      {"bottom_cabinet", {0.8, 0.6, 0.9}},
      {"carpet", {2.0, 1.4, 0.02}},
      {"chair", {0.5, 0.5, 0.9}},
      {"chest", {0.9, 0.5, 0.9}},
      {"coffee_machine", {0.3, 0.4, 0.4}},
      {"coffee_table", {1.0, 0.6, 0.45}},
      {"console_table", {1.2, 0.4, 0.8}},
      {"cooktop", {0.6, 0.5, 0.9}},
      {"counter", {1.5, 0.6, 0.9}},
      {"dishwasher", {0.6, 0.6, 0.85}},
      {"dryer", {0.6, 0.6, 0.85}},
      {"fridge", {0.8, 0.75, 1.8}},
      {"loudspeaker", {0.3, 0.3, 1.0}},
      {"microwave", {0.5, 0.4, 0.3}},
      {"office_chair", {0.6, 0.6, 1.0}},
      {"oven", {0.6, 0.6, 0.9}},
      {"piano", {1.5, 0.6, 1.2}},
      {"shelf", {0.8, 0.35, 1.8}},
      {"sink", {0.6, 0.5, 0.9}},
      {"sofa", {2.0, 0.9, 0.85}},
      {"sofa_chair", {0.9, 0.9, 0.9}},
      {"speaker_system", {0.5, 0.4, 0.6}},
      {"stool", {0.4, 0.4, 0.6}},
      {"stove", {0.75, 0.65, 0.9}},
      {"table", {1.2, 0.8, 0.75}},
      {"toilet", {0.4, 0.7, 0.8}},
      {"top_cabinet", {0.8, 0.35, 0.7}},
      {"treadmill", {1.8, 0.8, 1.4}},
      {"washer", {0.6, 0.6, 0.85}},
  };
  const auto it = kSizes.find(category);
  return it == kSizes.end() ? Vec3(0.6, 0.6, 0.6) : it->second;
}

Scene orr_scene(const std::string& room_type, const std::vector<std::string>& receptacles) {
  Scene s;
  s.id = "orr/" + room_type;
  s.source = "orr";
  const std::size_t n = receptacles.size();
  std::size_t cols = 1;
  while (cols * cols < n) ++cols;
  const std::size_t rows = n == 0 ? 1 : (n + cols - 1) / cols;
  const double w = kOrrSpacing * static_cast<double>(cols), d = kOrrSpacing * static_cast<double>(rows);
  s.rooms.push_back({room_type, room_type, {{0.0, 0.0}, {w, 0.0}, {w, d}, {0.0, d}}});
  for (std::size_t k = 0; k < n; ++k) {
    Object o;
    o.id = receptacles[k];
    o.category = receptacles[k];
    o.role = Role::stationary;
    o.room = room_type;
    const Vec3 size = orr_item_size(o.category);
    const double bottom = o.category == "top_cabinet" ? 1.4 : 0.0;  // hangs on the wall
    o.box.center = Vec3(kOrrSpacing * (0.5 + static_cast<double>(k % cols)),
        kOrrSpacing * (0.5 + static_cast<double>(k / cols)), bottom + 0.5 * size.z());
    o.box.size = size;
    o.position = o.box.center;
    o.openable = io::housekeep_closed_storage(o.category);
    s.objects.push_back(std::move(o));
  }
  s.reindex();
  validate(s, s.id);
  return s;
}

// ---- the evaluation ---------------------------------------------------------------------------

const OrrGroupResult* OrrEvaluation::find(const std::string& method, const std::string& group) const {
  for (const OrrGroupResult& r : results)
    if (r.method == method && r.group == group) return &r;
  return nullptr;
}

OrrEvaluation evaluate_orr(
    const OrmVotes& votes, const std::vector<const ItemScorer*>& scorers, const OrrOptions& opts) {
  OrrEvaluation ev;
  ev.methods = detail::method_names(scorers, kRandomMethod);
  if (opts.votes_threshold < 1 || opts.votes_threshold > votes.annotators)
    throw Error(ErrorCode::usage, "", "votes_threshold",
        std::to_string(opts.votes_threshold) + " is not in 1.." + std::to_string(votes.annotators) + " (annotators)");
  std::vector<const OrmVotes::ObjectVotes*> objects;
  for (const OrmVotes::ObjectVotes& o : votes.objects)
    if (opts.split == "all" || o.split == opts.split) objects.push_back(&o);
  if (objects.empty()) {
    std::string have;
    for (const std::string& s : votes.splits()) have += (have.empty() ? "" : ", ") + s;
    throw Error(ErrorCode::usage, "", "split",
        "no object of split '" + opts.split + "' (the votes have: " + have + ", or all)");
  }
  ev.split = opts.split;
  ev.votes_threshold = opts.votes_threshold;
  ev.annotators = votes.annotators;
  ev.objects = objects.size();
  ev.room_types = votes.room_types();
  const QueryFn query = opts.query ? opts.query : QueryFn(plain_query);

  // One synthetic scene per room type; its objects scored in one call per method.
  std::vector<std::vector<RankingSummary>> per_room(ev.room_types.size());
  detail::for_each_index(ev.room_types.size(), opts.threads, [&](std::size_t r) {
    const auto receps = votes.receptacles_of(ev.room_types[r]);
    std::vector<std::string> names;
    for (const auto& [name, index] : receps) names.push_back(name);
    const Scene scene = orr_scene(ev.room_types[r], names);
    const SceneGraph graph = build_graph(scene, opts.edges, opts.limits);
    // Every object of the scene is a stationary item: object k = receptacle k.
    std::vector<TargetQuery> queries;
    std::vector<std::vector<std::uint8_t>> truth;
    for (const OrmVotes::ObjectVotes* o : objects) {
      Object target;
      target.id = o->name;
      target.category = o->name;
      target.role = Role::movable;
      target.room = ev.room_types[r];
      queries.push_back(query(scene, target));
      std::vector<std::uint8_t> gt(graph.num_nodes());
      for (std::size_t k = 0; k < gt.size(); ++k)
        gt[k] = o->correct[receps[graph.nodes()[k].object].second] >= opts.votes_threshold ? 1 : 0;
      truth.push_back(std::move(gt));
    }
    std::vector<RankingSummary>& sums = per_room[r];
    sums.resize(scorers.size());
    for (std::size_t m = 0; m < scorers.size(); ++m) {
      const std::vector<std::vector<double>> scores = detail::checked_scores(
          *scorers[m], scene, graph, queries, [&](std::size_t c) { return scene.id + "/" + objects[c]->name; });
      for (std::size_t c = 0; c < objects.size(); ++c) {
        const std::vector<double>& p = scores[c];
        sums[m].add(ranking_metrics(p, truth[c]));
      }
    }
  });
  std::vector<RankingSummary> all(scorers.size());
  auto emit = [&](const std::string& group, const std::vector<RankingSummary>& sums) {
    for (std::size_t m = 0; m < scorers.size(); ++m) ev.results.push_back({ev.methods[m], group, sums[m]});
    ev.results.push_back({kRandomMethod, group, sums.front().as_random()});
  };
  for (std::size_t r = 0; r < ev.room_types.size(); ++r) {
    emit(ev.room_types[r], per_room[r]);
    for (std::size_t m = 0; m < scorers.size(); ++m) all[m].merge(per_room[r][m]);
  }
  emit("all", all);
  return ev;
}

nlohmann::ordered_json OrrEvaluation::to_json() const {
  nlohmann::ordered_json doc;
  doc["format"] = "csg-eval-orr";
  doc["version"] = 1;
  doc["split"] = split;
  doc["votes_threshold"] = votes_threshold;
  doc["annotators"] = annotators;
  doc["objects"] = objects;
  doc["room_types"] = room_types;
  doc["methods"] = methods;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const OrrGroupResult& r : results) {
    const nlohmann::ordered_json s = r.summary.to_json();
    nlohmann::ordered_json row;
    row["method"] = r.method;
    row["group"] = r.group;
    row["pairs"] = s["cases"];
    row["pairs_without_correct"] = s["skipped"];
    row["map"] = s["ap"];
    row["top1"] = s["top1"];
    row["top3"] = s["top3"];
    row["receptacles_per_pair"] = s["items_per_case"];
    row["correct_per_pair"] = s["relevant_per_case"];
    rows.push_back(std::move(row));
  }
  doc["results"] = std::move(rows);
  return doc;
}

std::string OrrEvaluation::to_markdown() const {
  const auto num = [](const MetricMean& m) {
    if (m.count == 0) return std::string("–");
    char b[16];
    std::snprintf(b, sizeof b, "%.3f", m.mean());
    return std::string(b);
  };
  std::ostringstream out;
  out << "| split | method | objects | pairs | mAP | top-1 | top-3 |\n|---|---|---:|---:|---:|---:|---:|\n";
  for (const OrrGroupResult& r : results) {
    if (r.group != "all") continue;
    out << "| " << split << " | " << r.method << " | " << objects << " | " << r.summary.cases << " | "
        << num(r.summary.ap) << " | " << num(r.summary.top1) << " | " << num(r.summary.top3) << " |\n";
  }
  return out.str();
}

}  // namespace csg::eval
