// csg-localize: where to look for a target (paper Sec. IV): scores the scene's items with CSG-TL,
// ranks square regions by Eq. 5–7 and prints the next goal. One scene and one target print one
// JSON document; several print JSON Lines, one per (scene, target), in input order.
#include <atomic>
#include <iostream>
#include <optional>
#include <sstream>

#include "common/batch.hpp"
#include "common/localize_options.hpp"
#include "common/ordered_output.hpp"
#include "common/scenes.hpp"
#include "common/shard.hpp"
#include "common/tool.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/lines.hpp"
#include "csg/localizer.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/viz/localization.hpp"

using namespace csg;

int main(int argc, char** argv) {
  CLI::App app{"Localizes a target object in scenes with CSG-TL and ranks where to look (Eq. 5-7).", "csg-localize"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  tools::LocalizeToolOptions opt;
  tools::add_localize_options(app, opt);
  tools::Shard shard;
  tools::add_shard_option(app, shard);

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    tools::check_localize_options(opt);
    const std::vector<io::LocalizeJob> jobs = tools::localize_jobs(opt, "csg-localize");
    tools::check_localize_files(opt, jobs);  // no output onto an input, before anything is loaded
    const Localizer& base = tools::keep_until_exit(tools::load_localizer(opt));
    tools::check_llm_options(opt);

    std::string first_svg;
    std::atomic<std::size_t> localized{0};
    // A JSON Lines input holds any number of scenes: its results are always JSON Lines.
    const bool single = jobs.size() == 1 && jobs[0].targets.size() == 1 && !io::is_json_lines_path(jobs[0].scene);
    // Targets that named nothing, per job: reported after the run; the job's other targets and
    // every other job are still answered (docs/localize-format.md, "Error records").
    std::vector<std::vector<std::string>> unresolved(jobs.size());
    // -o: records stream into the output's temporary file in input order (a ProcTHOR-10K file in
    // the memory of one record); without -o they are printed at the end, in order.
    std::optional<tools::OrderedOutput> ordered;
    if (!opt.out.empty()) ordered.emplace(opt.out, jobs.size());
    const auto localize_job = [&](std::size_t i) {
      thread_local std::unique_ptr<io::SceneLoader> loader;
      if (!loader) loader = std::make_unique<io::SceneLoader>(opt.load);
      thread_local std::unique_ptr<Localizer> loc;  // shares the loaded model; own scene and workspace
      if (!loc) loc = std::make_unique<Localizer>(base.fork());
      std::ostringstream os, summary;
      const auto put = [&](const std::string& record) {
        if (ordered)
          ordered->append(i, record);
        else
          os << record;
      };
      std::size_t scene_no = 0;
      tools::for_each_scene(*loader, jobs[i].scene, common.fail_fast, [&](const Scene& scene, const io::SceneInfo&) {
        if (!shard.keeps(i, scene_no++)) return;  // another --shard's scene
        loc->options() = tools::localize_options_for(opt, scene);
        try {
          if (opt.known.empty() && !opt.known_all) {
            loc->prepare(scene);
          } else {
            Scene with_known = scene;
            mark_known(with_known, opt.known, opt.known_all, jobs[i].scene, "--known");
            loc->prepare(std::move(with_known));
          }
        } catch (const Error& e) {
          // The grid and the graph name the scene by its id: name its file too.
          if (e.file() == scene.id && scene.id != jobs[i].scene)
            throw e.with_file(jobs[i].scene + " (scene '" + scene.id + "')");
          throw;
        }
        if (loc->scene().graph.num_stationary() == 0)
          throw Error(ErrorCode::invalid, jobs[i].scene, "objects", "the scene has no stationary item to search near");
        std::vector<TargetQuery> queries;
        for (const auto& t : jobs[i].targets) queries.push_back(tools::resolve_request(opt, *loc, t));
        // Several targets of one scene are scored together (Localizer::score_targets).
        std::vector<TargetQuery> described;
        for (const TargetQuery& q : queries)
          if (q.described) described.push_back(q);
        loc->score_targets(described);
        for (std::size_t k = 0; k < jobs[i].targets.size(); ++k) {
          const std::string& t = jobs[i].targets[k];
          const TargetQuery& q = queries[k];
          // Nothing of the request says what the thing is (no category, WordNet noun or known
          // word): any ranking would be noise, so say so instead of guessing.
          if (!q.described) {
            const Error e(ErrorCode::invalid, jobs[i].scene, "target",
                "'" + t + "' says nothing the knowledge base, WordNet or the word vectors know");
            if (single || common.fail_fast) throw e;
            put(tools::unresolved_record(scene.id, t, e).dump() + "\n");
            unresolved[i].push_back(e.what());
            continue;
          }
          const LocalizeResult r = loc->localize(q, jobs[i].robot);
          ++localized;
          put(to_json(r, loc->scene(), loc->options()).dump(single ? 2 : -1) + "\n");
          if (!opt.svg.empty() && i == 0 && first_svg.empty()) first_svg = viz::localization_svg(r, loc->scene());
          if (!opt.quiet) summary << tools::localize_summary(scene.id, t, r);
        }
      });
      if (!opt.quiet) std::cerr << summary.str();
      return os.str();
    };
    const auto results = tools::run_items(jobs.size(), common.threads, common.fail_fast, [&](std::size_t i) {
      try {
        std::string out = localize_job(i);
        if (ordered) ordered->finish(i, true);
        return out;
      } catch (...) {
        if (ordered) ordered->finish(i, false);
        throw;
      }
    });
    // The output file is replaced only by a run that produced something: when every input failed
    // (or --fail-fast stopped the run) the previous output stays as it was.
    const bool write_outputs = tools::batch_output_wanted(results, common.fail_fast);
    if (ordered && write_outputs) ordered->commit();  // else the previous output stays
    if (!opt.svg.empty() && !first_svg.empty() && write_outputs) {
      io::write_file_atomic(opt.svg, first_svg);
      // One picture of several localizations: say which one, not nothing.
      if (localized > 1)
        std::cerr << "csg-localize: warning: --svg " << tools::printable(opt.svg)
                  << " draws the first localization only (of the first input's first target); " << localized - 1
                  << " other" << (localized == 2 ? " was" : "s were") << " not drawn\n";
    }
    return tools::report_unresolved(
        "csg-localize", unresolved, tools::report_items("csg-localize", results, common.fail_fast));
  });
}
