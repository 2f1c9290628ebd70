#include "csg/model/features.hpp"

#include "count_reader.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <shared_mutex>

#include "csg/error.hpp"
#include "csg/io/json.hpp"
#include "csg/room_kind.hpp"
#include "csg/text/tokenize.hpp"

namespace csg::model {

const char* to_string(FeatureMode m) noexcept {
  return m == FeatureMode::commonsense ? "commonsense" : "category_only";
}
bool parse_feature_mode(std::string_view s, FeatureMode& out) noexcept {
  if (s == "commonsense") {
    out = FeatureMode::commonsense;
    return true;
  }
  if (s == "category_only" || s == "category-only" || s == "no-commonsense") {
    out = FeatureMode::category_only;
    return true;
  }
  return false;
}
const char* to_string(EdgeNumeric m) noexcept { return m == EdgeNumeric::none ? "none" : "geometry"; }
bool parse_edge_numeric(std::string_view s, EdgeNumeric& out) noexcept {
  if (s == "none") {
    out = EdgeNumeric::none;
    return true;
  }
  if (s == "geometry") {
    out = EdgeNumeric::geometry;
    return true;
  }
  return false;
}

const char* to_string(NodeAttributes a) noexcept {
  switch (a) {
    case NodeAttributes::map: return "map";
    case NodeAttributes::map_rooms: return "map_rooms";
    case NodeAttributes::none: break;
  }
  return "none";
}
bool parse_node_attributes(std::string_view s, NodeAttributes& out) noexcept {
  for (NodeAttributes a : {NodeAttributes::none, NodeAttributes::map, NodeAttributes::map_rooms})
    if (s == to_string(a)) {
      out = a;
      return true;
    }
  return false;
}
int attribute_count(NodeAttributes a) noexcept {
  switch (a) {
    case NodeAttributes::map: return kMapAttributes;
    case NodeAttributes::map_rooms: return 7 + static_cast<int>(room_kinds().size());
    case NodeAttributes::none: break;
  }
  return 0;
}

const char* to_string(KnowledgeMatch k) noexcept { return k == KnowledgeMatch::lists ? "lists" : "none"; }
bool parse_knowledge_match(std::string_view s, KnowledgeMatch& out) noexcept {
  if (s == "none" || s == "lists") {
    out = s == "lists" ? KnowledgeMatch::lists : KnowledgeMatch::none;
    return true;
  }
  return false;
}

nlohmann::ordered_json FeatureOptions::to_json() const {
  nlohmann::ordered_json j;
  j["mode"] = to_string(mode);
  j["edge_numeric"] = to_string(numeric);
  j["text_scale"] = text_scale;
  j["attributes"] = to_string(attributes);
  if (!attribute_mean.empty()) j["attribute_mean"] = attribute_mean;
  if (!attribute_scale.empty()) j["attribute_scale"] = attribute_scale;
  if (priors) j["priors"] = priors->to_json();
  if (knowledge != KnowledgeMatch::none) j["knowledge_match"] = to_string(knowledge);
  if (known_nodes) j["known_nodes"] = true;
  return j;
}

FeatureOptions FeatureOptions::from_json(
    const nlohmann::json& j, const std::string& file, detail::PriorCountsReader* read) {
  FeatureOptions o;
  if (!j.is_object()) throw Error(ErrorCode::parse, file, "features", "expected an object");
  auto text_field = [&](const char* key, auto parse, auto& out) {
    auto it = j.find(key);
    if (it == j.end()) throw Error(ErrorCode::parse, file, std::string("features.") + key, "missing");
    if (!it->is_string()) throw Error(ErrorCode::parse, file, std::string("features.") + key, "expected a string");
    if (!parse(it->template get<std::string>(), out))
      throw Error(ErrorCode::invalid, file, std::string("features.") + key,
          "unknown value '" + it->template get<std::string>() + "'");
  };
  text_field(
      "mode", [](const std::string& s, FeatureMode& m) { return parse_feature_mode(s, m); }, o.mode);
  text_field(
      "edge_numeric", [](const std::string& s, EdgeNumeric& m) { return parse_edge_numeric(s, m); }, o.numeric);
  if (auto it = j.find("text_scale"); it != j.end()) {
    if (!it->is_number() || !std::isfinite(it->get<double>()) || it->get<double>() <= 0 || it->get<double>() > 1e4)
      throw Error(ErrorCode::invalid, file, "features.text_scale", "expected a number in (0, 1e4]");
    o.text_scale = it->get<float>();
  }
  if (j.contains("attributes"))
    text_field(
        "attributes", [](const std::string& s, NodeAttributes& a) { return parse_node_attributes(s, a); },
        o.attributes);
  if (j.contains("knowledge_match"))
    text_field(
        "knowledge_match", [](const std::string& s, KnowledgeMatch& k) { return parse_knowledge_match(s, k); },
        o.knowledge);
  const int na = attribute_count(o.attributes);
  auto floats = [&](const char* key, std::vector<float>& out) {
    auto it = j.find(key);
    if (it == j.end()) return;
    const std::string field = std::string("features.") + key;
    if (!it->is_array() || it->size() != static_cast<std::size_t>(na))
      throw Error(ErrorCode::invalid, file, field, "expected " + std::to_string(na) + " numbers");
    for (const auto& v : *it) {
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        throw Error(ErrorCode::invalid, file, field, "expected finite numbers");
      out.push_back(v.get<float>());
    }
  };
  floats("attribute_mean", o.attribute_mean);
  floats("attribute_scale", o.attribute_scale);
  if (o.attribute_mean.size() != o.attribute_scale.size())
    throw Error(ErrorCode::invalid, file, "features.attribute_scale", "must come with attribute_mean");
  for (const float v : o.attribute_scale)
    if (!(v > 0)) throw Error(ErrorCode::invalid, file, "features.attribute_scale", "must be > 0");
  if (auto it = j.find("known_nodes"); it != j.end()) {
    if (!it->is_boolean()) throw Error(ErrorCode::parse, file, "features.known_nodes", "expected true or false");
    o.known_nodes = it->get<bool>();
  }
  if (auto it = j.find("priors"); it != j.end())
    o.priors = std::make_shared<const PriorTables>(PriorTables::from_json(*it, file, read));
  return o;
}

FeatureOptions FeatureOptions::parse(
    std::string_view json_text, const std::string& file, const Limits& limits, nlohmann::json* document) {
  // The pair-count tables are read from the parser's events, not through a tree of them (a
  // weights file's 0.36 MB of features: csg_bench_model StartParseFeatures).
  detail::PriorCountsReader reader("priors.");
  std::optional<nlohmann::json> doc = io::parse_json_with(json_text, file, limits, reader);
  FeatureOptions f =
      doc ? from_json(*doc, file, &reader) : from_json(*(doc = io::parse_json(json_text, file, limits)), file);
  if (document) *document = std::move(*doc);
  return f;
}

namespace {
struct NodeTexts {
  std::string name, location, usage;
  bool fallback = false;
  std::string stand_in;  // the knowledge-base key that stands in for it (relation same / kind_of), or empty
};

}  // namespace

struct FeatureBuilder::Cache {
  mutable std::shared_mutex mutex;
  std::unordered_map<std::string, Eigen::VectorXf> texts;  // text -> encoding
  std::unordered_map<std::string, bool> node_fallback;     // category -> had no KB entry
  std::unordered_map<std::string, bool> pair_fallback;     // "a\x1fb" -> had no KB pair
  std::unordered_map<std::string, NodeTexts> resolved;     // item category the KB lacks -> its resolution's texts
  NodeTexts item_texts(const text::KnowledgeBase& kb, const text::Resolver* resolver, std::string_view category);
  // Records a fallback once. Most calls find the key already there: looking under the shared lock
  // first keeps the builder's threads from queueing on the writer lock for every node and pair.
  void note(std::unordered_map<std::string, bool>& map, std::string key, bool fallback) {
    {
      std::shared_lock lock(mutex);
      if (map.count(key) != 0) return;
    }
    std::unique_lock lock(mutex);
    map.emplace(std::move(key), fallback);
  }
};

FeatureBuilder::FeatureBuilder(const text::KnowledgeBase& kb, const text::SentenceEncoder& encoder, FeatureOptions opts)
    : kb_(&kb), enc_(&encoder), opts_(opts), cache_(std::make_unique<Cache>()) {}
FeatureBuilder::~FeatureBuilder() = default;

int FeatureBuilder::node_width() const noexcept {
  const int d = static_cast<int>(enc_->dim());
  return opts_.mode == FeatureMode::commonsense ? 3 * d : d;
}
int FeatureBuilder::edge_text_width() const noexcept { return 2 * static_cast<int>(enc_->dim()); }
int FeatureBuilder::edge_numeric_width() const noexcept { return opts_.numeric == EdgeNumeric::geometry ? 4 : 0; }
int FeatureBuilder::attribute_width() const noexcept {
  return attribute_count(opts_.attributes) + (opts_.known_nodes ? 1 : 0);
}
int FeatureBuilder::prior_width() const noexcept { return opts_.priors ? opts_.priors->width() : 0; }
int FeatureBuilder::knowledge_width() const noexcept {
  return opts_.knowledge == KnowledgeMatch::lists ? kKnowledgeMatchFeatures : 0;
}

model::ModelConfig FeatureBuilder::model_config(model::ModelConfig base) const {
  base.node_features = node_width();
  base.edge_text_features = edge_text_width();
  base.edge_numeric_features = edge_numeric_width();
  base.node_attributes = attribute_width();
  base.pair_priors = pair_width();
  base.knowledge_features = knowledge_width() + context_width();
  return base;
}

namespace {

// Encodings are pure functions of the text, so a shared cache keyed by text is always valid.
Eigen::VectorXf cached_encoding(std::unordered_map<std::string, Eigen::VectorXf>& texts, std::shared_mutex& mutex,
    const text::SentenceEncoder& enc, const std::string& text, float scale) {
  {
    std::shared_lock lock(mutex);
    auto it = texts.find(text);
    if (it != texts.end()) return it->second;
  }
  Eigen::VectorXf v = enc.encode(text) * scale;
  std::unique_lock lock(mutex);
  return texts.emplace(text, std::move(v)).first->second;
}

NodeTexts resolve_texts(const text::KnowledgeBase& kb, const text::Resolver* resolver, std::string_view category) {
  NodeTexts t;
  if (const auto* c = kb.find_category(category)) {
    t.name = c->key;
    t.location = c->location;
    t.usage = c->usage;
    t.stand_in = c->key;
    return t;
  }
  t.name = text::normalize_name(category);
  t.fallback = true;
  if (resolver) {
    // An item the knowledge base lacks keeps its own name and borrows what it resolves to.
    const text::Resolution r = resolver->resolve(t.name, text::ResolveRole::stationary);
    t.location = r.location.empty() ? t.name : r.location;
    t.usage = r.usage.empty() ? t.name : r.usage;
    if (r.known()) t.stand_in = r.entry->key;
    return t;
  }
  t.location = t.name;
  t.usage = t.name;
  return t;
}

}  // namespace

NodeTexts FeatureBuilder::Cache::item_texts(
    const text::KnowledgeBase& kb, const text::Resolver* resolver, std::string_view category) {
  if (!resolver || kb.find_category(category)) return resolve_texts(kb, resolver, category);
  const std::string key(category);
  {
    std::shared_lock lock(mutex);
    if (auto it = resolved.find(key); it != resolved.end()) return it->second;
  }
  NodeTexts t = resolve_texts(kb, resolver, category);
  std::unique_lock lock(mutex);
  return resolved.emplace(key, std::move(t)).first->second;
}

Eigen::RowVectorXf FeatureBuilder::target_feature(const TargetQuery& target) const {
  const int d = static_cast<int>(enc_->dim());
  Eigen::RowVectorXf row(node_width());
  auto enc = [&](const std::string& s) {
    return cached_encoding(cache_->texts, cache_->mutex, *enc_, s, opts_.text_scale);
  };
  // x_cat encodes the thing's own name; its category stands in for the rest only where it is the
  // same thing (text/query.hpp).
  const std::string name = !target.name.empty()      ? target.name
                           : target.category.empty() ? text::normalize_name(target.request)
                                                     : target.category;
  row.segment(0, d) = enc(name).transpose();
  if (opts_.mode == FeatureMode::commonsense) {
    row.segment(d, d) = enc(target.location.empty() ? name : target.location).transpose();
    row.segment(2 * d, d) = enc(target.usage.empty() ? name : target.usage).transpose();
  }
  return row;
}

std::string FeatureBuilder::category_key(std::string_view category) const {
  if (const auto* c = kb_->find_category(category)) return c->key;
  return text::normalize_name(category);
}

std::array<float, kMapAttributes> FeatureBuilder::raw_attributes(const Scene& scene, const Object& item) {
  const Vec3 c = item.box.center, sz = item.box.size;
  auto lg = [](double v, double lo) { return static_cast<float>(std::log(std::max(v, lo))); };
  std::array<float, kMapAttributes> a{};
  a[0] = lg(sz.x(), 0.01);
  a[1] = lg(sz.y(), 0.01);
  a[2] = lg(sz.z(), 0.01);
  a[3] = static_cast<float>(c.z() + sz.z() / 2);
  a[4] = static_cast<float>(c.z() - sz.z() / 2);
  a[5] = lg(sz.x() * sz.y(), 1e-4);
  a[6] = item.openable ? 1.0f : 0.0f;
  const Room* room = item.room.empty() ? nullptr : scene.find_room(item.room);
  if (!room && scene.rooms.size() == 1) room = &scene.rooms.front();
  if (room) {
    const std::string t = canonical_room_type(room->type);
    static constexpr const char* kTypes[4] = {"kitchen", "living_room", "bedroom", "bathroom"};
    for (int k = 0; k < 4; ++k)
      if (t == kTypes[k]) a[static_cast<std::size_t>(7 + k)] = 1.0f;
  }
  return a;
}

std::vector<float> FeatureBuilder::raw_attributes(const Scene& scene, const Object& item, NodeAttributes mode) {
  std::vector<float> out;
  if (mode == NodeAttributes::none) return out;
  const auto a = raw_attributes(scene, item);
  if (mode == NodeAttributes::map) return {a.begin(), a.end()};
  out.assign(a.begin(), a.begin() + 7);
  out.resize(static_cast<std::size_t>(attribute_count(mode)), 0.0f);
  const Room* room = item.room.empty() ? nullptr : scene.find_room(item.room);
  if (!room && scene.rooms.size() == 1) room = &scene.rooms.front();
  if (room)
    if (const int k = room_kind_index(room_kind(room->type)); k >= 0) out[static_cast<std::size_t>(7 + k)] = 1.0f;
  return out;
}

std::pair<std::vector<float>, std::vector<float>> FeatureBuilder::attribute_statistics(
    const std::vector<Scene>& scenes, NodeAttributes mode) {
  const auto na = static_cast<std::size_t>(attribute_count(mode));
  std::vector<double> sum(na, 0.0), sq(na, 0.0);
  double n = 0;
  for (const Scene& s : scenes)
    for (const Object& o : s.objects) {
      if (o.role != Role::stationary) continue;
      const auto a = raw_attributes(s, o, mode);
      for (std::size_t k = 0; k < na; ++k) {
        sum[k] += static_cast<double>(a[k]);
        sq[k] += static_cast<double>(a[k]) * static_cast<double>(a[k]);
      }
      n += 1;
    }
  std::vector<float> mean(na, 0.0f), scale(na, 1.0f);
  if (n > 0)
    for (std::size_t k = 0; k < mean.size(); ++k) {
      const double m = sum[k] / n;
      mean[k] = static_cast<float>(m);
      scale[k] = static_cast<float>(std::max(1e-3, std::sqrt(std::max(0.0, sq[k] / n - m * m))));
    }
  return {mean, scale};
}

Eigen::RowVectorXf FeatureBuilder::node_feature(std::string_view category) const {
  const NodeTexts t = cache_->item_texts(*kb_, resolver_, category);
  cache_->note(cache_->node_fallback, t.name, t.fallback);
  TargetQuery q;
  q.category = t.name;
  q.location = t.location;
  q.usage = t.usage;
  return target_feature(q);
}

namespace {

// The edge-table rows of one model input, deduplicated by key.
struct TableBuilder {
  std::unordered_map<std::string, std::int32_t> index;
  std::vector<Eigen::VectorXf> rows;
  template <class Make>
  std::int32_t get(const std::string& key, Make make) {
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const auto r = static_cast<std::int32_t>(rows.size());
    rows.push_back(make());
    index.emplace(key, r);
    return r;
  }
};

std::string ordered_key(const std::string& a, const std::string& b) { return a + '\x1f' + b; }
std::string unordered_key(const std::string& a, const std::string& b) {
  return a <= b ? ordered_key(a, b) : ordered_key(b, a);
}

}  // namespace

model::GraphInput FeatureBuilder::build_scene(const Scene& scene, const SceneGraph& graph) const {
  model::GraphInput in;
  if (graph.num_known() > 0 && !opts_.known_nodes)
    throw Error(ErrorCode::invalid, scene.id, "graph",
        "has known movable nodes, but these features have no node-type input (FeatureOptions::known_nodes)");
  const auto n = static_cast<Eigen::Index>(graph.num_nodes());
  const int d = static_cast<int>(enc_->dim());
  in.node_features.resize(n, node_width());
  if (graph.num_known() > 0) in.scored = static_cast<int>(graph.num_stationary());
  const int na = attribute_width(), nm = attribute_count(opts_.attributes);
  if (na > 0) {
    in.node_attributes.resize(n, na);
    const bool standardise = opts_.attribute_mean.size() == static_cast<std::size_t>(nm);
    for (Eigen::Index i = 0; i < n; ++i) {
      const GraphNode& node = graph.nodes()[static_cast<std::size_t>(i)];
      if (node.object >= scene.objects.size())
        throw Error(ErrorCode::invalid, scene.id, "graph", "the graph was not built from this scene");
      const auto a = raw_attributes(scene, scene.objects[node.object], opts_.attributes);
      for (int k = 0; k < nm; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        in.node_attributes(i, k) = standardise ? (a[kk] - opts_.attribute_mean[kk]) / opts_.attribute_scale[kk] : a[kk];
      }
      if (opts_.known_nodes) in.node_attributes(i, nm) = node.type == NodeType::known_movable ? 1.0f : 0.0f;
    }
  }
  if (knowledge_width() > 0) {
    in.node_room_kinds.resize(static_cast<std::size_t>(n), -1);
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::size_t obj = graph.nodes()[static_cast<std::size_t>(i)].object;
      if (obj >= scene.objects.size())
        throw Error(ErrorCode::invalid, scene.id, "graph", "the graph was not built from this scene");
      const Object& item = scene.objects[obj];
      const Room* room = item.room.empty() ? nullptr : scene.find_room(item.room);
      if (!room && scene.rooms.size() == 1) room = &scene.rooms.front();
      if (room)
        in.node_room_kinds[static_cast<std::size_t>(i)] =
            static_cast<std::int16_t>(room_kind_index(room_kind(room->type)));
    }
  }
  std::vector<NodeTexts> texts;
  texts.reserve(graph.num_nodes());
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& node = graph.nodes()[static_cast<std::size_t>(i)];
    texts.push_back(cache_->item_texts(*kb_, resolver_, node.category));
    in.node_features.row(i) = node_feature(node.category);
  }
  auto enc = [&](const std::string& s) {
    return cached_encoding(cache_->texts, cache_->mutex, *enc_, s, opts_.text_scale);
  };

  TableBuilder table;
  const std::size_t e = graph.num_edges();
  in.edge_src.resize(e);
  in.edge_dst.resize(e);
  in.edge_feature.resize(e);
  const int g = edge_numeric_width();
  in.edge_numeric.resize(static_cast<Eigen::Index>(e), g);
  for (std::size_t k = 0; k < e; ++k) {
    const GraphEdge& ge = graph.edges()[k];
    in.edge_src[k] = ge.src;
    in.edge_dst[k] = ge.dst;
    const NodeTexts& a = texts[static_cast<std::size_t>(ge.src)];
    const NodeTexts& b = texts[static_cast<std::size_t>(ge.dst)];
    if (opts_.mode == FeatureMode::category_only) {
      in.edge_feature[k] = table.get(ordered_key(a.name, b.name), [&] {
        Eigen::VectorXf v(2 * d);
        v << enc(a.name), enc(b.name);
        return v;
      });
    } else {
      in.edge_feature[k] = table.get(unordered_key(a.name, b.name), [&] {
        Eigen::VectorXf v(2 * d);
        const auto* p = kb_->find_pair(a.name, b.name);
        if (p) {
          v << enc(p->geometric), enc(p->functional);
        } else {
          // Fallback (docs/knowledge-format.md): the pair's placement and use are approximated by
          // the mean of the two categories' location and usage encodings.
          v << 0.5f * (enc(a.location) + enc(b.location)), 0.5f * (enc(a.usage) + enc(b.usage));
        }
        cache_->note(cache_->pair_fallback, unordered_key(a.name, b.name), p == nullptr);
        return v;
      });
    }
    if (g == 4) {
      float on = 0, inside = 0;
      switch (ge.relation) {
        case EdgeRelation::on: on = 1; break;
        case EdgeRelation::supports: on = -1; break;
        case EdgeRelation::in: inside = 1; break;
        case EdgeRelation::contains: inside = -1; break;
        case EdgeRelation::none: break;
      }
      in.edge_numeric.row(static_cast<Eigen::Index>(k)) << ge.distance, ge.dz, on, inside;
    }
  }
  in.edge_table.resize(static_cast<Eigen::Index>(table.rows.size()), edge_text_width());
  for (std::size_t r = 0; r < table.rows.size(); ++r)
    in.edge_table.row(static_cast<Eigen::Index>(r)) = table.rows[r].transpose();
  return in;
}

