#include "common/knowledge_report.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "csg/text/tokenize.hpp"

namespace csg::text {

using io::ordered_json;

namespace {

ordered_json share_json(const Share& s) {
  return {{"covered", s.covered}, {"total", s.total}, {"percent", s.percent()}};
}

void print_share(std::ostream& out, const char* label, const Share& s) {
  char line[160];
  std::snprintf(line, sizeof line, "%-28s %10zu %10zu %8.2f %%\n", label, s.covered, s.total, s.percent());
  out << line;
}

std::string pair_name(const std::string& a, const std::string& b) { return a + " | " + b; }

}  // namespace

ordered_json resolution_json(const Resolution& r) {
  ordered_json j = {{"category", r.entry ? r.entry->key : ""}, {"matched_by", to_string(r.kind)},
      {"relation", to_string(r.relation)}, {"confidence", r.confidence}, {"low_confidence", r.low_confidence}};
  if (!r.matched.empty() && r.matched != r.name) j["matched"] = r.matched;
  if (!r.sense.empty()) j["wordnet_sense"] = r.sense;
  if (!r.category_sense.empty()) j["category_sense"] = r.category_sense;
  if (!r.gloss.empty()) j["gloss"] = r.gloss;
  return j;
}

std::string resolution_text(const Resolution& r) {
  std::ostringstream o;
  if (r.entry)
    o << r.entry->key;
  else
    o << "(none)";
  char conf[32];
  std::snprintf(conf, sizeof conf, "%.2f", r.confidence);
  o << " (" << to_string(r.kind);
  if (r.entry) o << ", " << to_string(r.relation) << ", " << conf;
  if (r.low_confidence && r.entry) o << ", low confidence";
  if (!r.matched.empty() && r.matched != r.name) o << ", via \"" << r.matched << "\"";
  if (!r.sense.empty()) o << ", " << r.sense << (r.category_sense.empty() ? "" : " ~ " + r.category_sense);
  o << ")";
  return o.str();
}

void SceneNames::add(const Scene& s) {
  for (const Object& o : s.objects) {
    auto& r = roles_[o.category];
    (o.role == Role::movable ? r.first : r.second) = true;
  }
}
void SceneNames::merge(const SceneNames& o) {
  for (const auto& [k, v] : o.roles_) {
    auto& r = roles_[k];
    r.first = r.first || v.first;
    r.second = r.second || v.second;
  }
}
std::vector<DatasetNames::Name> SceneNames::names() const {
  std::vector<DatasetNames::Name> out;
  for (const auto& [k, v] : roles_)
    out.push_back({k, v.first && !v.second   ? ResolveRole::movable
                      : v.second && !v.first ? ResolveRole::stationary
                                             : ResolveRole::any});
  return out;
}

CheckReport CheckReport::make(const CoverageReport& coverage, const std::vector<DatasetNames>& datasets,
    const Resolver& resolver, const std::string& knowledge, const std::string& wordnet) {
  CheckReport rep;
  rep.coverage = coverage;
  rep.knowledge = knowledge;
  rep.wordnet = wordnet;
  std::map<std::string, bool> seen_all;
  for (const DatasetNames& d : datasets) {
    Row row{d.label, d.source, 0, 0, {}, {}};
    std::map<std::string, bool> seen;
    for (const auto& n : d.names) {
      const std::string key = normalize_name(n.raw);
      if (key.empty() || !seen.emplace(key, true).second) continue;
      const Resolution res = resolver.resolve(n.raw, n.role);
      const bool entry = res.kind == MatchKind::category || res.kind == MatchKind::alias;
      ++row.categories;
      if (entry)
        ++row.entry;
      else {
        ++row.by_kind[to_string(res.kind)];
        row.fallbacks.emplace_back(n.raw, res);
      }
      if (seen_all.emplace(key, true).second) {
        ++rep.all.categories;
        if (entry)
          ++rep.all.entry;
        else
          ++rep.all.by_kind[to_string(res.kind)];
      }
    }
    rep.rows.push_back(std::move(row));
  }
  return rep;
}

namespace {
const char* const kKinds[] = {"wordnet", "head_noun", "embedding", "unknown"};
}  // namespace

ordered_json CheckReport::to_json(std::size_t list_missing) const {
  const CoverageReport& r = coverage;
  const std::size_t nc =
      list_missing == 0 ? r.missing_categories.size() : std::min(list_missing, r.missing_categories.size());
  const std::size_t np = list_missing == 0 ? r.missing_pairs.size() : std::min(list_missing, r.missing_pairs.size());
  ordered_json mc = ordered_json::array(), mp = ordered_json::array();
  for (std::size_t i = 0; i < nc; ++i)
    mc.push_back({{"category", r.missing_categories[i].a}, {"count", r.missing_categories[i].count}});
  for (std::size_t i = 0; i < np; ++i)
    mp.push_back({{"a", r.missing_pairs[i].a}, {"b", r.missing_pairs[i].b}, {"count", r.missing_pairs[i].count}});
  ordered_json ds = ordered_json::array();
  for (const Row& row : rows) {
    ordered_json fb = ordered_json::array();
    for (const auto& [raw, res] : row.fallbacks) {
      ordered_json e = resolution_json(res);
      e["name"] = raw;
      fb.push_back(std::move(e));
    }
    ordered_json kinds_j = ordered_json::object();
    for (const char* k : kKinds) kinds_j[k] = row.by_kind.count(k) ? row.by_kind.at(k) : 0;
    ds.push_back({{"dataset", row.label}, {"source", row.source}, {"categories", row.categories}, {"entry", row.entry},
        {"percent",
            row.categories ? 100.0 * static_cast<double>(row.entry) / static_cast<double>(row.categories) : 100.0},
        {"fallback", kinds_j}, {"fallbacks", fb}});
  }
  ordered_json j = {{"scenes", r.scenes}, {"knowledge", knowledge}, {"wordnet", wordnet},
      {"nodes", share_json(r.nodes)}, {"targets", share_json(r.targets)}, {"edges", share_json(r.edges)},
      {"links", share_json(r.links)}, {"node_categories", share_json(r.node_categories)},
      {"target_categories", share_json(r.target_categories)}, {"edge_pairs", share_json(r.edge_pairs)},
      {"link_pairs", share_json(r.link_pairs)}, {"missing_categories_total", r.missing_categories.size()},
      {"missing_categories", mc}, {"missing_pairs_total", r.missing_pairs.size()}, {"missing_pairs", mp},
      {"datasets", ds}};
  return j;
}

std::string CheckReport::to_text(std::size_t list_missing) const {
  const CoverageReport& r = coverage;
  const std::size_t nc =
      list_missing == 0 ? r.missing_categories.size() : std::min(list_missing, r.missing_categories.size());
  const std::size_t np = list_missing == 0 ? r.missing_pairs.size() : std::min(list_missing, r.missing_pairs.size());
  std::ostringstream out;
  out << "knowledge: " << knowledge << "\nwordnet: " << (wordnet.empty() ? "none" : wordnet) << "\n";
  if (r.scenes > 0) {
    out << "scenes: " << r.scenes << "\n";
    char head[160];
    std::snprintf(
        head, sizeof head, "%-28s %10s %10s %10s\n", "real texts (else fallback)", "covered", "total", "share");
    out << head;
    print_share(out, "nodes (location+usage)", r.nodes);
    print_share(out, "targets (location+usage)", r.targets);
    print_share(out, "S-S edges (geo+fun)", r.edges);
    print_share(out, "GT target-item pairs", r.links);
    print_share(out, "node categories", r.node_categories);
    print_share(out, "target categories", r.target_categories);
    print_share(out, "distinct edge pairs", r.edge_pairs);
    print_share(out, "distinct GT pairs", r.link_pairs);
    out << "missing categories: " << r.missing_categories.size() << "\n";
    for (std::size_t i = 0; i < nc; ++i)
      out << "  " << r.missing_categories[i].count << "  " << r.missing_categories[i].a << "\n";
    if (nc < r.missing_categories.size())
      out << "  ... (" << r.missing_categories.size() - nc << " more; --missing 0 lists all)\n";
    out << "missing pairs: " << r.missing_pairs.size() << "\n";
    for (std::size_t i = 0; i < np; ++i)
      out << "  " << r.missing_pairs[i].count << "  " << pair_name(r.missing_pairs[i].a, r.missing_pairs[i].b) << "\n";
    if (np < r.missing_pairs.size())
      out << "  ... (" << r.missing_pairs.size() - np << " more; --missing 0 lists all)\n";
  }
  out << "categories per data set (entry: a key or alias; otherwise how the resolver falls back)\n";
  char line[200];
  std::snprintf(line, sizeof line, "%-22s %10s %8s %8s %8s %10s %10s %8s\n", "data set", "categories", "entry", "share",
      "wordnet", "head_noun", "embedding", "unknown");
  out << line;
  auto print_row = [&](const Row& row) {
    auto k = [&](const char* kind) { return row.by_kind.count(kind) ? row.by_kind.at(kind) : std::size_t{0}; };
    std::snprintf(line, sizeof line, "%-22s %10zu %8zu %7.1f%% %8zu %10zu %10zu %8zu\n", row.label.c_str(),
        row.categories, row.entry,
        row.categories ? 100.0 * static_cast<double>(row.entry) / static_cast<double>(row.categories) : 100.0,
        k("wordnet"), k("head_noun"), k("embedding"), k("unknown"));
    out << line;
  };
  for (const Row& row : rows) print_row(row);
  if (rows.size() > 1) print_row(all);
  for (const Row& row : rows) {
    if (row.fallbacks.empty()) continue;
    out << "fallbacks of " << row.label << ":\n";
    for (const auto& [raw, res] : row.fallbacks) out << "  " << raw << " -> " << resolution_text(res) << "\n";
  }
  return out.str();
}

std::string pairs_report(
    const std::vector<PairCount>& counted, std::size_t scenes, std::size_t top, const KnowledgeBase* kb, bool as_json) {
  const std::size_t n = top == 0 ? counted.size() : std::min(top, counted.size());
  std::size_t covered = 0;
  ordered_json arr = ordered_json::array();
  std::ostringstream out;
  if (!as_json) out << "# rank\tcount\tstationary\ttarget" << (kb ? "\tin_kb" : "") << "\ta\tb\n";
  for (std::size_t i = 0; i < n; ++i) {
    const PairCount& p = counted[i];
    const bool has = kb && kb->find_pair(p.a, p.b) != nullptr;
    covered += has ? 1 : 0;
    if (as_json) {
      ordered_json e = {{"a", p.a}, {"b", p.b}, {"count", p.count}, {"stationary", p.stationary}, {"target", p.target}};
      if (kb) e["in_kb"] = has;
      arr.push_back(std::move(e));
    } else {
      out << i + 1 << '\t' << p.count << '\t' << p.stationary << '\t' << p.target;
      if (kb) out << '\t' << (has ? "yes" : "no");
      out << '\t' << p.a << '\t' << p.b << '\n';
    }
  }
  if (as_json) {
    ordered_json j = {{"scenes", scenes}, {"distinct_pairs", counted.size()}, {"top", n}, {"pairs", arr}};
    if (kb) j["covered"] = covered;
    return j.dump(1) + "\n";
  } else {
    out << "# scenes " << scenes << ", distinct pairs " << counted.size();
    if (kb) out << ", top " << n << " with pair texts: " << covered << " / " << n;
    out << "\n";
    return out.str();
  }
}

std::pair<ordered_json, std::string> describe_category(
    const std::string& name, const Resolver& resolver, ResolveRole role, bool wordnet) {
  const std::string n = normalize_name(name);
  ordered_json j;
  std::ostringstream out;
  const Resolution r = resolver.resolve(name, role);
  const bool entry = r.kind == MatchKind::category || r.kind == MatchKind::alias;
  if (entry) {
    const auto* c = r.entry;
    j = {{"category", c->key}, {"aliases", c->aliases}, {"role", to_string(c->effective_role())}};
    if (wordnet) j["wordnet"] = resolver.category_senses(*c);
    j["location"] = c->location;
    j["usage"] = c->usage;
    j["fallback"] = false;
    out << "category: " << c->key << "\n";
    if (!c->aliases.empty()) {
      out << "aliases:";
      for (const auto& al : c->aliases) out << (&al == &c->aliases.front() ? " " : ", ") << al;
      out << "\n";
    }
    out << "role: " << to_string(c->effective_role()) << "\n";
    if (wordnet) {
      out << "wordnet:";
      for (const auto& sn : resolver.category_senses(*c)) out << " " << sn;
      out << (c->wordnet ? " (pinned)" : " (chosen from its names)") << "\n";
    }
    out << "location: " << c->location << "\nusage: " << c->usage << "\n";
  } else {
    // Not an entry: what every tool makes of the name (docs/knowledge-format.md, "Fallbacks").
    j = {{"category", n}, {"fallback", true}, {"resolves_to", resolution_json(r)}, {"location", r.location},
        {"usage", r.usage}};
    out << "category: " << n << " (not in the knowledge base)\n"
        << "resolves to: " << resolution_text(r) << "\n";
    if (!r.gloss.empty()) out << "wordnet gloss: " << r.gloss << "\n";
    out << "location: " << r.location << "\nusage: " << r.usage << "\n";
    if (!wordnet) out << "note: no WordNet database (install wordnet-base or pass --wordnet DIR)\n";
  }
  return {j, out.str()};
}

std::pair<ordered_json, std::string> describe_pair(
    const std::string& a, const std::string& b, const KnowledgeBase& kb) {
  ordered_json j;
  std::ostringstream out;
  const std::string ka = kb.resolve(a).value_or(a), kb_b = kb.resolve(b).value_or(b);
  if (const auto* p = kb.find_pair(ka, kb_b)) {
    j = {{"a", p->a}, {"b", p->b}, {"geometric", p->geometric}, {"functional", p->functional}, {"fallback", false}};
    out << "pair: " << pair_name(p->a, p->b) << "\ngeometric: " << p->geometric << "\nfunctional: " << p->functional
        << "\n";
  } else {
    j = {{"a", ka}, {"b", kb_b}, {"fallback", true},
        {"geometric", "mean of the x_loc encodings of '" + ka + "' and '" + kb_b + "'"},
        {"functional", "mean of the x_usage encodings of '" + ka + "' and '" + kb_b + "'"}};
    out << "pair: " << pair_name(ka, kb_b) << " (fallback: no pair texts)\ngeometric: mean of the x_loc encodings of '"
        << ka << "' and '" << kb_b << "'\nfunctional: mean of the x_usage encodings of '" << ka << "' and '" << kb_b
        << "'\n";
    for (const std::string& n : {ka, kb_b})
      if (!kb.has_category(n))
        out << "note: '" << n << "' is not in the knowledge base either (its texts are its name)\n";
  }
  return {j, out.str()};
}

}  // namespace csg::text
