// csg-knowledge: the commonsense knowledge base (docs/knowledge-format.md) against a set of
// scenes: coverage report (check), Eq. 1 pair counts (pairs), LLM fill of what is missing (fill),
// and one entry (show).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "common/batch.hpp"
#include "common/data_path.hpp"
#include "common/scenes.hpp"
#include "common/tool.hpp"
#include "csg/error.hpp"
#include "csg/io/json.hpp"
#include "csg/io/load.hpp"
#include "csg/llm/client.hpp"
#include "csg/llm/knowledge.hpp"
#include "csg/text/coverage.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/resolver.hpp"
#include "csg/text/tokenize.hpp"
#include "csg/text/vectors.hpp"
#include "csg/text/wordnet.hpp"
#include "names.hpp"

using namespace csg;
using io::ordered_json;

namespace {

/// What every scene-reading subcommand shares (the loading and Eq. 1 options of csg-build).
struct SceneArgs {
  std::vector<std::string> inputs;
  std::string format = "auto", metric = "center-3d", poses = "both";
  io::LoadOptions load;
  tools::SceneOptions scene;
  EdgeRuleOptions rule;
  bool no_nearest = false;
};

void add_scene_options(CLI::App* cmd, SceneArgs& a, bool required = true) {
  auto* o = cmd->add_option("scenes", a.inputs, "scene files, folders of them, rearrangement files, ScanNet scan folders");
  if (required) o->required();
  cmd->add_option("--format", a.format, "input format: auto, csg-scene, ithor, procthor, rearrangement, scannet, spark-dsg")
      ->capture_default_str();
  tools::add_scene_options(*cmd, a.scene);
  cmd->add_option("--asset-db", a.load.asset_db, "ProcTHOR asset-database.json (default: found next to or above the house)");
  cmd->add_option("--ithor-rooms", a.load.ithor_rooms, "folder of iTHOR FloorPlan*_physics.json (rearrangement base rooms)");
  cmd->add_option("--scannet-labels", a.load.scannet_labels, "scannetv2-labels.combined.tsv (ScanNet scans)");
  cmd->add_option("--episodes", a.load.episode_last, "rearrangement: use episodes 0..N of each room (default: all)");
  cmd->add_option("--poses", a.poses, "rearrangement: start, target or both")->check(CLI::IsMember({"start", "target", "both"}));
  cmd->add_option("--d-thre", a.rule.d_thre, "Eq. 1 distance threshold in metres")->capture_default_str();
  cmd->add_option("--metric", a.metric, "Eq. 1 distance: center-3d, center-floor or box-gap")->capture_default_str();
  cmd->add_flag("--no-nearest", a.no_nearest, "disable Eq. 1's nearest-item fallback (clause 3)");
}

void finish_scene_args(SceneArgs& a) {
  if (!io::parse_input_format(a.format, a.load.format)) throw Error(ErrorCode::usage, "", "--format", "unknown format '" + a.format + "'");
  if (!parse_distance_metric(a.metric, a.rule.metric)) throw Error(ErrorCode::usage, "", "--metric", "unknown metric '" + a.metric + "'");
  if (!(a.rule.d_thre > 0.0)) throw Error(ErrorCode::usage, "", "--d-thre", "must be a positive number of metres");
  a.rule.nearest_fallback = !a.no_nearest;
  a.load.poses_start = a.poses != "target";
  a.load.poses_target = a.poses != "start";
  tools::apply_scene_options(a.scene, a.load);
}

std::vector<std::string> expand_all(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& in : inputs)
    for (std::string& f : tools::expand_inputs_noted("csg-knowledge", in)) files.push_back(std::move(f));
  if (files.empty()) throw Error(ErrorCode::usage, inputs.empty() ? "" : inputs.front(), "", "no scene files found");
  return files;
}

/// Runs `per_scene` over every scene of every input on the worker threads; each input gets its
/// own accumulator (made by `make`), merged in input order so the result does not depend on
/// the thread count. Returns the batch exit code.
template <class Acc, class Make>
int for_scenes(const SceneArgs& a, const tools::CommonOptions& common, Make make, Acc& total) {
  const std::vector<std::string> files = expand_all(a.inputs);
  std::vector<std::unique_ptr<Acc>> parts(files.size());
  const auto results = tools::run_items(files.size(), common.threads, common.fail_fast, [&](std::size_t i) {
    thread_local std::unique_ptr<io::SceneLoader> loader;
    if (!loader) loader = std::make_unique<io::SceneLoader>(a.load);
    auto acc = make();
    tools::for_each_scene(*loader, files[i], common.fail_fast, [&](const Scene& s, const io::SceneInfo&) { acc->add(s); });
    parts[i] = std::move(acc);
    return std::string();
  });
  for (auto& p : parts)
    if (p) total.merge(*p);
  return tools::report_items("csg-knowledge", results, common.fail_fast);
}

