#include "common/knowledge_options.hpp"

#include <algorithm>
#include <filesystem>

#include <iostream>
#include <memory>

#include "common/data_path.hpp"
#include "common/knowledge_report.hpp"
#include "csg/error.hpp"
#include "csg/io/category_names.hpp"
#include "csg/text/tokenize.hpp"
#if CSG_WITH_LLM
#include "csg/llm/fill.hpp"
#endif

namespace csg::tools {

void add_knowledge_options(CLI::App& app, KnowledgeToolOptions& o) {
  app.require_subcommand(1);
  app.fallthrough();
  auto scene_args = [&](CLI::App* cmd, bool required) {
    auto* in =
        cmd->add_option("scenes", o.inputs, "scene files, folders of them, rearrangement files, ScanNet scan folders");
    if (required) in->required();
    add_scene_rule_options(*cmd, o.rule);
    add_scene_options(*cmd, o.scene);
    add_scene_input_options(*cmd, o.input);
  };
  auto resolver_args = [&](CLI::App* cmd) {
    cmd->add_option(
        "--vectors", o.vectors, "word vectors for the resolver's embedding step, or none (default: the shipped ones)");
    cmd->add_option("--wordnet", o.wordnet,
        "WordNet 3.0 database folder, or none (default: $CSG_WORDNET_DIR, else /usr/share/wordnet)");
    cmd->add_flag("--json", o.as_json, "print JSON");
  };
  o.check = app.add_subcommand(
      "check", "coverage of nodes, targets, edges and ground-truth links by real texts, and of data sets' categories");
  scene_args(o.check, false);
  o.check->add_option("--names", o.name_lists,
      "[LABEL=]PATH of category names: a ProcTHOR asset database (.json), house lists (.jsonl[.gz] or a folder of "
      "them), a ScanNet label map (.tsv), a Spark-DSG label space (.yaml), or a text list");
  o.check->add_flag("--household", o.household,
      "add WordNet's household nouns, one data set per domain (the shipped knowledge/lists/wordnet-*.txt, made by "
      "scripts/kb-household-list.py)");
  o.check->add_option("--scannet-top", o.scannet_top, "ScanNet label maps: the N most frequent raw categories")
      ->capture_default_str();
  o.check->add_option("--knowledge", o.kb_files, "knowledge-base files, merged in order (default: the shipped ones)");
  o.check->add_option("--missing", o.list_missing, "list at most N missing categories and pairs (0 = all)")
      ->capture_default_str();
  resolver_args(o.check);
  o.pairs = app.add_subcommand("pairs", "count the category pairs that occur as Eq. 1 edges");
  scene_args(o.pairs, true);
  o.pairs->add_option("--top", o.top, "print the N most frequent pairs (0 = all)")->capture_default_str();
  o.pairs->add_option("--knowledge", o.kb_files, "mark the pairs this knowledge base has (default: the shipped one)");
  o.pairs->add_flag("--json", o.as_json, "print JSON");
  o.fill = app.add_subcommand("fill", "ask an LLM for the missing categories and top pairs, merge them into a file");
  scene_args(o.fill, true);
  o.fill->add_option("--knowledge", o.kb_files, "input knowledge-base files, merged in order")->required();
  o.fill->add_option("--out", o.fill_out, "knowledge-base file to write (atomically): the input plus the new entries")
      ->required();
  o.fill->add_option("--top", o.fill_top, "ask for the missing pairs among the N most frequent (0 = none)")
      ->capture_default_str();
  o.fill->add_flag("--dry-run", o.dry_run, "list what would be asked; ask nothing, write nothing");
  add_llm_options(*o.fill, o.llm);
  o.show = app.add_subcommand("show", "print a category entry (one name) or a pair entry (two names)");
  o.show->add_option("names", o.names, "category name, or two names for a pair")->required()->expected(1, 2);
  o.show->add_option("--knowledge", o.kb_files, "knowledge-base files (default: the shipped ones)");
  o.show
      ->add_option("--role", o.show_role,
          "resolve the name as a movable target, a stationary item or any (csg-localize: movable)")
      ->check(CLI::IsMember({"movable", "stationary", "any"}))
      ->capture_default_str();
  resolver_args(o.show);
}

void check_knowledge_options(KnowledgeToolOptions& o) {
  apply_scene_rule_options(o.rule, &o.input.load);
  apply_scene_input_options(o.input);
  apply_scene_options(o.scene, o.input.load);
}

int knowledge_show(const KnowledgeToolOptions& o) {
  const text::KnowledgeBase kb = load_knowledge_base(o.kb_files);
  for (std::size_t i = 0; i < o.names.size(); ++i)
    if (text::normalize_name(o.names[i]).empty())
      throw Error(ErrorCode::usage, "", "names[" + std::to_string(i) + "]", "empty category name");
  const text::ResolveRole role = o.show_role == "movable"      ? text::ResolveRole::movable
                                 : o.show_role == "stationary" ? text::ResolveRole::stationary
                                                               : text::ResolveRole::any;
  const auto [j, out] =
      o.names.size() == 2 ? text::describe_pair(text::normalize_name(o.names[0]), text::normalize_name(o.names[1]), kb)
                          : [&] {
                              const ResolverSetup rs(kb, o.vectors, o.wordnet);
                              return text::describe_category(o.names[0], *rs.resolver, role, rs.wordnet != nullptr);
                            }();
  std::cout << (o.as_json ? j.dump(1) + "\n" : out);
  return 0;
}

int knowledge_check(const KnowledgeToolOptions& o, const CommonOptions& common) {
  const io::LoadOptions& load = o.input.load;
  const EdgeRuleOptions& rule = o.rule.rule;
  std::vector<std::string> name_lists = o.name_lists;
  if (o.household) {
    const std::string any = default_data_path("knowledge/lists/wordnet-kitchenware.txt");
    if (any.empty())
      throw Error(ErrorCode::io, "knowledge/lists", "--household",
          "the shipped household lists are not installed (searched the shipped-data folders)");
    const std::filesystem::path dir = std::filesystem::path(any).parent_path();
    std::vector<std::string> found;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const std::string f = e.path().filename().string();
      if (f.starts_with("wordnet-") && f.ends_with(".txt")) found.push_back(f);
    }
    std::sort(found.begin(), found.end());
    for (const std::string& f : found)
      name_lists.push_back(
          f.substr(8, f.size() - 12) + "=" + (dir / f).string());  // "kitchenware=.../wordnet-kitchenware.txt"
  }
  if (o.inputs.empty() && name_lists.empty())
    throw Error(ErrorCode::usage, "", "scenes", "give scenes to check and/or --names lists");
  const text::KnowledgeBase kb = load_knowledge_base(o.kb_files);
  text::CoverageCounter total(kb, rule, load.limits);
  std::vector<text::DatasetNames> datasets;  // one per input: scenes give coverage and names, lists names
  int code = 0;
  for (const std::string& spec : o.inputs) {
    const auto [label, path] = label_spec(spec);
    text::CheckCounter acc(kb, rule, load.limits);
    const int c = accumulate_scenes(
        "csg-knowledge", expand_all("csg-knowledge", {path}), load, common.threads, common.fail_fast,
        [&] { return std::make_unique<text::CheckCounter>(kb, rule, load.limits); }, acc);
    if (!code) code = c;
    total.merge(acc.coverage);
    datasets.push_back({label, path, acc.names.names()});
  }
  for (const std::string& spec : name_lists) {
    const auto [label, path] = label_spec(spec);
    datasets.push_back({label, path, {}});
    for (auto& n : io::dataset_names(path, o.scannet_top, load.limits))
      datasets.back().names.push_back({std::move(n), text::ResolveRole::any});
  }
  const ResolverSetup rs(kb, o.vectors, o.wordnet);
  const auto report = text::CheckReport::make(
      total.report(), datasets, *rs.resolver, kb.source(), rs.wordnet ? rs.wordnet->directory() : "");
  std::cout << (o.as_json ? report.to_json(o.list_missing).dump(1) + "\n" : report.to_text(o.list_missing));
  return code;
}

