#include "csg/text/knowledge.hpp"

#include <algorithm>

#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/files.hpp"
#include "csg/io/json.hpp"
#include "csg/room_kind.hpp"
#include "csg/text/tokenize.hpp"
#include "csg/words.hpp"

namespace csg::text {

namespace {

using io::JsonField;

std::string text_field(const JsonField& f) {
  std::string s = f.string();
  if (s.find_first_not_of(" \t\r\n") == std::string::npos) f.fail(ErrorCode::invalid, "text is empty");
  return s;
}

void reject_unknown(const JsonField& f, std::initializer_list<std::string_view> known) {
  for (const auto& [k, v] : f.raw().items()) {
    if (std::find(known.begin(), known.end(), k) == known.end()) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + std::string(n);
      throw Error(
          ErrorCode::parse, f.file(), f.path().empty() ? k : f.path() + "." + k, "unknown field (known: " + list + ")");
    }
  }
}

std::string normalised_or_fail(
    const std::string& name, const std::string& file, const std::string& field, const char* what) {
  if (!name.empty() && is_words(name)) return name;
  const std::string n = normalize_name(name);
  if (n.empty()) throw Error(ErrorCode::invalid, file, field, std::string(what) + " is empty");
  if (n != name)
    throw Error(ErrorCode::invalid, file, field,
        std::string(what) + " \"" + name + "\" is not a normalised name; write \"" + n + "\"");
  return n;
}

}  // namespace

bool is_sense_name(std::string_view s) noexcept {
  const std::size_t dot = s.rfind(".n.");
  if (dot == std::string_view::npos || dot == 0 || dot + 3 >= s.size()) return false;
  for (char c : s.substr(dot + 3))
    if (c < '0' || c > '9') return false;
  for (char c : s.substr(0, dot))
    if (c == ' ' || (c >= 'A' && c <= 'Z') || static_cast<unsigned char>(c) < 0x20) return false;
  return true;
}

const char* to_string(CategoryRole r) noexcept {
  switch (r) {
    case CategoryRole::movable: return "movable";
    case CategoryRole::stationary: return "stationary";
    case CategoryRole::both: break;
  }
  return "both";
}

bool parse_category_role(std::string_view s, CategoryRole& out) noexcept {
  if (s == "both")
    out = CategoryRole::both;
  else if (s == "movable")
    out = CategoryRole::movable;
  else if (s == "stationary")
    out = CategoryRole::stationary;
  else
    return false;
  return true;
}

std::string KnowledgeBase::pair_key(const std::string& a, const std::string& b) {
  return a <= b ? a + '\n' + b : b + '\n' + a;
}

KnowledgeBase KnowledgeBase::parse(
    std::string_view json_text, const std::string& file, const Limits& limits, Reader reader) {
  if (reader != Reader::tree)
    if (std::optional<KnowledgeBase> kb = parse_fast(json_text, file, limits)) return std::move(*kb);
  if (reader == Reader::fast)
    throw Error(ErrorCode::parse, file, "",
        io::has_fast_json()
            ? "not of the form the fast reader reads (Reader::tree or automatic name what differs, if anything is "
              "wrong)"
            : "this build has no fast reader (CMake CSG_WITH_SIMDJSON=OFF): Reader::tree reads every document");
  return parse_tree(json_text, file, limits);
}

