#include "csg/model/cooccurrence.hpp"
#include "csg/io/graph_json.hpp"

#include "count_reader.hpp"

#include <algorithm>
#include <initializer_list>
#include <limits>

#include <nlohmann/json.hpp>

#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/json.hpp"
#include "csg/text/tokenize.hpp"
#include "csg/words.hpp"

namespace csg::model {

namespace {

using text::normalize_name;

double rate(const PairCount& c) noexcept {
  return c.total == 0 ? 0.0 : static_cast<double>(c.linked) / static_cast<double>(c.total);
}

std::uint64_t count_field(const io::JsonField& f) {
  const long long v = f.integer();
  if (v < 0) f.fail(ErrorCode::invalid, "a count must be >= 0, got " + std::to_string(v));
  return static_cast<std::uint64_t>(v);
}

/// `[linked, total]` with linked <= total.
PairCount pair_field(const io::JsonField& f) {
  if (!f.is_array() || f.array_size() != 2) f.expected("an array [linked, total]");
  PairCount c{count_field(f.at(0)), count_field(f.at(1))};
  if (c.linked > c.total)
    f.fail(ErrorCode::invalid, "linked " + std::to_string(c.linked) + " exceeds total " + std::to_string(c.total));
  return c;
}

nlohmann::ordered_json pair_json(const PairCount& c) { return nlohmann::ordered_json::array({c.linked, c.total}); }

void add_to(PairCount& c, bool linked) noexcept {
  ++c.total;
  if (linked) ++c.linked;
}

void reject_unknown(const io::JsonField& f, std::initializer_list<std::string_view> allowed) {
  for (const auto& [key, value] : f.raw().items()) {
    bool ok = false;
    for (const std::string_view a : allowed) ok = ok || key == a;
    if (!ok) f[key].fail(ErrorCode::parse, "unknown field");
  }
}

}  // namespace

const char* to_string(Unseen u) noexcept { return u == Unseen::zero ? "zero" : "marginal"; }

bool parse_unseen(std::string_view s, Unseen& out) noexcept {
  if (s == "marginal")
    out = Unseen::marginal;
  else if (s == "zero")
    out = Unseen::zero;
  else
    return false;
  return true;
}

// --- CooccurrenceTable ---------------------------------------------------------------------------

void CooccurrenceTable::add(std::string_view target_category, std::string_view item_category, bool linked) {
  TargetCounts& t = targets_[normalize_name(target_category)];
  add_to(t.all, linked);
  add_to(t.items[normalize_name(item_category)], linked);
  add_to(overall_, linked);
}

void CooccurrenceTable::add_scene(const Scene& scene, const EdgeRuleOptions& opts, const Limits& limits) {
  const SceneGraph graph = build_graph(scene, opts, limits);
  add_scene(scene, graph, opts, [](std::string_view c) { return normalize_name(c); });
}

void CooccurrenceTable::add_scene(const Scene& scene, const SceneGraph& graph, const EdgeRuleOptions& opts,
    const std::function<std::string(std::string_view)>& key,
    const std::function<bool(std::string_view)>& count_target) {
  std::vector<std::string> items;
  items.reserve(graph.num_nodes());
  for (const GraphNode& n : graph.nodes()) items.push_back(key(n.category));
  for (const TargetLinks& gt : ground_truth_all(scene, graph, opts)) {
    const std::string tk = key(scene.objects[gt.target].category);
    if (count_target && !count_target(tk)) continue;
    TargetCounts& t = targets_[tk];
    for (std::size_t i = 0; i < items.size(); ++i) {
      const bool linked = gt.reasons[i] != kReasonNone;
      add_to(t.all, linked);
      add_to(t.items[items[i]], linked);
      add_to(overall_, linked);
    }
  }
  ++scenes_;
  rule_ = opts;
}

const TargetCounts* CooccurrenceTable::find_target(const std::string& normalized) const {
  const auto it = targets_.find(normalized);
  return it == targets_.end() ? nullptr : &it->second;
}

const PairCount* CooccurrenceTable::find_pair(const std::string& target, const std::string& item) const {
  const TargetCounts* t = find_target(target);
  if (!t) return nullptr;
  const auto it = t->items.find(item);
  return it == t->items.end() ? nullptr : &it->second;
}

void CooccurrenceTable::merge(const CooccurrenceTable& other) {
  for (const auto& [name, o] : other.targets_) {
    TargetCounts& t = targets_[name];
    t.all.linked += o.all.linked;
    t.all.total += o.all.total;
    for (const auto& [item, c] : o.items) {
      PairCount& p = t.items[item];
      p.linked += c.linked;
      p.total += c.total;
    }
  }
  overall_.linked += other.overall_.linked;
  overall_.total += other.overall_.total;
  scenes_ += other.scenes_;
}

double CooccurrenceTable::probability(
    std::string_view target_category, std::string_view item_category, Unseen unseen) const {
  const auto t = targets_.find(normalize_name(target_category));
  if (t == targets_.end()) return unseen == Unseen::marginal ? rate(overall_) : 0.0;
  const auto i = t->second.items.find(normalize_name(item_category));
  if (i == t->second.items.end() || i->second.total == 0) return unseen == Unseen::marginal ? rate(t->second.all) : 0.0;
  return rate(i->second);
}

std::string CooccurrenceTable::to_json() const {
  nlohmann::ordered_json doc;
  doc["format"] = kCooccurrenceFormat;
  doc["version"] = kCooccurrenceVersion;
  doc["edge_rule"] = io::edge_rule_to_json(rule_);
  doc["scenes"] = scenes_;
  doc["overall"] = pair_json(overall_);
  nlohmann::ordered_json targets = nlohmann::ordered_json::object();
  for (const auto& [name, t] : targets_) {
    nlohmann::ordered_json items = nlohmann::ordered_json::object();
    for (const auto& [item, c] : t.items) items[item] = pair_json(c);
    targets[name] = {{"all", pair_json(t.all)}, {"items", std::move(items)}};
  }
  doc["targets"] = std::move(targets);
  return doc.dump(1) + "\n";
}

void CooccurrenceTable::save(const std::string& path) const { io::write_file_atomic(path, to_json()); }

CooccurrenceTable CooccurrenceTable::load(const std::string& path, const Limits& limits) {
  return parse(io::read_file(path, limits), path, limits);
}

CooccurrenceTable CooccurrenceTable::parse(std::string_view json_text, const std::string& file, const Limits& limits) {
  detail::TargetCountsReader reader;
  if (auto doc = io::parse_json_with(json_text, file, limits, reader)) return from_json(*doc, file, limits, &reader);
  return from_json(io::parse_json(json_text, file, limits), file, limits);
}

// --- detail::TargetCountsReader ------------------------------------------------------------------

namespace detail {

bool TargetCountsReader::start_object(std::size_t) {
  switch (state_) {
    case State::begin: state_ = State::targets; return true;
    case State::target_value:
      current_ = {};
      item_sum_ = {};
      have_all_ = have_items_ = false;
      state_ = State::target;
      return true;
    case State::items_value: state_ = State::items; return true;
    default: return false;
  }
}

bool TargetCountsReader::key(string_t& k) {
  switch (state_) {
    case State::targets:
      // Keys in increasing order, as this library writes them: no repeat, and each insertion
      // lands at the end of the map. Any other order is read through the tree.
      if (k.empty() || (!targets_.empty() && k <= targets_.rbegin()->first) || !is_words(k)) return false;
      name_ = std::move(k);
      state_ = State::target_value;
      return true;
    case State::target:
      if (k == "all" && !have_all_) {
        have_all_ = true;
        state_ = State::all_value;
        return true;
      }
      if (k == "items" && !have_items_) {
        have_items_ = true;
        state_ = State::items_value;
        return true;
      }
      return false;
    case State::items:
      if (k.empty() || (!current_.items.empty() && k <= current_.items.rbegin()->first) || !is_words(k)) return false;
      item_ = std::move(k);
      state_ = State::item_value;
      return true;
    default: return false;
  }
}

bool TargetCountsReader::start_array(std::size_t) {
  if (state_ != State::all_value && state_ != State::item_value) return false;
  pair_of_ = state_;
  state_ = State::linked;
  return true;
}

bool TargetCountsReader::number_unsigned(number_unsigned_t v) {
  if (state_ == State::linked) {
    pair_.linked = v;
    state_ = State::total;
    return true;
  }
  if (state_ == State::total) {
    pair_.total = v;
    state_ = State::pair_end;
    return true;
  }
  return false;
}

bool TargetCountsReader::end_array() {
  if (state_ != State::pair_end || pair_.linked > pair_.total ||
      pair_.total > static_cast<std::uint64_t>(std::numeric_limits<long long>::max()))
    return false;
  if (pair_of_ == State::all_value) {
    current_.all = pair_;
    state_ = State::target;
  } else {
    current_.items.emplace_hint(current_.items.end(), std::move(item_), pair_);
    item_sum_.linked += pair_.linked;
    item_sum_.total += pair_.total;
    state_ = State::items;
  }
  return true;
}

bool TargetCountsReader::end_object() {
  switch (state_) {
    case State::items: state_ = State::target; return true;
    case State::target:
      if (!have_all_ || !have_items_ || item_sum_.linked != current_.all.linked ||
          item_sum_.total != current_.all.total)
        return false;
      targets_.emplace_hint(targets_.end(), std::move(name_), std::move(current_));
      state_ = State::targets;
      return true;
    case State::targets: state_ = State::done; return true;
    default: return false;
  }
}

}  // namespace detail

namespace {

/// `[linked, total]` as two JSON unsigned integers with linked <= total: the form every file
/// this library writes has. Anything else goes through pair_field(), which accepts the other
/// spellings of a count (5.0) and names the field when it is wrong.
bool plain_pair(const io::json& j, PairCount& out) noexcept {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number_unsigned() || !j[1].is_number_unsigned()) return false;
  out = {j[0].get<std::uint64_t>(), j[1].get<std::uint64_t>()};
  return out.linked <= out.total && out.total <= static_cast<std::uint64_t>(std::numeric_limits<long long>::max());
}

}  // namespace

