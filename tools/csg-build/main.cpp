// csg-build: reads scenes in any supported format, writes csg-scene files and (on request) the
// commonsense scene graph with every movable object's ground-truth links, and prints a summary.
#include <iostream>
#include <sstream>

#include "common/options.hpp"
#include "common/scenes.hpp"
#include "common/shard.hpp"
#include "common/tool.hpp"
#include "csg/edge_rule.hpp"
#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/graph_json.hpp"
#include "csg/io/graph_summary.hpp"
#include "csg/io/scene_json.hpp"
#include "csg/io/spark_dsg.hpp"

using namespace csg;

int main(int argc, char** argv) {
  CLI::App app{"Builds commonsense scene graphs (paper Eq. 1) from scenes in any supported format.", "csg-build"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  tools::SceneOptions scene_opts;

  std::vector<std::string> inputs;
  std::string output, graph_out, summary = "text", to = "csg-scene";
  tools::SceneInputOptions input;
  io::LoadOptions& load = input.load;
  tools::SceneRuleOptions scene;
  app.add_option("inputs", inputs, "scene files, folders of them, or ScanNet scan folders")->required();
  app.add_option("-o,--output", output, "write the scenes (--to): a .json file (one scene) or a folder");
  app.add_option("--to", to, "output format of -o: csg-scene or spark-dsg")
      ->check(CLI::IsMember({"csg-scene", "spark-dsg"}))
      ->capture_default_str();
  app.add_option("--graph", graph_out, "write the graph + ground-truth links: a .json file (one scene) or a folder");
  tools::add_scene_input_options(app, input, /*overrides=*/true);
  tools::add_scene_rule_options(app, scene);
  app.add_option("--summary", summary, "summary format: text, json or none")
      ->check(CLI::IsMember({"text", "json", "none"}));
  tools::add_scene_options(app, scene_opts);
  tools::Shard shard;
  tools::add_shard_option(app, shard);

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    tools::apply_scene_rule_options(scene, &load);
    const EdgeRuleOptions& rule = scene.rule;
    tools::apply_scene_input_options(input);
    tools::apply_scene_options(scene_opts, load);

    const std::vector<std::string> files = tools::expand_all("csg-build", inputs);
    // Every output file is claimed before it is written: an output that is an input, or two
    // scenes whose outputs share a name, are reported, never silently overwritten.
    tools::OutputClaims claims;
    tools::claim_inputs(claims, files, output, graph_out, "--graph");
    std::vector<io::GraphSummary> totals(files.size());
    const auto results = tools::run_items(files.size(), common.threads, common.fail_fast, [&](std::size_t i) {
      // One loader per worker thread: its caches (asset database, base rooms) are not shared.
      thread_local std::unique_ptr<io::SceneLoader> loader;
      if (!loader) loader = std::make_unique<io::SceneLoader>(load);
      std::ostringstream out;
      std::size_t scene_no = 0;
      tools::for_each_scene(*loader, files[i], common.fail_fast, [&](const Scene& s, const io::SceneInfo& info) {
        const std::size_t seq = scene_no++;
        if (!shard.keeps(i, seq)) return;  // another --shard's scene
        // A graph without nodes leaves the localizer nothing to rank: refuse it by name.
        if (s.count(Role::stationary) == 0)
          throw Error(ErrorCode::invalid, files[i], "objects",
              s.objects.empty() ? "the scene has no objects"
                                : "the scene has no stationary item (the graph would have no nodes)");
        const SceneGraph g = build_graph(s, rule, load.limits);
        // A streamed input gives an unknown number of scenes: name its outputs per scene.
        const std::size_t n_scenes = info.count == 0 ? 2 : info.count;
        if (!output.empty()) {
          const std::string at = tools::output_file(output, s.id, ".json", n_scenes, files[i]);
          claims.write(at, i, seq, s.id, files[i], [&] {
            if (to == "spark-dsg")
              io::save_spark_dsg(s, at);
            else
              io::save_scene(s, at);
          });
        }
        if (!graph_out.empty()) {
          const auto doc = io::graph_to_json(s, g, ground_truth_all(s, g, rule), rule, load.limits);
          const std::string at = tools::output_file(graph_out, s.id, ".graph.json", n_scenes, files[i]);
          claims.write(at, i, seq, s.id, files[i], [&] { io::write_file_atomic(at, doc.dump(1) + "\n"); });
        }
        const io::GraphSummary one = io::GraphSummary::of(s, g, info);
        totals[i] += one;
        if (summary == "text")
          out << tools::printable(s.id) << ": " << one.text() << '\n';
        else if (summary == "json")
          out << one.to_json(s.id, files[i], info.line).dump() << '\n';
      });
      return out.str();
    });
    const int code = tools::claims_exit_code(
        claims, "csg-build", results, common.fail_fast, tools::report_items("csg-build", results, common.fail_fast));
    io::GraphSummary sum;
    for (const io::GraphSummary& t : totals) sum += t;
    if (summary == "text" && sum.scenes > 1) std::cout << "total: " << sum.scenes << " scenes, " << sum.text() << '\n';
    return code;
  });
}