KnowledgeBase KnowledgeBase::parse_tree(std::string_view json_text, const std::string& file, const Limits& limits) {
  // A knowledge file is edited by hand: "mug" twice would otherwise lose an entry without a word.
  const io::json doc = io::parse_json(json_text, file, limits, io::DuplicateKeys::reject);
  const JsonField root(doc, file, "", &limits);
  if (!root.is_object()) root.expected("an object (a csg-knowledge document)");
  if (!root.has("format"))
    throw Error(ErrorCode::version, file, "format",
        "missing: not a csg-knowledge file (expected \"format\": \"csg-knowledge\")");
  const JsonField fmt = root["format"];
  if (!fmt.raw().is_string() || fmt.raw().get<std::string>() != kKnowledgeFormat)
    fmt.fail(ErrorCode::version, "not a csg-knowledge file (expected \"format\": \"csg-knowledge\")");
  const long long version = root["version"].integer();
  if (version < kKnowledgeMinVersion || version > kKnowledgeVersion)
    root["version"].fail(ErrorCode::version,
        "csg-knowledge version " + std::to_string(version) + " is not supported; this libcsg reads versions " +
            std::to_string(kKnowledgeMinVersion) + " to " + std::to_string(kKnowledgeVersion) +
            " (upgrade libcsg or convert the file)");
  reject_unknown(root, {"format", "version", "provenance", "categories", "pairs"});

  KnowledgeBase kb;
  kb.source_ = file;
  if (auto p = root.find("provenance")) kb.provenance_ = p->string();
  if (auto cats = root.find("categories")) {
    if (!cats->is_object()) cats->expected("an object");
    if (cats->raw().size() > limits.max_objects)
      cats->fail(ErrorCode::limit, "more than " + std::to_string(limits.max_objects) + " categories");
    for (const auto& [key, value] : cats->raw().items()) {
      const JsonField c = (*cats)[key];
      if (!c.is_object()) c.expected("an object with location and usage");
      if (version >= 2)
        reject_unknown(c, {"aliases", "role", "wordnet", "location", "usage", "rooms", "receptacles", "kind_of"});
      else
        reject_unknown(c, {"aliases", "role", "wordnet", "location", "usage"});
      CategoryKnowledge ck;
      ck.key = key;
      if (auto al = c.find("aliases")) {
        const std::size_t n = al->array_size(10'000);
        for (std::size_t i = 0; i < n; ++i) ck.aliases.push_back(al->at(i).string());
      }
      if (auto r = c.find("role")) {
        CategoryRole role{};
        if (!r->raw().is_string()) r->expected("a string (movable, stationary or both)");
        if (!parse_category_role(r->raw().get<std::string>(), role))
          r->fail(ErrorCode::invalid,
              "unknown role '" + r->raw().get<std::string>().substr(0, 40) + "' (known: movable, stationary, both)");
        ck.role = role;
      }
      if (auto w = c.find("wordnet")) {
        const std::size_t n = w->array_size(100);
        ck.wordnet.emplace();
        for (std::size_t i = 0; i < n; ++i) {
          std::string sense = w->at(i).string();
          if (!is_sense_name(sense))
            w->at(i).fail(ErrorCode::invalid,
                "\"" + sense.substr(0, 60) + "\" is not a WordNet noun sense; write lemma.n.NN, e.g. \"mouse.n.04\"");
          ck.wordnet->push_back(std::move(sense));
        }
      }
      ck.location = text_field(c["location"]);
      ck.usage = text_field(c["usage"]);
      if (auto rs = c.find("rooms")) {
        const std::size_t n = rs->array_size(room_kinds().size());
        for (std::size_t i = 0; i < n; ++i) {
          std::string r = rs->at(i).string();
          if (room_kind_index(r) < 0) {
            std::string known;
            for (std::string_view k : room_kinds()) known += (known.empty() ? "" : ", ") + std::string(k);
            rs->at(i).fail(ErrorCode::invalid, "\"" + r.substr(0, 40) + "\" is not a room kind (known: " + known + ")");
          }
          if (std::find(ck.rooms.begin(), ck.rooms.end(), r) != ck.rooms.end())
            rs->at(i).fail(ErrorCode::invalid, "room kind \"" + r + "\" is listed twice");
          ck.rooms.push_back(std::move(r));
        }
      }
      if (auto rs = c.find("receptacles")) {
        const std::size_t n = rs->array_size(100);
        for (std::size_t i = 0; i < n; ++i) {
          std::string r = normalised_or_fail(rs->at(i).string(), file, rs->at(i).path(), "receptacle");
          if (std::find(ck.receptacles.begin(), ck.receptacles.end(), r) != ck.receptacles.end())
            rs->at(i).fail(ErrorCode::invalid, "receptacle \"" + r + "\" is listed twice");
          ck.receptacles.push_back(std::move(r));
        }
      }
      if (auto k = c.find("kind_of")) ck.kind_of = normalised_or_fail(k->string(), file, k->path(), "kind_of");
      kb.add_category_at(std::move(ck), MergePolicy::error, file, c.path());
    }
  }
  if (auto pairs = root.find("pairs")) {
    const std::size_t n = pairs->array_size(limits.max_edges);
    for (std::size_t i = 0; i < n; ++i) {
      const JsonField p = pairs->at(i);
      if (!p.is_object()) p.expected("an object with a, b, geometric and functional");
      reject_unknown(p, {"a", "b", "geometric", "functional"});
      PairKnowledge pk;
      pk.a = p["a"].string();
      pk.b = p["b"].string();
      pk.geometric = text_field(p["geometric"]);
      pk.functional = text_field(p["functional"]);
      kb.add_pair_at(std::move(pk), MergePolicy::error, file, p.path());
    }
  }
  return kb;
}

KnowledgeBase KnowledgeBase::load_one(const std::string& path, const Limits& limits) {
  const io::FileView view(path, limits);
  if (std::optional<KnowledgeBase> kb = parse_fast(view.bytes(), path, limits, view.readable())) return std::move(*kb);
  return parse_tree(view.bytes(), path, limits);
}

KnowledgeBase KnowledgeBase::load(const std::string& path, const Limits& limits) {
  KnowledgeBase kb = load_one(path, limits);
  kb.relink();
  kb.validate();
  return kb;
}

KnowledgeBase KnowledgeBase::load(const std::vector<std::string>& paths, MergePolicy policy, const Limits& limits) {
  KnowledgeBase kb;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    KnowledgeBase next = load_one(paths[i], limits);
    if (i == 0)
      kb = std::move(next);  // merging into nothing is taking it whole
    else
      kb.merge(std::move(next), policy);
  }
  kb.relink();
  kb.validate();
  return kb;
}