/// The knowledge base of --knowledge, or the shipped categories.json + pairs.json.
text::KnowledgeBase load_kb(std::vector<std::string> files) {
  if (files.empty()) {
    for (const char* rel : {"knowledge/categories.json", "knowledge/pairs.json"}) {
      std::string p = tools::default_data_path(rel);
      if (p.empty()) {
        std::string where;
        for (const std::string& d : tools::data_search_dirs()) where += (where.empty() ? "" : ", ") + d;
        throw Error(ErrorCode::io, rel, "--knowledge",
                    "the shipped knowledge base was not found (searched: " + where +
                        "); pass --knowledge FILE or set CSG_SHARE_DIR");
      }
      files.push_back(std::move(p));
    }
  }
  return text::KnowledgeBase::load(files);
}

ordered_json share_json(const text::Share& s) {
  return {{"covered", s.covered}, {"total", s.total}, {"percent", s.percent()}};
}

void print_share(std::ostream& out, const char* label, const text::Share& s) {
  char line[160];
  std::snprintf(line, sizeof line, "%-28s %10zu %10zu %8.2f %%\n", label, s.covered, s.total, s.percent());
  out << line;
}

std::string pair_name(const std::string& a, const std::string& b) { return a + " | " + b; }

/// The word vectors, WordNet and resolver behind `check` and `show` (the same resolver the
/// other tools use: text/resolver.hpp).
struct ResolverSetup {
  std::unique_ptr<text::VectorTable> vectors;
  std::unique_ptr<text::SentenceEncoder> encoder;
  std::shared_ptr<const text::WordNet> wordnet;
  std::unique_ptr<text::Resolver> resolver;
  ResolverSetup(const text::KnowledgeBase& kb, const std::string& vectors_path, const std::string& wordnet_option) {
    std::string vp = vectors_path.empty() ? tools::default_data_path("vectors/glove-wink-100d-q8.csgv") : vectors_path;
    if (vectors_path != "none" && !vp.empty()) {
      vectors = std::make_unique<text::VectorTable>(text::VectorTable::load(vp));
      encoder = std::make_unique<text::SentenceEncoder>(*vectors);
    }
    const std::string wd = tools::wordnet_dir(wordnet_option);
    if (!wd.empty()) wordnet = text::WordNet::open(wd);
    resolver = std::make_unique<text::Resolver>(kb, encoder.get(), wordnet);
  }
};

/// How the categories of one data set resolve.
struct DatasetNames {
  std::string label;
  std::string source;
  struct Name {
    std::string raw;
    text::ResolveRole role = text::ResolveRole::any;
  };
  std::vector<Name> names;
};

/// Scene categories with the roles they occur in (an accumulator for for_scenes()).
class SceneNames {
 public:
  void add(const Scene& s) {
    for (const Object& o : s.objects) {
      auto& r = roles_[o.category];
      (o.role == Role::movable ? r.first : r.second) = true;
    }
  }
  void merge(const SceneNames& o) {
    for (const auto& [k, v] : o.roles_) {
      auto& r = roles_[k];
      r.first = r.first || v.first;
      r.second = r.second || v.second;
    }
  }
  std::vector<DatasetNames::Name> names() const {
    std::vector<DatasetNames::Name> out;
    for (const auto& [k, v] : roles_)
      out.push_back({k, v.first && !v.second   ? text::ResolveRole::movable
                        : v.second && !v.first ? text::ResolveRole::stationary
                                               : text::ResolveRole::any});
    return out;
  }

 private:
  std::map<std::string, std::pair<bool, bool>> roles_;  // raw category -> (movable seen, stationary seen)
};