CooccurrenceTable CooccurrenceTable::from_json(
    const nlohmann::json& doc, const std::string& file, const Limits& limits, detail::TargetCountsReader* read) {
  const io::JsonField root(doc, file, "", &limits);
  if (!root.is_object()) root.expected("an object");
  if (!root.has("format")) throw Error(ErrorCode::version, file, "format", "missing: not a csg-cooccurrence file");
  if (root["format"].string() != kCooccurrenceFormat)
    root["format"].fail(ErrorCode::version, "not a csg-cooccurrence file (expected \"format\": \"csg-cooccurrence\")");
  const long long version = root["version"].integer();
  if (version != kCooccurrenceVersion)
    root["version"].fail(ErrorCode::version, "csg-cooccurrence version " + std::to_string(version) +
                                                 " is not supported; this libcsg reads version " +
                                                 std::to_string(kCooccurrenceVersion));
  reject_unknown(root, {"format", "version", "edge_rule", "scenes", "overall", "targets"});

  CooccurrenceTable t;
  if (const auto rule = root.find("edge_rule")) {
    if (!rule->is_object()) rule->expected("an object");
    reject_unknown(*rule, {"d_thre", "metric", "nearest_fallback"});
    if (const auto d = rule->find("d_thre")) {
      t.rule_.d_thre = d->number();
      if (t.rule_.d_thre < 0) d->fail(ErrorCode::invalid, "must be >= 0");
    }
    if (const auto m = rule->find("metric"))
      if (!parse_distance_metric(m->string(), t.rule_.metric)) m->fail(ErrorCode::invalid, "unknown distance metric");
    if (const auto n = rule->find("nearest_fallback")) t.rule_.nearest_fallback = n->boolean();
  }
  if (const auto s = root.find("scenes")) t.scenes_ = static_cast<std::size_t>(count_field(*s));

  // The tables in a weights file hold tens of thousands of pairs: the loop reads the JSON values
  // directly and builds a JsonField (with its path) only to report a problem.
  const io::JsonField targets = root["targets"];
  if (!targets.is_object()) targets.expected("an object");
  PairCount sum;
  if (read && read->done()) {  // read from the parser's events, checked there (count_reader.hpp)
    t.targets_ = read->release();
    for (const auto& entry : t.targets_) {
      sum.linked += entry.second.all.linked;
      sum.total += entry.second.all.total;
    }
  }
  for (const auto& entry : targets.raw().items()) {
    const std::string& name = entry.key();  // not a structured binding: clang 14 cannot capture those
    const io::json& value = entry.value();
    auto tf = [&] { return targets[name]; };
    if (name.empty() || !is_words(name))
      tf().fail(ErrorCode::invalid, "a target category must be a normalised name (\"" + normalize_name(name) + "\")");
    if (!value.is_object()) tf().expected("an object");
    const auto all = value.find("all"), items_at = value.find("items");
    if (value.size() != 2 || all == value.end() || items_at == value.end()) {
      reject_unknown(tf(), {"all", "items"});
      (void)tf()["all"], (void)tf()["items"];  // names the missing one
    }
    TargetCounts tc;
    if (!plain_pair(*all, tc.all)) tc.all = pair_field(tf()["all"]);
    const io::json& items = *items_at;
    if (!items.is_object()) tf()["items"].expected("an object");
    PairCount item_sum;
    for (const auto& [item, c] : items.items()) {
      if (item.empty() || !is_words(item))
        tf()["items"][item].fail(
            ErrorCode::invalid, "an item category must be a normalised name (\"" + normalize_name(item) + "\")");
      PairCount pc;
      if (!plain_pair(c, pc)) pc = pair_field(tf()["items"][item]);
      item_sum.linked += pc.linked;
      item_sum.total += pc.total;
      tc.items.emplace_hint(tc.items.end(), item, pc);  // a JSON object iterates in key order
    }
    // The marginal rate must be the rate over the listed items, or a hand-edited file would
    // silently score unseen pairs with a rate no training set produced.
    if (item_sum.linked != tc.all.linked || item_sum.total != tc.all.total)
      tf()["all"].fail(ErrorCode::invalid, "[" + std::to_string(tc.all.linked) + ", " + std::to_string(tc.all.total) +
                                               "] is not the sum of the items' counts [" +
                                               std::to_string(item_sum.linked) + ", " + std::to_string(item_sum.total) +
                                               "]");
    sum.linked += tc.all.linked;
    sum.total += tc.all.total;
    t.targets_.emplace_hint(t.targets_.end(), name, std::move(tc));
  }
  t.overall_ = pair_field(root["overall"]);
  if (t.overall_.linked != sum.linked || t.overall_.total != sum.total)
    root["overall"].fail(ErrorCode::invalid, "is not the sum of the targets' counts [" + std::to_string(sum.linked) +
                                                 ", " + std::to_string(sum.total) + "]");
  return t;
}