void KnowledgeBase::add_category(CategoryKnowledge c, MergePolicy policy) {
  c.key = normalize_name(c.key);
  for (auto& a : c.aliases) a = normalize_name(a);
  const std::string field = "categories." + c.key;
  add_category_at(std::move(c), policy, source_, field);
}

void KnowledgeBase::add_pair(PairKnowledge p, MergePolicy policy) {
  p.a = normalize_name(p.a);
  p.b = normalize_name(p.b);
  add_pair_at(std::move(p), policy, source_, "pairs[" + std::to_string(pairs_.size()) + "]");
}

void KnowledgeBase::add_category_at(
    CategoryKnowledge c, MergePolicy policy, const std::string& file, const std::string& field) {
  normalised_or_fail(c.key, file, field, "category key");
  std::vector<std::string> aliases;
  for (std::size_t i = 0; i < c.aliases.size(); ++i) {
    if (c.aliases[i].empty() || !is_words(c.aliases[i]))
      normalised_or_fail(c.aliases[i], file, field + ".aliases[" + std::to_string(i) + "]", "alias");
    if (c.aliases[i] == c.key || std::find(aliases.begin(), aliases.end(), c.aliases[i]) != aliases.end())
      continue;  // repeating a name of the same category is harmless
    aliases.push_back(c.aliases[i]);
  }
  c.aliases = std::move(aliases);

  std::optional<std::size_t> replace;
  if (auto it = names_.find(c.key); it != names_.end()) {
    const CategoryKnowledge& old = categories_[it->second];
    if (old.key != c.key)
      throw Error(
          ErrorCode::invalid, file, field, "key \"" + c.key + "\" is already an alias of category \"" + old.key + "\"");
    if (policy == MergePolicy::keep) return;
    if (policy == MergePolicy::error)
      throw Error(ErrorCode::invalid, file, field,
          "duplicate category \"" + c.key + "\" (also in " + (source_.empty() ? "an earlier file" : source_) +
              "); remove one of them");
    replace = it->second;
  }
  for (std::size_t i = 0; i < c.aliases.size(); ++i) {
    const auto it = names_.find(c.aliases[i]);
    if (it != names_.end() && (!replace || it->second != *replace))
      throw Error(ErrorCode::invalid, file, field + ".aliases[" + std::to_string(i) + "]",
          "alias \"" + c.aliases[i] + "\" is already a name of category \"" + categories_[it->second].key + "\"");
  }
  if (replace) {
    for (const auto& a : categories_[*replace].aliases) names_.erase(a);
    for (const auto& a : c.aliases) names_[a] = *replace;
    categories_[*replace] = std::move(c);
    return;
  }
  const std::size_t idx = categories_.size();
  names_[c.key] = idx;
  for (const auto& a : c.aliases) names_[a] = idx;
  categories_.push_back(std::move(c));
}