/// Coverage (Eq. 1 texts) and scene category names of one input set.
class CheckAcc {
 public:
  CheckAcc(const text::KnowledgeBase& kb, const EdgeRuleOptions& rule, const Limits& limits) : cov(kb, rule, limits) {}
  void add(const Scene& s) {
    cov.add(s);
    names.add(s);
  }
  void merge(const CheckAcc& o) {
    cov.merge(o.cov);
    names.merge(o.names);
  }
  text::CoverageCounter cov;
  SceneNames names;
};

std::pair<std::string, std::string> split_label(const std::string& spec) {
  if (const auto eq = spec.find('='); eq != std::string::npos && eq > 0 && spec.find('/') > eq) return {spec.substr(0, eq), spec.substr(eq + 1)};
  std::string stem = spec;
  while (stem.size() > 1 && stem.back() == '/') stem.pop_back();
  if (const auto sl = stem.rfind('/'); sl != std::string::npos) stem = stem.substr(sl + 1);
  return {stem, spec};
}

ordered_json resolution_json(const text::Resolution& r) {
  ordered_json j = {{"category", r.known() ? r.category : ""},
                    {"matched_by", text::to_string(r.kind)},
                    {"confidence", r.confidence},
                    {"low_confidence", r.low_confidence}};
  if (!r.matched.empty() && r.matched != r.name) j["matched"] = r.matched;
  if (!r.sense.empty()) j["wordnet_sense"] = r.sense;
  if (!r.category_sense.empty()) j["category_sense"] = r.category_sense;
  if (!r.gloss.empty()) j["gloss"] = r.gloss;
  return j;
}

