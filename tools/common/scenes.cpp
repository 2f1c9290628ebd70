#include "common/scenes.hpp"

#include "csg/text/bundle.hpp"

#include <spdlog/spdlog.h>

#include <memory>

#include "common/batch.hpp"
#include "common/data_path.hpp"
#include "csg/io/lines.hpp"
#include "csg/shipped.hpp"
#include "csg/text/knowledge.hpp"

namespace csg::tools {

void add_scene_options(CLI::App& app, SceneOptions& opts) {
  app.add_option("--unknown-assets", opts.unknown_assets,
         "ProcTHOR assets missing from the asset database: import (category from objectType, default box), "
         "skip or error")
      ->check(CLI::IsMember({"import", "skip", "error"}))
      ->capture_default_str();
  app.add_option("--labels", opts.labels,
      "Spark-DSG label names: Hydra label-space YAML (label_names) or a label,name CSV "
      "(default: the graph's own label space)");
}

namespace {
void apply_load_options(const SceneOptions& opts, io::LoadOptions& load) {
  if (!io::parse_unknown_assets(opts.unknown_assets, load.unknown_assets))
    throw Error(
        ErrorCode::usage, "", "--unknown-assets", "expected import, skip or error, got '" + opts.unknown_assets + "'");
  load.labels = opts.labels;
}
}  // namespace

void apply_scene_options(
    const SceneOptions& opts, io::LoadOptions& load, const std::shared_ptr<const text::KnowledgeBundle>& knowledge) {
  apply_load_options(opts, load);
  // Aliasing: the roles keep the whole bundle alive, and share its parsed knowledge base.
  load.category_role = text::category_role(std::shared_ptr<const text::KnowledgeBase>(knowledge, &knowledge->kb));
}

void apply_scene_options(const SceneOptions& opts, io::LoadOptions& load, const std::vector<std::string>& knowledge) {
  apply_load_options(opts, load);
  std::vector<std::string> files = knowledge;
  if (files.empty()) {
    const std::string categories = default_data_path(::csg::shipped_files::kCategories);
    if (categories.empty()) {
      spdlog::debug("no shipped knowledge base found: category roles come from the built-in list");
      return;
    }
    files.push_back(categories);
  }
  load.category_role = text::category_role(std::make_shared<const text::KnowledgeBase>(
      text::KnowledgeBase::load(files, text::MergePolicy::error, load.limits)));
}

void for_each_scene(io::SceneLoader& loader, const std::string& path, bool fail_fast,
    const std::function<void(const Scene&, const io::SceneInfo&)>& f) {
  if (!io::is_json_lines_path(path)) {
    loader.for_each(path, [&](Scene&& s, const io::SceneInfo& info) { f(s, info); });
    return;
  }
  std::size_t lines = 0;
  auto line_failed = [&](const Error& e) {
    if (fail_fast) throw e;
    record_part(&e);
  };
  try {
    loader.for_each(
        path,
        [&](Scene&& s, const io::SceneInfo& info) {
          ++lines;
          try {
            f(s, info);
          } catch (const Error& e) {
            // The error of one house names its line, as a parse error of that line would.
            line_failed(e.file() == path ? e.with_file(path + ":" + std::to_string(info.line)) : e);
            return;
          }
          record_part();
        },
        [&](const Error& e) {
          ++lines;
          line_failed(e);
        });
  } catch (const Error& e) {
    if (fail_fast || lines == 0) throw;
    record_part(&e);  // the lines before it were processed: keep them
  }
}

std::vector<Scene> load_scenes(io::SceneLoader& loader, const std::string& path, bool fail_fast) {
  std::vector<Scene> out;
  for_each_scene(loader, path, fail_fast, [&](const Scene& s, const io::SceneInfo&) { out.push_back(s); });
  return out;
}

std::vector<Scene> load_all(const char* tool, const std::vector<std::string>& inputs, const io::LoadOptions& load,
    const char* option, const std::function<bool(const Scene&)>& keep) {
  std::vector<std::string> files;
  for (const std::string& in : inputs)
    for (std::string& f : expand_inputs_noted(tool, in)) files.push_back(std::move(f));
  if (files.empty())
    throw Error(ErrorCode::usage, inputs.empty() ? "" : inputs.front(), option, "no scene files found");
  io::SceneLoader loader(load);
  std::vector<Scene> scenes;
  for (const std::string& f : files)
    for (Scene& s : loader.load(f))
      if (!keep || keep(s)) scenes.push_back(std::move(s));
  return scenes;
}

}  // namespace csg::tools
