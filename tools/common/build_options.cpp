#include "common/build_options.hpp"

#include <memory>
#include <sstream>

#include "csg/edge_rule.hpp"
#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/graph_json.hpp"
#include "csg/io/scene_json.hpp"
#include "csg/io/spark_dsg.hpp"

namespace csg::tools {

void add_build_options(CLI::App& app, BuildToolOptions& o) {
  app.add_option("inputs", o.inputs, "scene files, folders of them, or ScanNet scan folders")->required();
  app.add_option("-o,--output", o.output, "write the scenes (--to): a .json file (one scene) or a folder");
  app.add_option("--to", o.to, "output format of -o: csg-scene or spark-dsg")
      ->check(CLI::IsMember({"csg-scene", "spark-dsg"}))
      ->capture_default_str();
  app.add_option("--graph", o.graph_out, "write the graph + ground-truth links: a .json file (one scene) or a folder");
  add_scene_input_options(app, o.input, /*overrides=*/true);
  add_scene_rule_options(app, o.rule);
  app.add_option("--summary", o.summary, "summary format: text, json or none")
      ->check(CLI::IsMember({"text", "json", "none"}));
  add_scene_options(app, o.scene);
}

void check_build_options(BuildToolOptions& o) {
  apply_scene_rule_options(o.rule, &o.input.load);
  apply_scene_input_options(o.input);
  apply_scene_options(o.scene, o.input.load);
}

std::string build_input(const BuildToolOptions& o, const Shard& shard, OutputClaims& claims, const std::string& file,
    std::size_t i, bool fail_fast, io::GraphSummary& total) {
  const io::LoadOptions& load = o.input.load;
  const EdgeRuleOptions& rule = o.rule.rule;
  // One loader per worker thread: its caches (asset database, base rooms) are not shared.
  thread_local std::unique_ptr<io::SceneLoader> loader;
  if (!loader) loader = std::make_unique<io::SceneLoader>(load);
  std::ostringstream out;
  std::size_t scene_no = 0;
  for_each_scene(*loader, file, fail_fast, [&](const Scene& s, const io::SceneInfo& info) {
    const std::size_t seq = scene_no++;
    // A streamed input gives an unknown number of scenes: name its outputs per scene.
    const std::size_t n_scenes = info.count == 0 ? 2 : info.count;
    if (!shard.keeps(i, seq)) {
      // Another --shard's scene: its output names are taken all the same, so that two runs never
      // write one file (room/1 and room_1 in two shards).
      if (!o.output.empty()) claims.reserve(output_file(o.output, s.id, ".json", n_scenes, file), i, seq, s.id, file);
      if (!o.graph_out.empty())
        claims.reserve(output_file(o.graph_out, s.id, ".graph.json", n_scenes, file), i, seq, s.id, file);
      return;
    }
    // A graph without nodes leaves the localizer nothing to rank: refuse it by name.
    if (s.count(Role::stationary) == 0)
      throw Error(ErrorCode::invalid, file, "objects",
          s.objects.empty() ? "the scene has no objects"
                            : "the scene has no stationary item (the graph would have no nodes)");
    const SceneGraph g = build_graph_with_known(s, rule, load.limits);  // known movables after the items
    if (!o.output.empty()) {
      const std::string at = output_file(o.output, s.id, ".json", n_scenes, file);
      claims.write(at, i, seq, s.id, file, [&] {
        if (o.to == "spark-dsg")
          io::save_spark_dsg(s, at);
        else
          io::save_scene(s, at);
      });
    }
    if (!o.graph_out.empty()) {
      const auto doc = io::graph_to_json(s, g, ground_truth_all(s, g, rule), rule, load.limits);
      const std::string at = output_file(o.graph_out, s.id, ".graph.json", n_scenes, file);
      claims.write(at, i, seq, s.id, file, [&] { io::write_file_atomic(at, doc.dump(1) + "\n"); });
    }
    const io::GraphSummary one = io::GraphSummary::of(s, g, info);
    total += one;
    if (o.summary == "text")
      out << printable(s.id) << ": " << one.text() << '\n';
    else if (o.summary == "json")
      out << one.to_json(s.id, file, info.line).dump() << '\n';
  });
  return out.str();
}

}  // namespace csg::tools
