#pragma once
// The option groups several tools share, declared once so that a flag means the same in every
// tool: the scene group (--format, --metric, --d-thre, --no-nearest), the data paths (--vectors,
// --knowledge, --wordnet, the shipped defaults) and the LLM group (--llm-*), which a build
// without LLM support (CSG_WITH_LLM=OFF) still declares so that it can refuse it clearly.

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/batch.hpp"
#include "common/run_files.hpp"
#include "csg/edge_rule.hpp"
#include "csg/io/load.hpp"
#include "csg/limits.hpp"
#include "csg/shipped.hpp"
#include "csg/text/bundle.hpp"

#if CSG_WITH_LLM
#include "csg/llm/client.hpp"
#endif

namespace csg::tools {

/// The shipped data files the tools default to (tools/common/data_path.hpp finds them).
inline constexpr const char* kShippedVectors = ::csg::shipped_files::kVectors;
inline constexpr const char* kShippedCategories = ::csg::shipped_files::kCategories;
inline constexpr const char* kShippedPairs = ::csg::shipped_files::kPairs;
inline constexpr const char* kShippedModel = ::csg::shipped_files::kModel;
inline constexpr const char* kShippedNocsModel = ::csg::shipped_files::kModelNocs;
inline constexpr const char* kShippedPrior = ::csg::shipped_files::kCooccurrence;

/// `given` when not empty, else the shipped file `relative`; Error(io) naming `relative` and
/// `option` when it is not installed.
std::string shipped(const std::string& given, const char* relative, const char* option);

/// NAME=VALUE as (NAME, VALUE); a bare VALUE as (`default_name`, VALUE). Error(usage) naming
/// `option` for an empty NAME or VALUE.
std::pair<std::string, std::string> split_named(
    const std::string& spec, const char* option, const std::string& default_name);

/// A data set given as [NAME=]PATH: (NAME, PATH), NAME defaulting to the file or folder name
/// without its extension.
std::pair<std::string, std::string> dataset_spec(const std::string& spec, const char* option);

// --- output ----------------------------------------------------------------------------------

/// The scene files of `inputs` (expand_inputs_noted() for `tool`); Error(usage) naming the first
/// input when there is none.
std::vector<std::string> expand_all(const char* tool, const std::vector<std::string>& inputs);

/// Where one scene's output goes: `out` ending in .json is that file (only valid when the input
/// gives one scene, `n_scenes`); anything else a folder, created if needed, holding
/// file_name_for_id(id) + `suffix`. Error(usage / io) naming `input` or the folder otherwise.
std::string output_file(
    const std::string& out, const std::string& id, const char* suffix, std::size_t n_scenes, const std::string& input);

/// Refuses, before anything is written, outputs that would overwrite an input: marks every file
/// of `files` as an input of `claims`, and throws Error(usage) naming the file when one of
/// `outputs` (.json files) is that file or when a JSON Lines input would go to one .json file.
/// Two outputs naming the same .json file are Error(usage) naming `second_option`.
void claim_inputs(OutputClaims& claims, const std::vector<std::string>& files, const std::string& output,
    const std::string& second, const char* second_option);

/// The exit code of a batch that wrote through `claims`: `code` as report_items() gave it, or,
/// when some output was not written (reported here on stderr), the code of a failed input.
int claims_exit_code(
    const OutputClaims& claims, const char* tool, const std::vector<ItemResult>& results, bool fail_fast, int code);

/// `text` as a finite number; Error(usage) naming `option` otherwise.
double parse_number(const std::string& text, const char* option);

/// How scenes are read and linked (Eq. 1).
struct SceneRuleOptions {
  std::string format = "auto";       ///< input format (an io::importers() name or "auto")
  std::string metric = "center-3d";  ///< Eq. 1 distance metric
  bool no_nearest = false;           ///< disables Eq. 1's nearest-item clause
  EdgeRuleOptions rule;              ///< filled by apply_scene_rule_options()
};

/// --format, declared once for every scene-reading tool: its help lists the importer table's names.
void add_format_option(CLI::App& app, std::string& format);
/// Parses --format into `load.format`; Error(usage) "unknown format '<s>'" naming --format.
void apply_format_option(const std::string& format, io::LoadOptions& load);
/// The options an importer reads besides the path, declared once for every scene-reading tool:
/// --asset-db (ProcTHOR), --ithor-rooms (rearrangement), --scannet-labels (ScanNet).
void add_importer_options(CLI::App& app, io::LoadOptions& load);

/// Adds --metric, --d-thre, --no-nearest and (with `format`) --format to `app`.
void add_scene_rule_options(CLI::App& app, SceneRuleOptions& opts, bool format = true);
/// Checks the values and completes `opts.rule` (and `load.format` when given); Error(usage)
/// naming the option for an unknown format or metric or a threshold outside (0, 1000) m.
void apply_scene_rule_options(SceneRuleOptions& opts, io::LoadOptions* load = nullptr);

/// Where scenes come from and how their inputs are read: --asset-db, --ithor-rooms,
/// --scannet-labels, --episodes, --poses (and --room-type, --keep-structural with `overrides`).
struct SceneInputOptions {
  io::LoadOptions load;
  std::string poses = "both";  ///< rearrangement: start, target or both
};
void add_scene_input_options(CLI::App& app, SceneInputOptions& opts, bool overrides = false);
/// Completes `opts.load` from the flags (the poses).
void apply_scene_input_options(SceneInputOptions& opts);

/// Where the knowledge bundle comes from.
struct DataOptions {
  std::string vectors;                 ///< word-vector file; empty: the shipped one
  std::vector<std::string> knowledge;  ///< knowledge-base files merged in order; empty: the shipped ones
  std::string wordnet;                 ///< WordNet folder or "none"; empty: found (data_path.hpp)
};

/// True when `out` names a .json file (any letter case: "-o f.JSON" is a file, not a folder).
bool names_json_file(const std::string& out);

/// Adds --vectors, --knowledge and --wordnet to `app`.
void add_data_options(CLI::App& app, DataOptions& opts);
/// The vector file and knowledge files of `opts`, shipped defaults filled in.
void resolve_data_paths(DataOptions& opts);
/// Records the files `opts` reads (the shipped ones filled in, WordNet's three files) as inputs of `files`.
void add_data_inputs(RunFiles& files, const DataOptions& opts);
/// Loads the bundle of `opts` (resolve_data_paths() first).
std::shared_ptr<const text::KnowledgeBundle> load_knowledge(DataOptions& opts, const Limits& limits = {});

/// The knowledge base of `files` (merged in order), or the shipped categories + pairs; Error(io)
/// listing the folders searched when the shipped ones are not installed.
text::KnowledgeBase load_knowledge_base(std::vector<std::string> files);

/// A resolver over `kb` (text/resolver.hpp) with the word vectors of `vectors` ("none": none;
/// empty: the shipped ones when installed) and the WordNet database of `wordnet` (wordnet_dir()).
struct ResolverSetup {
  std::unique_ptr<text::VectorTable> vectors;
  std::unique_ptr<text::SentenceEncoder> encoder;
  std::shared_ptr<const text::WordNet> wordnet;
  std::unique_ptr<text::Resolver> resolver;
  ResolverSetup(const text::KnowledgeBase& kb, const std::string& vectors, const std::string& wordnet);
};

/// [LABEL=]PATH of csg-knowledge: (LABEL, PATH), LABEL defaulting to the last path component. An
/// '=' after a '/' belongs to the path.
std::pair<std::string, std::string> label_spec(const std::string& spec);

/// The --llm-* flags; they become an llm::LlmConfig where the build has LLM support.
struct LlmOptions {
  std::string config_file;  ///< --llm-config
  std::string base_url, model, cache_dir;
  double timeout_s = 0;
  int max_attempts = 0;
  bool offline = false;
  /// True when any --llm-* option was given.
  bool given() const noexcept;
};

/// Adds --llm-config, --llm-base-url, --llm-model, --llm-cache-dir, --llm-timeout,
/// --llm-max-attempts and --llm-offline to `app`.
void add_llm_options(CLI::App& app, LlmOptions& opts);
/// True when libcsg was built with its LLM component.
bool llm_available() noexcept;
/// Error(unsupported) naming `option` when this build has no LLM support; nothing otherwise.
void require_llm(const char* option);

#if CSG_WITH_LLM
/// The config of --llm-config (else the defaults), then CSG_LLM_* from the environment, then the
/// --llm-* flags; validated (Error naming the config file or "llm options").
llm::LlmConfig llm_config(const LlmOptions& opts);
#endif

}  // namespace csg::tools