model::TargetInput FeatureBuilder::add_target(const SceneGraph& graph, const TargetQuery& target,
    model::GraphInput& scene, std::span<const CooccurrenceTable* const> exclude) const {
  const int d = static_cast<int>(enc_->dim());
  auto enc = [&](const std::string& s) {
    return cached_encoding(cache_->texts, cache_->mutex, *enc_, s, opts_.text_scale);
  };
  model::TargetInput out;
  out.features = target_feature(target);
  const std::string tname = target.category.empty() ? text::normalize_name(target.request) : target.category;
  const std::string tloc = target.location.empty() ? tname : target.location;
  const std::string tuse = target.usage.empty() ? tname : target.usage;

  std::unordered_map<std::string, std::int32_t> rows;  // item category -> new table row
  std::vector<Eigen::VectorXf> extra;
  out.edge_feature.resize(graph.num_nodes());
  const int P = prior_width(), K = knowledge_width(), C = context_width();
  out.pair_priors.resize(static_cast<Eigen::Index>(P + K + C > 0 ? graph.num_nodes() : 0), P + K + C);
  if (C > 0) out.pair_priors.rightCols(C).setZero();
  std::vector<float> prior_row(static_cast<std::size_t>(P));
  const auto base = static_cast<std::int32_t>(scene.edge_table.rows());
  std::unordered_map<std::string, std::array<float, kKnowledgeMatchFeatures>> matches;  // category + room -> features
  // The prior tables' back-off: the target's key, then the broader categories a target that a
  // category stands in for is a kind of (docs/method.md §2.3).
  std::vector<std::string> prior_keys{tname};
  if (P > 0 && target.relation != text::CategoryRelation::near && target.relation != text::CategoryRelation::none)
    for (auto& up : kb_->kinds_of(tname)) prior_keys.push_back(std::move(up));
  for (std::size_t i = 0; i < graph.num_nodes(); ++i) {
    const NodeTexts item = cache_->item_texts(*kb_, resolver_, graph.nodes()[i].category);
    auto it = rows.find(item.name);
    if (it == rows.end()) {
      Eigen::VectorXf v(2 * d);
      if (opts_.mode == FeatureMode::category_only) {
        v << enc(tname), enc(item.name);
      } else if (const auto* p = kb_->find_pair(tname, item.name)) {
        v << enc(p->geometric), enc(p->functional);
      } else {
        v << 0.5f * (enc(tloc) + enc(item.location)), 0.5f * (enc(tuse) + enc(item.usage));
        cache_->note(cache_->pair_fallback, unordered_key(tname, item.name), true);
      }
      it = rows.emplace(item.name, base + static_cast<std::int32_t>(extra.size())).first;
      extra.push_back(std::move(v));
    }
    out.edge_feature[i] = it->second;
    if (P > 0) {
      opts_.priors->features(prior_keys, item.name, prior_row, exclude);
      for (int c = 0; c < P; ++c)
        out.pair_priors(static_cast<Eigen::Index>(i), c) = prior_row[static_cast<std::size_t>(c)];
    }
    if (K > 0) {
      const int rk = i < scene.node_room_kinds.size() ? scene.node_room_kinds[i] : -1;
      const std::string_view room = rk >= 0 ? room_kinds()[static_cast<std::size_t>(rk)] : std::string_view();
      const std::string key = graph.nodes()[i].category + '\x1f' + std::string(room);
      auto m = matches.find(key);
      if (m == matches.end()) m = matches.emplace(key, knowledge_match(target, graph.nodes()[i].category, room)).first;
      for (int c = 0; c < K; ++c)
        out.pair_priors(static_cast<Eigen::Index>(i), P + c) = m->second[static_cast<std::size_t>(c)];
    }
  }
  if (C > 0 && graph.num_known() > 0) {
    // What the known movable objects linked to each item say of the target (kContextFeatures).
    auto unit = [&](const std::string& s) {
      return cached_encoding(cache_->texts, cache_->mutex, *enc_, "\x02" + s, 1.0f);
    };
    const std::string own = !target.name.empty() ? target.name : tname;
    const Eigen::VectorXf t_unit = unit(own);
    const bool same_ok =
        target.relation == text::CategoryRelation::same || target.relation == text::CategoryRelation::kind_of;
    const std::size_t S = graph.num_stationary();
    std::vector<float> sim(graph.num_nodes(), 0.0f), same(graph.num_nodes(), 0.0f);
    for (std::size_t j = S; j < graph.num_nodes(); ++j) {
      const NodeTexts kt = cache_->item_texts(*kb_, resolver_, graph.nodes()[j].category);
      const Eigen::VectorXf u = unit(kt.name);
      sim[j] = u.size() == t_unit.size() ? std::max(0.0f, u.dot(t_unit)) : 0.0f;
      same[j] = (kt.name == own || (same_ok && kt.name == tname)) ? 1.0f : 0.0f;
    }
    std::vector<int> count(S, 0);
    for (const GraphEdge& ge : graph.edges()) {
      const auto j = static_cast<std::size_t>(ge.src), i = static_cast<std::size_t>(ge.dst);
      if (j < S || i >= S) continue;  // known movable -> stationary item
      const auto r = static_cast<Eigen::Index>(i);
      out.pair_priors(r, P + K) = std::max(out.pair_priors(r, P + K), sim[j]);
      out.pair_priors(r, P + K + 1) = std::max(out.pair_priors(r, P + K + 1), same[j]);
      ++count[i];
    }
    for (std::size_t i = 0; i < S; ++i)
      out.pair_priors(static_cast<Eigen::Index>(i), P + K + 2) = std::log1p(static_cast<float>(count[i]));
  }
  const Eigen::Index old_rows = scene.edge_table.rows();
  scene.edge_table.conservativeResize(old_rows + static_cast<Eigen::Index>(extra.size()), edge_text_width());
  for (std::size_t r = 0; r < extra.size(); ++r)
    scene.edge_table.row(old_rows + static_cast<Eigen::Index>(r)) = extra[r].transpose();
  return out;
}

