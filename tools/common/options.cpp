#include "common/options.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "common/batch.hpp"
#include "csg/io/lines.hpp"

#include "common/data_path.hpp"
#include "csg/error.hpp"

namespace csg::tools {

std::string shipped(const std::string& given, const char* relative, const char* option) {
  if (!given.empty()) return given;
  std::string p = default_data_path(relative);
  if (p.empty())
    throw Error(ErrorCode::io, relative, option,
        std::string("not found in the shipped data; pass ") + option + " or set CSG_SHARE_DIR");
  return p;
}

std::pair<std::string, std::string> split_named(
    const std::string& spec, const char* option, const std::string& default_name) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) return {default_name, spec};
  if (eq == 0 || eq + 1 == spec.size())
    throw Error(ErrorCode::usage, "", option, "expected NAME=VALUE, got '" + spec + "'");
  return {spec.substr(0, eq), spec.substr(eq + 1)};
}

std::pair<std::string, std::string> dataset_spec(const std::string& spec, const char* option) {
  std::filesystem::path p(spec);
  if (p.filename().empty()) p = p.parent_path();
  return split_named(spec, option, p.stem().string());
}

std::vector<std::string> expand_all(const char* tool, const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& in : inputs)
    for (std::string& f : expand_inputs_noted(tool, in)) files.push_back(std::move(f));
  if (files.empty()) throw Error(ErrorCode::usage, inputs.empty() ? "" : inputs.front(), "", "no scene files found");
  return files;
}

std::string output_file(
    const std::string& out, const std::string& id, const char* suffix, std::size_t n_scenes, const std::string& input) {
  if (names_json_file(out)) {
    if (n_scenes != 1)
      throw Error(ErrorCode::usage, input, "",
          "gives " + std::to_string(n_scenes) + " scenes; pass a folder, not a .json file, as the output");
    return out;
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw Error(ErrorCode::io, out, "", "cannot create the output folder: " + ec.message());
  return (std::filesystem::path(out) / (file_name_for_id(id) + suffix)).string();
}

void claim_inputs(OutputClaims& claims, const std::vector<std::string>& files, const std::string& output,
    const std::string& second, const char* second_option) {
  namespace fs = std::filesystem;
  // The same folder for both is fine (X.json and X.graph.json); the same file is not.
  if (!output.empty() && output == second && names_json_file(output))
    throw Error(ErrorCode::usage, "", second_option,
        "-o and " + std::string(second_option) + " name the same path '" + output + "'; give them different ones");
  for (const std::string& f : files) {
    claims.add_input(f);
    for (const std::string& o : {output, second})
      if (!o.empty() && names_json_file(o) && fs::exists(o) && fs::exists(f) && fs::equivalent(o, f))
        throw Error(ErrorCode::usage, f, "", "is also the output '" + o + "'; writing it would overwrite the input");
  }
  for (const std::string& f : files)
    if (io::is_json_lines_path(f) && names_json_file(output))
      throw Error(ErrorCode::usage, f, "",
          "a JSON Lines file gives one scene per line; pass a folder, not a .json file, as the output");
}

int claims_exit_code(
    const OutputClaims& claims, const char* tool, const std::vector<ItemResult>& results, bool fail_fast, int code) {
  const std::size_t collided = claims.report(tool);
  if (collided == 0) return code;
  std::cerr << tool << ": " << collided << " output" << (collided == 1 ? "" : "s")
            << " not written: name collision or an input as output\n";
  std::size_t scenes = 0;
  for (const auto& r : results) scenes += std::max<std::size_t>(r.parts, 1);
  // Like any failed input: its own code alone or with --fail-fast, else 1 (the batch went on).
  if (code == 0) code = (fail_fast || scenes <= 1) ? static_cast<int>(ErrorCode::invalid) : 1;
  return code;
}

double parse_number(const std::string& text, const char* option) {
  double v = 0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || p != text.data() + text.size() || text.empty() || !std::isfinite(v))
    throw Error(ErrorCode::usage, "", option, "expected a number, got '" + text + "'");
  return v;
}

void add_format_option(CLI::App& app, std::string& format) {
  app.add_option("--format", format, "input format: " + io::format_names())->capture_default_str();
}