void KnowledgeBase::add_pair_at(
    PairKnowledge p, MergePolicy policy, const std::string& file, const std::string& field) {
  normalised_or_fail(p.a, file, field + ".a", "category name");
  normalised_or_fail(p.b, file, field + ".b", "category name");
  if (auto k = resolve(p.a)) p.a = *k;
  if (auto k = resolve(p.b)) p.b = *k;
  const std::string key = pair_key(p.a, p.b);
  if (auto it = pair_index_.find(key); it != pair_index_.end()) {
    if (policy == MergePolicy::keep) return;
    if (policy == MergePolicy::error)
      throw Error(ErrorCode::invalid, file, field,
          "duplicate pair (" + p.a + ", " + p.b + "): pairs are unordered, (a, b) is also (b, a)");
    pairs_[it->second] = std::move(p);
    return;
  }
  pair_index_[key] = pairs_.size();
  pairs_.push_back(std::move(p));
}

void KnowledgeBase::merge(const KnowledgeBase& other, MergePolicy policy) {
  for (const auto& c : other.categories_) add_category_at(c, policy, other.source_, "categories." + c.key);
  for (std::size_t i = 0; i < other.pairs_.size(); ++i)
    add_pair_at(other.pairs_[i], policy, other.source_, "pairs[" + std::to_string(i) + "]");
  if (provenance_.empty()) provenance_ = other.provenance_;
  if (!other.source_.empty()) source_ += (source_.empty() ? "" : ", ") + other.source_;
}

void KnowledgeBase::merge(KnowledgeBase&& other, MergePolicy policy) {
  for (CategoryKnowledge& c : other.categories_) {
    const std::string field = "categories." + c.key;
    add_category_at(std::move(c), policy, other.source_, field);
  }
  for (std::size_t i = 0; i < other.pairs_.size(); ++i)
    add_pair_at(std::move(other.pairs_[i]), policy, other.source_, "pairs[" + std::to_string(i) + "]");
  if (provenance_.empty()) provenance_ = std::move(other.provenance_);
  if (!other.source_.empty()) source_ += (source_.empty() ? "" : ", ") + other.source_;
  other = KnowledgeBase();
}

void KnowledgeBase::relink() {
  // Nothing to do when every endpoint is already a category's key (the usual case: merge()
  // resolved them against the categories read before): re-adding ~1,500 pairs is a tool's
  // start-up time.
  bool resolved = true;
  for (const PairKnowledge& p : pairs_) {
    const CategoryKnowledge* a = find_normalised(p.a);
    const CategoryKnowledge* b = find_normalised(p.b);
    if (!a || !b || a->key != p.a || b->key != p.b) {
      resolved = false;
      break;
    }
  }
  if (resolved) return;
  std::vector<PairKnowledge> old = std::move(pairs_);
  pairs_.clear();
  pair_index_.clear();
  for (std::size_t i = 0; i < old.size(); ++i)
    add_pair_at(std::move(old[i]), MergePolicy::error, source_, "pairs[" + std::to_string(i) + "]");
}

void KnowledgeBase::validate() const {
  for (const CategoryKnowledge& c : categories_) {
    const std::string field = "categories." + c.key;
    for (std::size_t i = 0; i < c.receptacles.size(); ++i)
      if (!has_category(c.receptacles[i]))
        throw Error(ErrorCode::invalid, source_, field + ".receptacles[" + std::to_string(i) + "]",
            "\"" + c.receptacles[i] + "\" is not a category of the knowledge base (add it under \"categories\")");
    if (c.kind_of.empty()) continue;
    const CategoryKnowledge* up = find_category(c.kind_of);
    if (!up)
      throw Error(ErrorCode::invalid, source_, field + ".kind_of",
          "\"" + c.kind_of + "\" is not a category of the knowledge base (add it under \"categories\")");
    // A chain that comes back is no hierarchy; the walk is bounded by the number of categories.
    for (std::size_t steps = 0; up; ++steps) {
      if (up == &c || steps > categories_.size())
        throw Error(ErrorCode::invalid, source_, field + ".kind_of",
            "the kind_of chain from \"" + c.key + "\" comes back to it");
      up = up->kind_of.empty() ? nullptr : find_category(up->kind_of);
    }
  }
  for (std::size_t i = 0; i < pairs_.size(); ++i) {
    const PairKnowledge& p = pairs_[i];
    for (const auto& [end, name] : {std::pair{"a", &p.a}, std::pair{"b", &p.b}}) {
      if (!has_category(*name))
        throw Error(ErrorCode::invalid, source_, "pairs[" + std::to_string(i) + "]." + end,
            "\"" + *name + "\" is not a category of the knowledge base (add it under \"categories\")");
    }
  }
}