// --- ReceptaclePrior -----------------------------------------------------------------------------

void ReceptaclePrior::add(std::string_view receptacle, std::string_view object, std::uint64_t count) {
  Entry& e = objects_[normalize_name(object)];
  std::uint64_t& c = e.receptacles[normalize_name(receptacle)];
  c += count;
  e.max_count = std::max(e.max_count, c);
}

ReceptaclePrior ReceptaclePrior::load(const std::string& path, const Limits& limits) {
  return parse(io::read_file(path, limits), path, limits);
}

ReceptaclePrior ReceptaclePrior::parse(std::string_view json_text, const std::string& file, const Limits& limits) {
  const io::json doc = io::parse_json(json_text, file);
  const io::JsonField root(doc, file, "", &limits);
  if (!root.is_object()) root.expected("an object {receptacle type: {object type: {count, p}}}");
  ReceptaclePrior prior;
  for (const auto& [rec, objects] : root.raw().items()) {
    const io::JsonField rf = root[rec];
    if (normalize_name(rec).empty()) rf.fail(ErrorCode::invalid, "a receptacle type needs a name");
    if (!rf.is_object()) rf.expected("an object {object type: {count, p}}");
    for (const auto& [obj, entry] : rf.raw().items()) {
      const io::JsonField of = rf[obj];
      if (normalize_name(obj).empty()) of.fail(ErrorCode::invalid, "an object type needs a name");
      if (!of.is_object()) of.expected("an object {count, p}");
      const std::uint64_t count = count_field(of["count"]);
      // A listed pair with count 0 would be "listed" yet never seen; treat it as not listed.
      if (count > 0) prior.add(rec, obj, count);
    }
  }
  return prior;
}

double ReceptaclePrior::probability(std::string_view target_category, std::string_view item_category) const {
  const auto o = objects_.find(normalize_name(target_category));
  if (o == objects_.end()) return 0.0;
  const auto r = o->second.receptacles.find(normalize_name(item_category));
  if (r == o->second.receptacles.end()) return 0.0;
  return 0.5 + 0.5 * static_cast<double>(r->second) / static_cast<double>(o->second.max_count);
}

}  // namespace csg::model