void apply_format_option(const std::string& format, io::LoadOptions& load) {
  io::check_format(format, "--format");
  load.format = format;
}

void add_importer_options(CLI::App& app, io::LoadOptions& load) {
  app.add_option(
      "--asset-db", load.asset_db, "ProcTHOR asset-database.json (default: found next to or above the house)");
  app.add_option(
      "--ithor-rooms", load.ithor_rooms, "folder of iTHOR FloorPlan*_physics.json (rearrangement base rooms)");
  app.add_option("--scannet-labels", load.scannet_labels, "scannetv2-labels.combined.tsv (ScanNet scan folders)");
}

void add_scene_rule_options(CLI::App& app, SceneRuleOptions& opts, bool format) {
  if (format) add_format_option(app, opts.format);
  app.add_option("--d-thre", opts.rule.d_thre, "Eq. 1 distance threshold in metres")->capture_default_str();
  app.add_option("--metric", opts.metric, "Eq. 1 distance: center-3d, center-floor or box-gap")->capture_default_str();
  app.add_flag("--no-nearest", opts.no_nearest, "disable Eq. 1's nearest-item fallback (clause 3)");
}

void apply_scene_rule_options(SceneRuleOptions& opts, io::LoadOptions* load) {
  if (load) apply_format_option(opts.format, *load);
  if (!parse_distance_metric(opts.metric, opts.rule.metric))
    throw Error(ErrorCode::usage, "", "--metric", "unknown metric '" + opts.metric + "'");
  if (!(opts.rule.d_thre > 0.0 && opts.rule.d_thre < 1000.0))
    throw Error(ErrorCode::usage, "", "--d-thre", "must be in (0, 1000) m");
  opts.rule.nearest_fallback = !opts.no_nearest;
}

bool names_json_file(const std::string& out) {
  if (out.size() < 5) return false;
  std::string ext = out.substr(out.size() - 5);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".json";
}

void add_data_inputs(RunFiles& files, const DataOptions& opts) {
  files.input(opts.vectors.empty() ? default_data_path(kShippedVectors) : opts.vectors);
  if (opts.knowledge.empty()) {
    files.input(default_data_path(kShippedCategories)).input(default_data_path(kShippedPairs));
  } else {
    files.inputs(opts.knowledge);
  }
  try {
    if (const std::string wd = wordnet_dir(opts.wordnet); !wd.empty())
      for (const char* f : {"/index.noun", "/data.noun", "/noun.exc"}) files.input(wd + f);
  } catch (const Error&) {
    // A bad --wordnet is reported where the database is opened.
  }
}

void add_data_options(CLI::App& app, DataOptions& opts) {
  app.add_option("--vectors", opts.vectors, "word vectors the models were trained with (default: the shipped ones)");
  app.add_option(
      "--knowledge", opts.knowledge, "knowledge-base files, merged in order (default: the shipped categories + pairs)");
  app.add_option("--wordnet", opts.wordnet,
      "WordNet 3.0 database folder for resolving names the knowledge base lacks, or none "
      "(default: $CSG_WORDNET_DIR, else /usr/share/wordnet if installed)");
}

void resolve_data_paths(DataOptions& opts) {
  opts.vectors = shipped(opts.vectors, kShippedVectors, "--vectors");
  if (opts.knowledge.empty())
    opts.knowledge = {shipped("", kShippedCategories, "--knowledge"), shipped("", kShippedPairs, "--knowledge")};
}

std::shared_ptr<const text::KnowledgeBundle> load_knowledge(DataOptions& opts, const Limits& limits) {
  resolve_data_paths(opts);
  return text::KnowledgeBundle::load(opts.vectors, opts.knowledge, limits, wordnet_dir(opts.wordnet));
}

void add_scene_input_options(CLI::App& app, SceneInputOptions& o, bool overrides) {
  add_importer_options(app, o.load);
  if (overrides) {
    app.add_option("--room-type", o.load.room_type, "override the room type of single-room inputs");
    app.add_flag("--keep-structural", o.load.keep_structural, "keep AI2-THOR Floor entries as objects");
  }
  app.add_option("--episodes", o.load.episode_last,
      "rearrangement: use episodes 0..N of each room; Housekeep: of each file (default: all)");
  app.add_option("--poses", o.poses, "rearrangement: start, target or both")
      ->check(CLI::IsMember({"start", "target", "both"}));
}

