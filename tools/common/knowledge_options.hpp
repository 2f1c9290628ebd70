#pragma once
// The subcommands of csg-knowledge, their options, and the work of each: check (coverage of
// scenes and name lists), pairs (Eq. 1 pair counts), fill (an LLM fills what is missing) and show
// (one entry).

#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>
#include <vector>

#include "common/options.hpp"
#include "common/scenes.hpp"
#include "common/tool.hpp"

namespace csg::tools {

/// Everything csg-knowledge takes besides the common options; the subcommands share the scene
/// options.
struct KnowledgeToolOptions {
  std::vector<std::string> inputs, kb_files, name_lists, names;
  SceneRuleOptions rule;
  SceneInputOptions input;
  SceneOptions scene;
  LlmOptions llm;
  bool as_json = false, dry_run = false, household = false;
  std::size_t list_missing = 20, scannet_top = 200, top = 500, fill_top = 500;
  std::string vectors, wordnet, fill_out, show_role = "any";
  CLI::App *check = nullptr, *pairs = nullptr, *fill = nullptr, *show = nullptr;  ///< set by add_knowledge_options()
};
/// Adds the subcommands check, pairs, fill and show (one is required) and their options to `app`.
void add_knowledge_options(CLI::App& app, KnowledgeToolOptions& o);
/// Completes the scene-loading options of check, pairs and fill; Error(usage) for a bad value.
void check_knowledge_options(KnowledgeToolOptions& o);

/// show: prints the entry of one name (resolved as --role) or of a pair; returns the exit code.
int knowledge_show(const KnowledgeToolOptions& o);
/// check: prints the coverage report of the scenes and --names lists; returns the batch's exit code.
int knowledge_check(const KnowledgeToolOptions& o, const CommonOptions& common);
/// pairs: prints the pair counts of the scenes, marked with the pairs of the knowledge base when
/// one is given or shipped; returns the batch's exit code.
int knowledge_pairs(const KnowledgeToolOptions& o, const CommonOptions& common);
/// fill: asks the LLM for the missing categories and top pairs of the scenes (--dry-run: lists
/// them) and writes --out; nothing when a scene failed. Returns the exit code.
int knowledge_fill(const KnowledgeToolOptions& o, const CommonOptions& common);

}  // namespace csg::tools