namespace {
/// The Eq. 1 pairs of every scene of the inputs, and the batch's exit code in `code`.
text::PairCounter pair_counts(const KnowledgeToolOptions& o, const CommonOptions& common, int& code) {
  const io::LoadOptions& load = o.input.load;
  text::PairCounter counter(o.rule.rule, load.limits);
  code = accumulate_scenes(
      "csg-knowledge", expand_all("csg-knowledge", o.inputs), load, common.threads, common.fail_fast,
      [&] { return std::make_unique<text::PairCounter>(o.rule.rule, load.limits); }, counter);
  return counter;
}
}  // namespace

int knowledge_pairs(const KnowledgeToolOptions& o, const CommonOptions& common) {
  int code = 0;
  const text::PairCounter counter = pair_counts(o, common, code);
  // Marking is optional for pairs: without a knowledge base the counts alone are printed.
  std::unique_ptr<text::KnowledgeBase> kb;
  if (!o.kb_files.empty() ||
      (!default_data_path(kShippedCategories).empty() && !default_data_path(kShippedPairs).empty()))
    kb = std::make_unique<text::KnowledgeBase>(load_knowledge_base(o.kb_files));
  std::cout << text::pairs_report(counter.result(), counter.scenes(), o.top, kb.get(), o.as_json);
  return code;
}

int knowledge_fill(const KnowledgeToolOptions& o, const CommonOptions& common) {
  // --out is the input plus the new entries: it may not be one of the inputs (a failed write
  // would leave neither), nor a scene.
  RunFiles files;
  files.inputs(o.kb_files)
      .inputs(o.inputs)
      .input(o.input.load.asset_db)
      .input(o.input.load.scannet_labels)
      .input(o.scene.labels);
  if (!o.dry_run) files.output("--out", o.fill_out);
  files.check();
  int code = 0;
  const text::PairCounter counter = pair_counts(o, common, code);
  if (code != 0) return code;  // counts from a partial scene set would ask for the wrong pairs
#if CSG_WITH_LLM
  text::KnowledgeBase kb = text::KnowledgeBase::load(o.kb_files);
  const llm::FillPlan plan = llm::plan_fill(kb, counter.result(), o.fill_top);
  if (o.dry_run) return std::cout << plan.to_text(), 0;
  llm::ChatClient client(llm_config(o.llm));
  const llm::FillResult r = llm::fill(kb, client, plan);
  kb.save(o.fill_out);
  std::cout << "added " << plan.categories.size() << " categories and " << plan.pairs.size() << " pairs (" << r.asked
            << " asked, " << r.cached << " from the cache); wrote " << o.fill_out << "\n";
#endif
  return 0;
}

}  // namespace csg::tools
