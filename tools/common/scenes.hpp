#pragma once
// Reading scenes in the tools: the loading options every scene-reading tool shares (on top of its
// own --format, --asset-db, ...), and streaming an input's scenes so that one bad house of a
// JSON Lines file fails only that house.

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/batch.hpp"
#include "csg/io/load.hpp"

namespace csg::text {
struct KnowledgeBundle;
}

namespace csg::tools {

/// Scene-loading options shared by csg-build, csg-localize, csg-search and csg-knowledge.
struct SceneOptions {
  std::string unknown_assets = "import";  ///< ProcTHOR assets missing from the database: import, skip or error
  std::string labels;                     ///< Spark-DSG label file (Hydra label-space YAML or label,name CSV)
};

/// Adds --unknown-assets and --labels to `app` (a tool or one of its subcommands).
void add_scene_options(CLI::App& app, SceneOptions& opts);

/// Completes `load` from `opts`: the unknown-asset policy, the label file, and the category roles
/// of the knowledge base — the files `knowledge` when given, else the shipped
/// knowledge/categories.json, else (not found) the built-in list of io/roles.hpp.
/// Throws Error(usage) for a bad --unknown-assets value; the knowledge base's own errors as they are.
void apply_scene_options(
    const SceneOptions& opts, io::LoadOptions& load, const std::vector<std::string>& knowledge = {});
/// The same with the category roles of a knowledge bundle already loaded, so that a tool that
/// loads one (csg-localize) parses its knowledge files once.
void apply_scene_options(
    const SceneOptions& opts, io::LoadOptions& load, const std::shared_ptr<const text::KnowledgeBundle>& knowledge);

/// Calls `f` for every scene of `path` as `loader` streams it. For a JSON Lines input each line is
/// a part of the running item (record_part): a bad line, or a csg::Error that `f` throws for the
/// scene of a line, fails only that line; so does an error of the whole file (a truncated gzip
/// stream) once some lines were read, so that their output stays. With `fail_fast` such errors
/// are thrown instead. Other errors are thrown (the item fails).
void for_each_scene(io::SceneLoader& loader, const std::string& path, bool fail_fast,
    const std::function<void(const Scene&, const io::SceneInfo&)>& f);

/// Every scene of the files of `inputs` (expand_inputs_noted() for `tool`) that `keep` accepts
/// (all when empty). Error(usage) naming the first input and `option` when no file is found.
std::vector<Scene> load_all(const char* tool, const std::vector<std::string>& inputs, const io::LoadOptions& load,
    const char* option, const std::function<bool(const Scene&)>& keep = {});

/// for_each_scene() collecting the scenes, for tools that need all scenes of an input at once.
std::vector<Scene> load_scenes(io::SceneLoader& loader, const std::string& path, bool fail_fast);

/// Runs `acc.add(scene)` over every scene of `files` on `threads` workers; each file gets its own
/// accumulator (made by `make`), merged into `total` in file order so that the result does not
/// depend on the thread count. Returns the batch exit code (report_items() for `tool`).
template <class Acc, class Make>
int accumulate_scenes(const char* tool, const std::vector<std::string>& files, const io::LoadOptions& load,
    unsigned threads, bool fail_fast, Make make, Acc& total) {
  std::vector<std::unique_ptr<Acc>> parts(files.size());
  const auto results = run_items(files.size(), threads, fail_fast, [&](std::size_t i) {
    thread_local std::unique_ptr<io::SceneLoader> loader;
    if (!loader) loader = std::make_unique<io::SceneLoader>(load);
    auto acc = make();
    for_each_scene(*loader, files[i], fail_fast, [&](const Scene& s, const io::SceneInfo&) { acc->add(s); });
    parts[i] = std::move(acc);
    return std::string();
  });
  for (auto& p : parts)
    if (p) total.merge(*p);
  return report_items(tool, results, fail_fast);
}

}  // namespace csg::tools