model::GraphInput FeatureBuilder::build(const Scene& scene, const SceneGraph& graph, const TargetQuery& target,
    std::span<const CooccurrenceTable* const> exclude) const {
  model::GraphInput in = build_scene(scene, graph);
  model::TargetInput t = add_target(graph, target, in, exclude);
  in.target_features = std::move(t.features);
  in.target_edge_feature = std::move(t.edge_feature);
  in.pair_priors = std::move(t.pair_priors);
  return in;
}

std::array<float, kKnowledgeMatchFeatures> FeatureBuilder::knowledge_match(
    const TargetQuery& target, std::string_view item_category, std::string_view room) const {
  std::array<float, kKnowledgeMatchFeatures> f{};
  // The item's category and what it is a kind of ("bottom cabinet": bottom cabinet, cabinet, ...).
  const NodeTexts item = cache_->item_texts(*kb_, resolver_, item_category);
  std::vector<std::string> chain;
  if (!item.stand_in.empty()) {
    chain.push_back(item.stand_in);
    for (auto& up : kb_->kinds_of(item.stand_in)) chain.push_back(std::move(up));
  }
  auto unit = [&](const std::string& s) {
    return cached_encoding(cache_->texts, cache_->mutex, *enc_, "\x02" + s, 1.0f);  // unit length, own cache keys
  };
  const Eigen::VectorXf item_name = unit(item.name);
  const auto in_chain = [&](const std::string& k) { return std::find(chain.begin(), chain.end(), k) != chain.end(); };
  for (const WeightedName& r : target.receptacles) {
    const float w = r.weight;
    if (!chain.empty() && r.name == chain.front()) {
      f[0] = std::max(f[0], w);
    } else if (in_chain(r.name)) {
      f[1] = std::max(f[1], w);
    } else if (!chain.empty()) {
      // A common broader category: the named receptacle is a kind of the item, or both are kinds
      // of one thing ("kitchen cabinet" named, a "bottom cabinet" in the scene).
      bool related = false;
      for (const std::string& up : kb_->kinds_of(r.name)) related = related || in_chain(up);
      if (related) f[2] = std::max(f[2], w);
    }
    const Eigen::VectorXf rn = unit(r.name);
    const float cos = item_name.size() == rn.size() ? item_name.dot(rn) : 0.0f;
    f[3] = std::max(f[3], w * std::max(0.0f, cos));
  }
  if (!room.empty())
    for (const WeightedName& r : target.rooms)
      if (r.name == room) f[4] = std::max(f[4], r.weight);
  f[5] = std::max({f[0], f[1], f[2]}) * f[4];
  return f;
}

