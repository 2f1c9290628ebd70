// csg-knowledge: the commonsense knowledge base (docs/knowledge-format.md) against a set of
// scenes: coverage report (check), Eq. 1 pair counts (pairs), LLM fill of what is missing (fill),
// and one entry (show).
#include <iostream>
#include <memory>

#include "common/data_path.hpp"
#include "common/options.hpp"
#include "common/scenes.hpp"
#include "common/tool.hpp"
#include "csg/error.hpp"
#include "csg/io/category_names.hpp"
#include "csg/text/knowledge_report.hpp"
#include "csg/text/tokenize.hpp"
#if CSG_WITH_LLM
#include "csg/llm/fill.hpp"
#endif

using namespace csg;

int main(int argc, char** argv) {
  CLI::App app{"The commonsense knowledge base against a set of scenes (docs/knowledge-format.md).", "csg-knowledge"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  app.require_subcommand(1);
  app.fallthrough();
  std::vector<std::string> inputs, kb_files, name_lists, names;
  tools::SceneRuleOptions rule;
  tools::SceneInputOptions input;
  tools::SceneOptions scene;
  tools::LlmOptions llm_opts;
  bool as_json = false, dry_run = false;
  std::size_t list_missing = 20, scannet_top = 200, top = 500, fill_top = 500;
  std::string vectors_path, wordnet_option, fill_out, show_role = "any";
  auto scene_args = [&](CLI::App* cmd, bool required) {
    auto* o =
        cmd->add_option("scenes", inputs, "scene files, folders of them, rearrangement files, ScanNet scan folders");
    if (required) o->required();
    tools::add_scene_rule_options(*cmd, rule);
    tools::add_scene_options(*cmd, scene);
    tools::add_scene_input_options(*cmd, input);
  };
  auto resolver_args = [&](CLI::App* cmd) {
    cmd->add_option("--vectors", vectors_path,
        "word vectors for the resolver's embedding step, or none (default: the shipped ones)");
    cmd->add_option("--wordnet", wordnet_option,
        "WordNet 3.0 database folder, or none (default: $CSG_WORDNET_DIR, else /usr/share/wordnet)");
    cmd->add_flag("--json", as_json, "print JSON");
  };
  auto* check = app.add_subcommand(
      "check", "coverage of nodes, targets, edges and ground-truth links by real texts, and of data sets' categories");
  scene_args(check, false);
  check->add_option("--names", name_lists,
      "[LABEL=]PATH of category names: a ProcTHOR asset database (.json), house lists (.jsonl[.gz] or a folder of "
      "them), a ScanNet label map (.tsv), a Spark-DSG label space (.yaml), or a text list");
  check->add_option("--scannet-top", scannet_top, "ScanNet label maps: the N most frequent raw categories")
      ->capture_default_str();
  check->add_option("--knowledge", kb_files, "knowledge-base files, merged in order (default: the shipped ones)");
  check->add_option("--missing", list_missing, "list at most N missing categories and pairs (0 = all)")
      ->capture_default_str();
  resolver_args(check);
  auto* pairs = app.add_subcommand("pairs", "count the category pairs that occur as Eq. 1 edges");
  scene_args(pairs, true);
  pairs->add_option("--top", top, "print the N most frequent pairs (0 = all)")->capture_default_str();
  pairs->add_option("--knowledge", kb_files, "mark the pairs this knowledge base has (default: the shipped one)");
  pairs->add_flag("--json", as_json, "print JSON");
  auto* fill =
      app.add_subcommand("fill", "ask an LLM for the missing categories and top pairs, merge them into a file");
  scene_args(fill, true);
  fill->add_option("--knowledge", kb_files, "input knowledge-base files, merged in order")->required();
  fill->add_option("--out", fill_out, "knowledge-base file to write (atomically): the input plus the new entries")
      ->required();
  fill->add_option("--top", fill_top, "ask for the missing pairs among the N most frequent (0 = none)")
      ->capture_default_str();
  fill->add_flag("--dry-run", dry_run, "list what would be asked; ask nothing, write nothing");
  tools::add_llm_options(*fill, llm_opts);
  auto* show = app.add_subcommand("show", "print a category entry (one name) or a pair entry (two names)");
  show->add_option("names", names, "category name, or two names for a pair")->required()->expected(1, 2);
  show->add_option("--knowledge", kb_files, "knowledge-base files (default: the shipped ones)");
  show->add_option(
          "--role", show_role, "resolve the name as a movable target, a stationary item or any (csg-localize: movable)")
      ->check(CLI::IsMember({"movable", "stationary", "any"}))
      ->capture_default_str();
  resolver_args(show);

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    if (*fill) tools::require_llm("fill");
    if (*show) {
      const text::KnowledgeBase kb = tools::load_knowledge_base(kb_files);
      for (std::size_t i = 0; i < names.size(); ++i)
        if (text::normalize_name(names[i]).empty())
          throw Error(ErrorCode::usage, "", "names[" + std::to_string(i) + "]", "empty category name");
      const text::ResolveRole role = show_role == "movable"      ? text::ResolveRole::movable
                                     : show_role == "stationary" ? text::ResolveRole::stationary
                                                                 : text::ResolveRole::any;
      const auto [j, out] =
          names.size() == 2 ? text::describe_pair(text::normalize_name(names[0]), text::normalize_name(names[1]), kb)
                            : [&] {
                                const tools::ResolverSetup rs(kb, vectors_path, wordnet_option);
                                return text::describe_category(names[0], *rs.resolver, role, rs.wordnet != nullptr);
                              }();
      std::cout << (as_json ? j.dump(1) + "\n" : out);
      return 0;
    }
    tools::apply_scene_rule_options(rule, &input.load);
    tools::apply_scene_input_options(input);
    tools::apply_scene_options(scene, input.load);
    const io::LoadOptions& load = input.load;
    if (*check) {
      if (inputs.empty() && name_lists.empty())
        throw Error(ErrorCode::usage, "", "scenes", "give scenes to check and/or --names lists");
      const text::KnowledgeBase kb = tools::load_knowledge_base(kb_files);
      text::CoverageCounter total(kb, rule.rule, load.limits);
      std::vector<text::DatasetNames> datasets;  // one per input: scenes give coverage and names, lists names
      int code = 0;
      for (const std::string& spec : inputs) {
        const auto [label, path] = tools::label_spec(spec);
        text::CheckCounter acc(kb, rule.rule, load.limits);
        const int c = tools::accumulate_scenes(
            "csg-knowledge", tools::expand_all("csg-knowledge", {path}), load, common.threads, common.fail_fast,
            [&] { return std::make_unique<text::CheckCounter>(kb, rule.rule, load.limits); }, acc);
        if (!code) code = c;
        total.merge(acc.coverage);
        datasets.push_back({label, path, acc.names.names()});
      }
      for (const std::string& spec : name_lists) {
        const auto [label, path] = tools::label_spec(spec);
        datasets.push_back({label, path, {}});
        for (auto& n : io::dataset_names(path, scannet_top, load.limits))
          datasets.back().names.push_back({std::move(n), text::ResolveRole::any});
      }
      const tools::ResolverSetup rs(kb, vectors_path, wordnet_option);
      const auto report = text::CheckReport::make(
          total.report(), datasets, *rs.resolver, kb.source(), rs.wordnet ? rs.wordnet->directory() : "");
      std::cout << (as_json ? report.to_json(list_missing).dump(1) + "\n" : report.to_text(list_missing));
      return code;
    }
    text::PairCounter counter(rule.rule, load.limits);
    const int code = tools::accumulate_scenes(
        "csg-knowledge", tools::expand_all("csg-knowledge", inputs), load, common.threads, common.fail_fast,
        [&] { return std::make_unique<text::PairCounter>(rule.rule, load.limits); }, counter);
    if (*pairs) {
      // Marking is optional for pairs: without a knowledge base the counts alone are printed.
      std::unique_ptr<text::KnowledgeBase> kb;
      if (!kb_files.empty() || (!tools::default_data_path(tools::kShippedCategories).empty() &&
                                   !tools::default_data_path(tools::kShippedPairs).empty()))
        kb = std::make_unique<text::KnowledgeBase>(tools::load_knowledge_base(kb_files));
      std::cout << text::pairs_report(counter.result(), counter.scenes(), top, kb.get(), as_json);
      return code;
    }
    if (code != 0) return code;  // counts from a partial scene set would ask for the wrong pairs
#if CSG_WITH_LLM
    text::KnowledgeBase kb = text::KnowledgeBase::load(kb_files);
    const llm::FillPlan plan = llm::plan_fill(kb, counter.result(), fill_top);
    if (dry_run) return std::cout << plan.to_text(), 0;
    llm::ChatClient client(tools::llm_config(llm_opts));
    const llm::FillResult r = llm::fill(kb, client, plan);
    kb.save(fill_out);
    std::cout << "added " << plan.categories.size() << " categories and " << plan.pairs.size() << " pairs (" << r.asked
              << " asked, " << r.cached << " from the cache); wrote " << fill_out << "\n";
#endif
    return 0;
  });
}
