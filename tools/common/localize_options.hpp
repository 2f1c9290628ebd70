#pragma once
// The option groups of csg-localize (and the model / knowledge files csg-search shares), their
// checks, and what they load: the Localizer, the job list, the LLM configuration.

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/localize_jobs.hpp"
#include "common/options.hpp"
#include "common/scenes.hpp"
#include "csg/io/load.hpp"
#include "csg/localizer.hpp"

namespace csg::text {
struct KnowledgeBundle;
}

namespace csg::tools {

/// Everything csg-localize takes besides the common options.
struct LocalizeToolOptions {
  std::vector<std::string> inputs, targets;
  std::string model, preset = "auto", out, svg, robot_text, format = "auto";
  LlmOptions llm_opts;  ///< the --llm-* group (any of them implies --llm)
  DataOptions files;    ///< --vectors, --knowledge, --wordnet
  io::LoadOptions load;
  SceneOptions scene;
  LocalizeOptions localize;
  long long top = 5;
  bool quiet = false, llm = false;
  std::vector<std::string> known;  ///< --known: ids of movable objects to mark known
  bool known_all = false;          ///< --known-all
  std::optional<Vec2> robot;       ///< --robot, parsed by check_localize_options()
};
void add_localize_options(CLI::App& app, LocalizeToolOptions& o);
/// Error(usage) naming the option for a bad value; parses --robot, --format and --top into
/// `robot`, `load` and `localize`.
void check_localize_options(LocalizeToolOptions& o);
/// The jobs of the inputs: `.jsonl` lists (io::read_localize_jobs) and scene files / folders
/// with --target; Error(usage) when a scene input has no target.
std::vector<io::LocalizeJob> localize_jobs(const LocalizeToolOptions& o, const std::string& tool);
/// Error(usage) when -o or --svg would overwrite one of the run's inputs (a job list, a scene, the
/// model, vectors, knowledge, WordNet, label or asset files; through links too) or -o and --svg
/// name one file (RunFiles::check()).
void check_localize_files(const LocalizeToolOptions& o, const std::vector<io::LocalizeJob>& jobs);
/// The Localizer of --model and the knowledge files (also completes `o.load` from the scene options).
Localizer load_localizer(LocalizeToolOptions& o);
/// Checks --llm / --llm-config and CSG_LLM_* (docs/llm.md) once, before the workers start;
/// Error(unsupported) for either option in a build without the LLM component.
void check_llm_options(const LocalizeToolOptions& o);
/// `request` as csg-localize resolves it: with --llm, by the LLM (one client per thread), else
/// by the Localizer's rule-based resolver.
TargetQuery resolve_request(const LocalizeToolOptions& o, const Localizer& loc, const std::string& request);
/// The options of one scene: --preset "auto" picks the ProcTHOR multi-room preset for a scene
/// with several rooms, else the AI2-THOR one.
LocalizeOptions localize_options_for(const LocalizeToolOptions& o, const Scene& scene);

/// The record csg-localize prints in place of a target that names no category.
nlohmann::ordered_json unresolved_record(const std::string& scene_id, const std::string& request, const Error& e);
/// The text summary of one localization on stderr (request, category, top-3 items and goals).
std::string localize_summary(const std::string& scene_id, const std::string& request, const LocalizeResult& r);
/// Reports the targets that named nothing (one error line each, then a count) and returns the
/// exit code given `code` of the batch.
int report_unresolved(const std::string& tool, const std::vector<std::vector<std::string>>& unresolved, int code);

}  // namespace csg::tools