std::string resolution_text(const text::Resolution& r) {
  std::ostringstream o;
  if (r.known())
    o << r.category;
  else
    o << "(none)";
  char conf[32];
  std::snprintf(conf, sizeof conf, "%.2f", r.confidence);
  o << " (" << text::to_string(r.kind);
  if (r.known()) o << ", " << conf;
  if (r.low_confidence && r.known()) o << ", low confidence";
  if (!r.matched.empty() && r.matched != r.name) o << ", via \"" << r.matched << "\"";
  if (!r.sense.empty()) o << ", " << r.sense << (r.category_sense.empty() ? "" : " ~ " + r.category_sense);
  o << ")";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The commonsense knowledge base against a set of scenes (docs/knowledge-format.md).", "csg-knowledge"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  app.require_subcommand(1);
  app.fallthrough();

  SceneArgs scenes;
  std::vector<std::string> kb_files;
  bool as_json = false;
  std::size_t list_missing = 20;

  auto* check = app.add_subcommand(
      "check", "coverage of nodes, targets, edges and ground-truth links by real texts, and of data sets' categories");
  add_scene_options(check, scenes, /*required=*/false);
  std::vector<std::string> name_lists;
  std::size_t scannet_top = 200;
  std::string vectors_path, wordnet_option;
  check->add_option("--names", name_lists,
                    "[LABEL=]PATH of category names: a ProcTHOR asset database (.json), house lists (.jsonl[.gz] or a "
                    "folder of them), a ScanNet label map (.tsv), a Spark-DSG label space (.yaml), or a text list");
  check->add_option("--scannet-top", scannet_top, "ScanNet label maps: the N most frequent raw categories")->capture_default_str();
  check->add_option("--knowledge", kb_files, "knowledge-base files, merged in order (default: the shipped ones)");
  check->add_option("--vectors", vectors_path, "word vectors for the resolver's embedding step, or none (default: the shipped ones)");
  check->add_option("--wordnet", wordnet_option, "WordNet 3.0 database folder, or none (default: $CSG_WORDNET_DIR, else /usr/share/wordnet)");
  check->add_flag("--json", as_json, "print the report as JSON");
  check->add_option("--missing", list_missing, "list at most N missing categories and pairs (0 = all)")->capture_default_str();

  std::size_t top = 500;
  auto* pairs = app.add_subcommand("pairs", "count the category pairs that occur as Eq. 1 edges");
  add_scene_options(pairs, scenes);
  pairs->add_option("--top", top, "print the N most frequent pairs (0 = all)")->capture_default_str();
  pairs->add_option("--knowledge", kb_files, "mark the pairs this knowledge base has (default: the shipped one)");
  pairs->add_flag("--json", as_json, "print JSON");

  std::string fill_out, llm_config_file;
  llm::LlmConfig llm_cfg;
  bool have_base_url = false, dry_run = false;
  std::string base_url, model, cache_dir;
  double timeout_s = 0;
  int max_attempts = 0;
  bool offline = false;
  std::size_t fill_top = 500;
  auto* fill = app.add_subcommand("fill", "ask an LLM for the missing categories and top pairs, merge them into a file");
  add_scene_options(fill, scenes);
  fill->add_option("--knowledge", kb_files, "input knowledge-base files, merged in order")->required();
  fill->add_option("--out", fill_out, "knowledge-base file to write (atomically): the input plus the new entries")->required();
  fill->add_option("--top", fill_top, "ask for the missing pairs among the N most frequent (0 = none)")->capture_default_str();
  fill->add_flag("--dry-run", dry_run, "list what would be asked; ask nothing, write nothing");
  fill->add_option("--llm-config", llm_config_file, "LLM config JSON (docs/llm.md); the environment and the flags below override it");
  fill->add_option("--llm-base-url", base_url, "server root, e.g. http://127.0.0.1:8080");
  fill->add_option("--llm-model", model, "model name");
  fill->add_option("--llm-cache-dir", cache_dir, "reply cache folder (a second run is offline)");
  fill->add_option("--llm-timeout", timeout_s, "whole-request limit per attempt, seconds");
  fill->add_option("--llm-max-attempts", max_attempts, "tries per request (1 = no retry)");
  fill->add_flag("--llm-offline", offline, "answer only from the cache");

  std::vector<std::string> names;
  auto* show = app.add_subcommand("show", "print a category entry (one name) or a pair entry (two names)");
  show->add_option("names", names, "category name, or two names for a pair")->required()->expected(1, 2);
  show->add_option("--knowledge", kb_files, "knowledge-base files (default: the shipped ones)");
  show->add_option("--vectors", vectors_path, "word vectors for the resolver's embedding step, or none (default: the shipped ones)");
  show->add_option("--wordnet", wordnet_option, "WordNet 3.0 database folder, or none (default: $CSG_WORDNET_DIR, else /usr/share/wordnet)");
  std::string show_role = "any";
  show->add_option("--role", show_role, "resolve the name as a movable target, a stationary item or any (csg-localize: movable)")
      ->check(CLI::IsMember({"movable", "stationary", "any"}))
      ->capture_default_str();
  show->add_flag("--json", as_json, "print JSON");

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    if (*show) {
      const text::KnowledgeBase kb = load_kb(kb_files);
      ordered_json j;
      std::ostringstream out;
      if (names.size() == 1) {
        const std::string n = text::normalize_name(names[0]);
        if (n.empty()) throw Error(ErrorCode::usage, "", "names[0]", "empty category name");
        const ResolverSetup rs(kb, vectors_path, wordnet_option);
        const text::ResolveRole role = show_role == "movable"      ? text::ResolveRole::movable
                                       : show_role == "stationary" ? text::ResolveRole::stationary
                                                                   : text::ResolveRole::any;
        const text::Resolution r = rs.resolver->resolve(names[0], role);
        const bool entry = r.kind == text::MatchKind::category || r.kind == text::MatchKind::alias;
        if (entry) {
          const auto* c = r.entry;
          j = {{"category", c->key}, {"aliases", c->aliases}, {"role", to_string(c->effective_role())}};
          if (rs.wordnet) j["wordnet"] = rs.resolver->category_senses(*c);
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
          if (rs.wordnet) {
            out << "wordnet:";
            for (const auto& sn : rs.resolver->category_senses(*c)) out << " " << sn;
            out << (c->wordnet ? " (pinned)" : " (chosen from its names)") << "\n";
          }
          out << "location: " << c->location << "\nusage: " << c->usage << "\n";
        } else {
          // Not an entry: what every tool makes of the name (docs/knowledge-format.md, "Fallbacks").
          j = {{"category", n}, {"fallback", true}, {"resolves_to", resolution_json(r)},
               {"location", r.location}, {"usage", r.usage}};
          out << "category: " << n << " (not in the knowledge base)\n"
              << "resolves to: " << resolution_text(r) << "\n";
          if (!r.gloss.empty()) out << "wordnet gloss: " << r.gloss << "\n";
          out << "location: " << r.location << "\nusage: " << r.usage << "\n";
          if (!rs.wordnet) out << "note: no WordNet database (install wordnet-base or pass --wordnet DIR)\n";
        }
      } else {
        const std::string a = text::normalize_name(names[0]), b = text::normalize_name(names[1]);
        if (a.empty() || b.empty()) throw Error(ErrorCode::usage, "", a.empty() ? "names[0]" : "names[1]", "empty category name");
        const std::string ka = kb.resolve(a).value_or(a), kb_b = kb.resolve(b).value_or(b);
        if (const auto* p = kb.find_pair(ka, kb_b)) {
          j = {{"a", p->a}, {"b", p->b}, {"geometric", p->geometric}, {"functional", p->functional}, {"fallback", false}};
          out << "pair: " << pair_name(p->a, p->b) << "\ngeometric: " << p->geometric << "\nfunctional: " << p->functional << "\n";
        } else {
          j = {{"a", ka}, {"b", kb_b}, {"fallback", true},
               {"geometric", "mean of the x_loc encodings of '" + ka + "' and '" + kb_b + "'"},
               {"functional", "mean of the x_usage encodings of '" + ka + "' and '" + kb_b + "'"}};
          out << "pair: " << pair_name(ka, kb_b) << " (fallback: no pair texts)\ngeometric: mean of the x_loc encodings of '"
              << ka << "' and '" << kb_b << "'\nfunctional: mean of the x_usage encodings of '" << ka << "' and '" << kb_b << "'\n";
          for (const std::string& n : {ka, kb_b})
            if (!kb.has_category(n)) out << "note: '" << n << "' is not in the knowledge base either (its texts are its name)\n";
        }
      }
      std::cout << (as_json ? j.dump(1) + "\n" : out.str());
      return 0;
    }

    finish_scene_args(scenes);

    if (*check) {
      if (scenes.inputs.empty() && name_lists.empty())
        throw Error(ErrorCode::usage, "", "scenes", "give scenes to check and/or --names lists");
      const text::KnowledgeBase kb = load_kb(kb_files);
      text::CoverageCounter total(kb, scenes.rule, scenes.load.limits);
      // One data set per input ([LABEL=]PATH): scenes get Eq. 1 coverage and their categories,
      // name lists their categories only.
      std::vector<DatasetNames> datasets;
      int code = 0;
      for (const std::string& spec : scenes.inputs) {
        const auto [label, path] = split_label(spec);
        SceneArgs one = scenes;
        one.inputs = {path};
        CheckAcc acc(kb, scenes.rule, scenes.load.limits);
        const int c = for_scenes(
            one, common, [&] { return std::make_unique<CheckAcc>(kb, scenes.rule, scenes.load.limits); }, acc);
        if (!code) code = c;
        total.merge(acc.cov);
        datasets.push_back({label, path, acc.names.names()});
      }
      for (const std::string& spec : name_lists) {
        const auto [label, path] = split_label(spec);
        DatasetNames d{label, path, {}};
        for (auto& n : tools::dataset_names(path, scannet_top, scenes.load.limits)) d.names.push_back({std::move(n), text::ResolveRole::any});
        datasets.push_back(std::move(d));
      }
      const ResolverSetup rs(kb, vectors_path, wordnet_option);
      struct Row {
        std::string label, source;
        std::size_t categories = 0, entry = 0;
        std::map<std::string, std::size_t> by_kind;
        std::vector<std::pair<std::string, text::Resolution>> fallbacks;
      };
      std::vector<Row> rows;
      Row all{"all", "", 0, 0, {}, {}};
      std::map<std::string, bool> seen_all;
      for (const DatasetNames& d : datasets) {
        Row row{d.label, d.source, 0, 0, {}, {}};
        std::map<std::string, bool> seen;
        for (const auto& n : d.names) {
          const std::string key = text::normalize_name(n.raw);
          if (key.empty() || !seen.emplace(key, true).second) continue;
          const text::Resolution r = rs.resolver->resolve(n.raw, n.role);
          const bool entry = r.kind == text::MatchKind::category || r.kind == text::MatchKind::alias;
          ++row.categories;
          if (entry) ++row.entry;
          else {
            ++row.by_kind[text::to_string(r.kind)];
            row.fallbacks.emplace_back(n.raw, r);
          }
          if (seen_all.emplace(key, true).second) {
            ++all.categories;
            if (entry) ++all.entry;
            else ++all.by_kind[text::to_string(r.kind)];
          }
        }
        rows.push_back(std::move(row));
      }
      const char* kinds[] = {"wordnet", "head_noun", "embedding", "unknown"};
      const text::CoverageReport r = total.report();
      const std::size_t nc = list_missing == 0 ? r.missing_categories.size() : std::min(list_missing, r.missing_categories.size());
      const std::size_t np = list_missing == 0 ? r.missing_pairs.size() : std::min(list_missing, r.missing_pairs.size());
      if (as_json) {
        ordered_json mc = ordered_json::array(), mp = ordered_json::array();
        for (std::size_t i = 0; i < nc; ++i) mc.push_back({{"category", r.missing_categories[i].a}, {"count", r.missing_categories[i].count}});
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
          for (const char* k : kinds) kinds_j[k] = row.by_kind.count(k) ? row.by_kind.at(k) : 0;
          ds.push_back({{"dataset", row.label}, {"source", row.source}, {"categories", row.categories},
                        {"entry", row.entry}, {"percent", row.categories ? 100.0 * static_cast<double>(row.entry) / static_cast<double>(row.categories) : 100.0},
                        {"fallback", kinds_j}, {"fallbacks", fb}});
        }
        ordered_json j = {{"scenes", r.scenes},
                          {"knowledge", kb.source()},
                          {"wordnet", rs.wordnet ? rs.wordnet->directory() : ""},
                          {"nodes", share_json(r.nodes)},
                          {"targets", share_json(r.targets)},
                          {"edges", share_json(r.edges)},
                          {"links", share_json(r.links)},
                          {"node_categories", share_json(r.node_categories)},
                          {"target_categories", share_json(r.target_categories)},
                          {"edge_pairs", share_json(r.edge_pairs)},
                          {"link_pairs", share_json(r.link_pairs)},
                          {"missing_categories_total", r.missing_categories.size()},
                          {"missing_categories", mc},
                          {"missing_pairs_total", r.missing_pairs.size()},
                          {"missing_pairs", mp},
                          {"datasets", ds}};
        std::cout << j.dump(1) << "\n";
      } else {
        std::ostringstream out;
        out << "knowledge: " << kb.source() << "\nwordnet: " << (rs.wordnet ? rs.wordnet->directory() : "none") << "\n";
        if (r.scenes > 0) {
          out << "scenes: " << r.scenes << "\n";
          char head[160];
          std::snprintf(head, sizeof head, "%-28s %10s %10s %10s\n", "real texts (else fallback)", "covered", "total", "share");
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
          for (std::size_t i = 0; i < nc; ++i) out << "  " << r.missing_categories[i].count << "  " << r.missing_categories[i].a << "\n";
          if (nc < r.missing_categories.size()) out << "  ... (" << r.missing_categories.size() - nc << " more; --missing 0 lists all)\n";
          out << "missing pairs: " << r.missing_pairs.size() << "\n";
          for (std::size_t i = 0; i < np; ++i)
            out << "  " << r.missing_pairs[i].count << "  " << pair_name(r.missing_pairs[i].a, r.missing_pairs[i].b) << "\n";
          if (np < r.missing_pairs.size()) out << "  ... (" << r.missing_pairs.size() - np << " more; --missing 0 lists all)\n";
        }
        out << "categories per data set (entry: a key or alias; otherwise how the resolver falls back)\n";
        char line[200];
        std::snprintf(line, sizeof line, "%-22s %10s %8s %8s %8s %10s %10s %8s\n", "data set", "categories", "entry", "share",
                      "wordnet", "head_noun", "embedding", "unknown");
        out << line;
        auto print_row = [&](const Row& row) {
          auto k = [&](const char* kind) { return row.by_kind.count(kind) ? row.by_kind.at(kind) : std::size_t{0}; };
          std::snprintf(line, sizeof line, "%-22s %10zu %8zu %7.1f%% %8zu %10zu %10zu %8zu\n", row.label.c_str(), row.categories,
                        row.entry, row.categories ? 100.0 * static_cast<double>(row.entry) / static_cast<double>(row.categories) : 100.0,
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
        std::cout << out.str();
      }
      return code;
    }

    text::PairCounter counter(scenes.rule, scenes.load.limits);
    const int code = for_scenes(
        scenes, common, [&] { return std::make_unique<text::PairCounter>(scenes.rule, scenes.load.limits); }, counter);
    std::vector<text::PairCount> counted = counter.result();

    if (*pairs) {
      // Marking is optional for pairs: without a knowledge base the counts alone are printed.
      std::unique_ptr<text::KnowledgeBase> kb;
      if (!kb_files.empty()) {
        kb = std::make_unique<text::KnowledgeBase>(load_kb(kb_files));
      } else if (!tools::default_data_path("knowledge/categories.json").empty() &&
                 !tools::default_data_path("knowledge/pairs.json").empty()) {
        kb = std::make_unique<text::KnowledgeBase>(load_kb({}));
      }
      const std::size_t n = top == 0 ? counted.size() : std::min(top, counted.size());
      std::size_t covered = 0;
      ordered_json arr = ordered_json::array();
      std::ostringstream out;
      if (!as_json) out << "# rank\tcount\tstationary\ttarget" << (kb ? "\tin_kb" : "") << "\ta\tb\n";
      for (std::size_t i = 0; i < n; ++i) {
        const text::PairCount& p = counted[i];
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
        ordered_json j = {{"scenes", counter.scenes()}, {"distinct_pairs", counted.size()}, {"top", n}, {"pairs", arr}};
        if (kb) j["covered"] = covered;
        std::cout << j.dump(1) << "\n";
      } else {
        out << "# scenes " << counter.scenes() << ", distinct pairs " << counted.size();
        if (kb) out << ", top " << n << " with pair texts: " << covered << " / " << n;
        out << "\n";
        std::cout << out.str();
      }
      return code;
    }

    // fill
    if (code != 0) return code;  // counts from a partial scene set would ask for the wrong pairs
    text::KnowledgeBase kb = text::KnowledgeBase::load(kb_files);
    // The categories of the scenes (every pair endpoint is one) that the knowledge base lacks.
    std::vector<std::string> new_cats;
    {
      std::map<std::string, bool> seen;
      for (const text::PairCount& p : counted)
        for (const std::string* n : {&p.a, &p.b})
          if (!kb.has_category(*n) && seen.emplace(*n, true).second) new_cats.push_back(*n);
    }
    std::vector<std::pair<std::string, std::string>> new_pairs;
    const std::size_t n = std::min(fill_top, counted.size());
    for (std::size_t i = 0; i < n; ++i) {
      const std::string a = kb.resolve(counted[i].a).value_or(counted[i].a);
      const std::string b = kb.resolve(counted[i].b).value_or(counted[i].b);
      if (kb.find_pair(a, b) == nullptr) new_pairs.emplace_back(a, b);
    }
    if (dry_run) {
      for (const auto& c : new_cats) std::cout << "category\t" << c << "\n";
      for (const auto& [a, b] : new_pairs) std::cout << "pair\t" << a << "\t" << b << "\n";
      std::cout << "# would ask " << new_cats.size() << " categories and " << new_pairs.size() << " pairs\n";
      return 0;
    }
    if (!llm_config_file.empty()) llm_cfg = llm::load_llm_config(llm_config_file);
    llm::apply_llm_env(llm_cfg);
    have_base_url = !base_url.empty();
    if (have_base_url) llm_cfg.base_url = base_url;
    if (!model.empty()) llm_cfg.model = model;
    if (!cache_dir.empty()) llm_cfg.cache_dir = cache_dir;
    if (timeout_s > 0) llm_cfg.timeout_s = timeout_s;
    if (max_attempts > 0) llm_cfg.max_attempts = max_attempts;
    if (offline) llm_cfg.offline = true;
    llm::validate(llm_cfg, llm_config_file.empty() ? "llm options" : llm_config_file);
    llm::ChatClient client(llm_cfg);
    std::size_t asked = 0, cached = 0;
    for (const std::string& c : new_cats) {
      const llm::NodeKnowledge k = llm::ask_node(client, c);
      kb.add_category({c, {}, k.location, k.usage}, text::MergePolicy::keep);
      ++(client.last_call().from_cache ? cached : asked);
    }
    for (const auto& [a, b] : new_pairs) {
      const llm::PairKnowledge k = llm::ask_pair(client, a, b);
      kb.add_pair({a, b, k.geometric, k.functional}, text::MergePolicy::keep);
      ++(client.last_call().from_cache ? cached : asked);
    }
    kb.validate();
    kb.save(fill_out);
    std::cout << "added " << new_cats.size() << " categories and " << new_pairs.size() << " pairs (" << asked
              << " asked, " << cached << " from the cache); wrote " << fill_out << "\n";
    return 0;
  });
}