std::string KnowledgeBase::to_json() const {
  io::ordered_json doc;
  doc["format"] = kKnowledgeFormat;
  doc["version"] = kKnowledgeVersion;
  doc["provenance"] = provenance_;
  io::ordered_json cats = io::ordered_json::object();
  for (const auto& c : categories_) {
    io::ordered_json e;
    e["aliases"] = c.aliases;
    if (c.role) e["role"] = to_string(*c.role);
    if (c.wordnet) e["wordnet"] = *c.wordnet;
    e["location"] = c.location;
    e["usage"] = c.usage;
    if (!c.rooms.empty()) e["rooms"] = c.rooms;
    if (!c.receptacles.empty()) e["receptacles"] = c.receptacles;
    if (!c.kind_of.empty()) e["kind_of"] = c.kind_of;
    cats[c.key] = std::move(e);
  }
  doc["categories"] = std::move(cats);
  io::ordered_json pairs = io::ordered_json::array();
  for (const auto& p : pairs_)
    pairs.push_back({{"a", p.a}, {"b", p.b}, {"geometric", p.geometric}, {"functional", p.functional}});
  doc["pairs"] = std::move(pairs);
  return doc.dump(2) + "\n";
}

void KnowledgeBase::save(const std::string& path) const { io::write_file_atomic(path, to_json()); }

// `name` already normalised.
const CategoryKnowledge* KnowledgeBase::find_normalised(std::string_view name) const {
  const auto it = names_.find(std::string(name));
  return it == names_.end() ? nullptr : &categories_[it->second];
}

std::optional<std::string> KnowledgeBase::resolve(std::string_view name) const {
  const CategoryKnowledge* c = find_category(name);
  if (!c) return std::nullopt;
  return c->key;
}

const CategoryKnowledge* KnowledgeBase::find_category(std::string_view name) const {
  // Names from the knowledge base itself (receptacles, kind_of, pair endpoints) and from most
  // scenes are normalised already: is_words() is much cheaper than normalize_name().
  return find_normalised(!name.empty() && is_words(name) ? std::string(name) : normalize_name(name));
}

const CategoryKnowledge& KnowledgeBase::get_category(std::string_view name) const {
  if (const auto* c = find_category(name)) return *c;
  throw Error(ErrorCode::invalid, source_, std::string(name),
      "unknown category (normalised: \"" + normalize_name(name) + "\"); add it to the knowledge base");
}

const PairKnowledge* KnowledgeBase::find_pair(std::string_view a, std::string_view b) const {
  const std::string ka = resolve(a).value_or(normalize_name(a));
  const std::string kb = resolve(b).value_or(normalize_name(b));
  const auto it = pair_index_.find(pair_key(ka, kb));
  return it == pair_index_.end() ? nullptr : &pairs_[it->second];
}

std::vector<std::string> KnowledgeBase::kinds_of(std::string_view name) const {
  std::vector<std::string> out;
  const CategoryKnowledge* c = find_category(name);
  // validate() rules out loops; the bound keeps an unvalidated base from spinning.
  while (c && !c->kind_of.empty() && out.size() < categories_.size()) {
    c = find_category(c->kind_of);
    if (!c) break;
    out.push_back(c->key);
  }
  return out;
}

io::CategoryRole category_role(std::shared_ptr<const KnowledgeBase> kb) {
  return [kb = std::move(kb)](std::string_view name) -> std::optional<Role> {
    if (kb)
      if (const CategoryKnowledge* c = kb->find_category(name); c && c->role && *c->role != CategoryRole::both)
        return *c->role == CategoryRole::movable ? Role::movable : Role::stationary;
    return io::default_category_role(name);
  };
}

}  // namespace csg::text
