// csg-search: runs object-search episodes (docs/method.md §6) on scenes for a set of policies and
// reports SR / SPL per room type; one JSON line per episode; an SVG of one trajectory.
#include <atomic>
#include <iostream>
#include <mutex>
#include <sstream>

#include "common/batch.hpp"
#include "common/scenes.hpp"
#include "common/search_options.hpp"
#include "common/shard.hpp"
#include "common/tool.hpp"
#include "csg/error.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/search/runner.hpp"

using namespace csg;

int main(int argc, char** argv) {
  CLI::App app{"Runs object-search episodes (CSG-OS and baselines) and reports SR / SPL per room type.", "csg-search"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  tools::SearchToolOptions opt;
  tools::add_search_options(app, opt);
  tools::Shard shard;
  tools::add_shard_option(app, shard);

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    if (!opt.summarize.empty()) return tools::summarize_search(opt);
    if (opt.inputs.empty()) throw Error(ErrorCode::usage, "", "inputs", "no scene input given (or --summarize FILES)");
    tools::check_search_options(opt);
    std::vector<std::string> files;
    for (const std::string& in : opt.inputs)
      for (std::string& f : tools::expand_inputs_noted("csg-search", in)) files.push_back(std::move(f));
    if (files.empty()) throw Error(ErrorCode::usage, opt.inputs.front(), "", "no scene files found");
    tools::check_search_files(opt, files);  // no output onto an input, before anything is loaded
    std::shared_ptr<const text::KnowledgeBundle> kb;
    const search::PolicyScorers scorers = tools::load_scorers(opt, kb);
    if (opt.svg_policy.empty()) opt.svg_policy = search::to_string(opt.kinds.front());
    const auto svg_kind = search::parse_policy_kind(opt.svg_policy);
    if (!opt.svg.empty() && (!svg_kind || std::find(opt.kinds.begin(), opt.kinds.end(), *svg_kind) == opt.kinds.end()))
      throw Error(ErrorCode::usage, "", "--svg-policy", "'" + opt.svg_policy + "' is not one of --policies");
    if (svg_kind) opt.svg_kind = *svg_kind;

    std::vector<tools::SearchInputOutput> outputs(files.size());
    std::atomic<std::size_t> done{0};
    std::mutex err_mutex;
    const auto results = tools::run_items(files.size(), common.threads, common.fail_fast, [&](std::size_t i) {
      thread_local std::unique_ptr<io::SceneLoader> loader;
      if (!loader) loader = std::make_unique<io::SceneLoader>(opt.load);
      // Streamed: a JSON Lines file of any size holds one house in memory at a time.
      std::string lines;
      std::size_t si = 0;
      tools::for_each_scene(*loader, files[i], common.fail_fast, [&](const Scene& truth, const io::SceneInfo&) {
        const std::size_t k = si++;
        if (!shard.keeps(i, k)) return;  // another --shard's scene
        search::DrawRequest draw;
        draw.scene = !opt.svg.empty() && (opt.svg_scene.empty() ? (i == 0 && k == 0) : truth.id == opt.svg_scene);
        draw.episode = opt.svg_episode;
        draw.policy = opt.svg_kind;
        search::SceneRun run = search::run_scene_episodes(
            truth, opt.kinds, scorers, kb ? kb->resolver.get() : nullptr, opt.run, draw, files[i]);
        lines += run.jsonl;
        auto& rows = outputs[i].rows;
        rows.insert(rows.end(), run.rows.begin(), run.rows.end());
        if (!run.svg.empty()) outputs[i].svg = std::move(run.svg);
        if (!opt.quiet) {
          const std::lock_guard<std::mutex> lock(err_mutex);
          std::cerr << "csg-search: [" << done.load() + 1 << "/" << files.size() << "] " << tools::printable(truth.id)
                    << ": " << run.episodes << " episodes x " << opt.kinds.size() << " policies\n";
        }
      });
      ++done;
      return lines;
    });
    return tools::finish_search(opt, results, outputs, common.fail_fast);
  });
}