model::TargetInput FeatureBuilder::blur(model::TargetInput t, const SceneGraph& graph, const TargetQuery& target,
    std::span<const CooccurrenceTable* const> exclude) const {
  const int d = static_cast<int>(enc_->dim());
  if (t.features.size() >= d) t.features.head(d).setZero();
  const int P = prior_width();
  if (P > 0 && t.pair_priors.cols() >= P) {
    // What a category the tables never saw gets: the back-off to the broader categories of a
    // target whose category stands in for it, else the features of no counts at all.
    std::vector<std::string> keys{"\x01"};
    const std::string tname = target.category.empty() ? text::normalize_name(target.request) : target.category;
    if (target.relation != text::CategoryRelation::near && target.relation != text::CategoryRelation::none)
      for (auto& up : kb_->kinds_of(tname)) keys.push_back(std::move(up));
    std::vector<float> row(static_cast<std::size_t>(P));
    for (std::size_t i = 0; i < graph.num_nodes() && static_cast<Eigen::Index>(i) < t.pair_priors.rows(); ++i) {
      opts_.priors->features(keys, cache_->item_texts(*kb_, resolver_, graph.nodes()[i].category).name, row, exclude);
      for (int c = 0; c < P; ++c) t.pair_priors(static_cast<Eigen::Index>(i), c) = row[static_cast<std::size_t>(c)];
    }
  }
  return t;
}

FeatureStats FeatureBuilder::stats() const {
  std::shared_lock lock(cache_->mutex);
  FeatureStats s;
  s.nodes = cache_->node_fallback.size();
  for (const auto& [k, f] : cache_->node_fallback) s.nodes_fallback += f ? 1 : 0;
  s.pairs = cache_->pair_fallback.size();
  for (const auto& [k, f] : cache_->pair_fallback) s.pairs_fallback += f ? 1 : 0;
  return s;
}

}  // namespace csg::model