void apply_scene_input_options(SceneInputOptions& o) {
  o.load.poses_start = o.poses != "target";
  o.load.poses_target = o.poses != "start";
}

text::KnowledgeBase load_knowledge_base(std::vector<std::string> files) {
  if (files.empty()) {
    for (const char* rel : {kShippedCategories, kShippedPairs}) {
      std::string p = default_data_path(rel);
      if (p.empty()) {
        std::string where;
        for (const std::string& d : data_search_dirs()) where += (where.empty() ? "" : ", ") + d;
        throw Error(ErrorCode::io, rel, "--knowledge",
            "the shipped knowledge base was not found (searched: " + where +
                "); pass --knowledge FILE or set CSG_SHARE_DIR");
      }
      files.push_back(std::move(p));
    }
  }
  return text::KnowledgeBase::load(files);
}

ResolverSetup::ResolverSetup(
    const text::KnowledgeBase& kb, const std::string& vectors_path, const std::string& wordnet_option) {
  const std::string vp = vectors_path.empty() ? default_data_path(kShippedVectors) : vectors_path;
  if (vectors_path != "none" && !vp.empty()) {
    vectors = std::make_unique<text::VectorTable>(text::VectorTable::load(vp));
    encoder = std::make_unique<text::SentenceEncoder>(*vectors);
  }
  const std::string wd = wordnet_dir(wordnet_option);
  if (!wd.empty()) wordnet = text::WordNet::open(wd);
  resolver = std::make_unique<text::Resolver>(kb, encoder.get(), wordnet);
}

std::pair<std::string, std::string> label_spec(const std::string& spec) {
  if (const auto eq = spec.find('='); eq != std::string::npos && eq > 0 && spec.find('/') > eq)
    return {spec.substr(0, eq), spec.substr(eq + 1)};
  std::string stem = spec;
  while (stem.size() > 1 && stem.back() == '/') stem.pop_back();
  if (const auto sl = stem.rfind('/'); sl != std::string::npos) stem = stem.substr(sl + 1);
  return {stem, spec};
}

bool LlmOptions::given() const noexcept {
  return !config_file.empty() || !base_url.empty() || !model.empty() || !cache_dir.empty() || timeout_s > 0 ||
         max_attempts > 0 || offline;
}

void add_llm_options(CLI::App& app, LlmOptions& opts) {
  app.add_option("--llm-config", opts.config_file,
      "LLM config JSON (docs/llm.md); the environment and the flags below override it");
  app.add_option("--llm-base-url", opts.base_url, "server root, e.g. http://127.0.0.1:8080");
  app.add_option("--llm-model", opts.model, "model name");
  app.add_option("--llm-cache-dir", opts.cache_dir, "reply cache folder (a second run is offline)");
  app.add_option("--llm-timeout", opts.timeout_s, "whole-request limit per attempt, seconds");
  app.add_option("--llm-max-attempts", opts.max_attempts, "tries per request (1 = no retry)");
  app.add_flag("--llm-offline", opts.offline, "answer only from the cache");
}

bool llm_available() noexcept { return CSG_WITH_LLM != 0; }

void require_llm(const char* option) {
  if (!llm_available())
    throw Error(ErrorCode::unsupported, "", option,
        "this build of libcsg has no LLM support (configured with -DCSG_WITH_LLM=OFF)");
}

#if CSG_WITH_LLM
llm::LlmConfig llm_config(const LlmOptions& opts) {
  llm::LlmConfig cfg = opts.config_file.empty() ? llm::LlmConfig{} : llm::load_llm_config(opts.config_file);
  llm::apply_llm_env(cfg);
  if (!opts.base_url.empty()) cfg.base_url = opts.base_url;
  if (!opts.model.empty()) cfg.model = opts.model;
  if (!opts.cache_dir.empty()) cfg.cache_dir = opts.cache_dir;
  if (opts.timeout_s > 0) cfg.timeout_s = opts.timeout_s;
  if (opts.max_attempts > 0) cfg.max_attempts = opts.max_attempts;
  if (opts.offline) cfg.offline = true;
  llm::validate(cfg, opts.config_file.empty() ? "llm options" : opts.config_file);
  return cfg;
}
#endif

}  // namespace csg::tools
