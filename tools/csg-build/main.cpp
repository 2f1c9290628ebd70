// csg-build: reads scenes in any supported format, writes csg-scene files and (on request) the
// commonsense scene graph with every movable object's ground-truth links, and prints a summary.
#include <filesystem>
#include <iostream>
#include <sstream>

#include "common/batch.hpp"
#include "common/scenes.hpp"
#include "common/shard.hpp"
#include "common/tool.hpp"
#include "csg/edge_rule.hpp"
#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/graph_json.hpp"
#include "csg/io/lines.hpp"
#include "csg/io/load.hpp"
#include "csg/io/scene_json.hpp"
#include "csg/io/spark_dsg.hpp"

namespace fs = std::filesystem;
using namespace csg;

namespace {

struct Totals {
  std::size_t scenes = 0, rooms = 0, stationary = 0, movable = 0, edges = 0, distance = 0, receptacle = 0, nearest = 0;
  std::size_t unknown_imported = 0, unknown_skipped = 0;
};

/// Where one scene's output goes: `out` ending in .json is a file (only valid for one scene),
/// anything else a folder.
std::string output_path(const std::string& out, const std::string& id, const char* suffix, std::size_t n_scenes,
                        const std::string& input) {
  if (out.ends_with(".json")) {
    if (n_scenes != 1)
      throw Error(ErrorCode::usage, input, "",
                  "gives " + std::to_string(n_scenes) + " scenes; pass a folder, not a .json file, as the output");
    return out;
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw Error(ErrorCode::io, out, "", "cannot create the output folder: " + ec.message());
  return (fs::path(out) / (tools::file_stem(id) + suffix)).string();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Builds commonsense scene graphs (paper Eq. 1) from scenes in any supported format.", "csg-build"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  tools::SceneOptions scene_opts;

  std::vector<std::string> inputs;
  std::string format = "auto", output, graph_out, metric = "center-3d", summary = "text", to = "csg-scene";
  io::LoadOptions load;
  EdgeRuleOptions rule;
  bool no_nearest = false;
  std::string poses = "both";
  app.add_option("inputs", inputs, "scene files, folders of them, or ScanNet scan folders")->required();
  app.add_option("--format", format, "input format: auto, csg-scene, ithor, procthor, rearrangement, scannet, spark-dsg")
      ->capture_default_str();
  app.add_option("-o,--output", output, "write the scenes (--to): a .json file (one scene) or a folder");
  app.add_option("--to", to, "output format of -o: csg-scene or spark-dsg")
      ->check(CLI::IsMember({"csg-scene", "spark-dsg"}))
      ->capture_default_str();
  app.add_option("--graph", graph_out, "write the graph + ground-truth links: a .json file (one scene) or a folder");
  app.add_option("--asset-db", load.asset_db, "ProcTHOR asset-database.json (default: found next to or above the house)");
  app.add_option("--ithor-rooms", load.ithor_rooms, "folder of iTHOR FloorPlan*_physics.json (rearrangement base rooms)");
  app.add_option("--scannet-labels", load.scannet_labels, "scannetv2-labels.combined.tsv (ScanNet scans)");
  app.add_option("--room-type", load.room_type, "override the room type of single-room inputs");
  app.add_flag("--keep-structural", load.keep_structural, "keep AI2-THOR Floor entries as objects");
  app.add_option("--episodes", load.episode_last, "rearrangement: use episodes 0..N of each room (default: all)");
  app.add_option("--poses", poses, "rearrangement: start, target or both")->check(CLI::IsMember({"start", "target", "both"}));
  app.add_option("--d-thre", rule.d_thre, "Eq. 1 distance threshold in metres")->capture_default_str();
  app.add_option("--metric", metric, "Eq. 1 distance: center-3d, center-floor or box-gap")->capture_default_str();
  app.add_flag("--no-nearest", no_nearest, "disable Eq. 1's nearest-item fallback (clause 3)");
  app.add_option("--summary", summary, "summary format: text, json or none")->check(CLI::IsMember({"text", "json", "none"}));
  tools::add_scene_options(app, scene_opts);
  tools::Shard shard;
  tools::add_shard_option(app, shard);

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    if (!io::parse_input_format(format, load.format)) throw Error(ErrorCode::usage, "", "--format", "unknown format '" + format + "'");
    if (!parse_distance_metric(metric, rule.metric)) throw Error(ErrorCode::usage, "", "--metric", "unknown metric '" + metric + "'");
    rule.nearest_fallback = !no_nearest;
    load.poses_start = poses != "target";
    load.poses_target = poses != "start";
    tools::apply_scene_options(scene_opts, load);

    // The same folder for both is fine (X.json and X.graph.json); the same file is not.
    if (!output.empty() && output == graph_out && output.ends_with(".json"))
      throw Error(ErrorCode::usage, "", "--graph", "-o and --graph name the same path '" + output + "'; give them different ones");
    std::vector<std::string> files;
    for (const std::string& in : inputs)
      for (std::string& f : tools::expand_inputs_noted("csg-build", in)) files.push_back(std::move(f));
    if (files.empty()) throw Error(ErrorCode::usage, inputs.front(), "", "no scene files found");
    // Every output file is claimed before it is written: an output that is an input, or two
    // scenes whose outputs share a name, are reported, never silently overwritten.
    tools::OutputClaims claims;
    for (const std::string& f : files) {
      claims.add_input(f);
      for (const std::string& o : {output, graph_out})
        if (!o.empty() && o.ends_with(".json") && fs::exists(o) && fs::exists(f) && fs::equivalent(o, f))
          throw Error(ErrorCode::usage, f, "", "is also the output '" + o + "'; writing it would overwrite the input");
    }
    for (const std::string& f : files)
      if (io::is_json_lines_path(f) && output.ends_with(".json"))
        throw Error(ErrorCode::usage, f, "", "a JSON Lines file gives one scene per line; pass a folder, not a .json file, as the output");

    std::vector<Totals> totals(files.size());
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
                      s.objects.empty() ? "the scene has no objects" : "the scene has no stationary item (the graph would have no nodes)");
        const SceneGraph g = build_graph(s, rule, load.limits);
        const ReasonCounts rc = g.reason_counts();
        // A streamed input gives an unknown number of scenes: name its outputs per scene.
        const std::size_t n_scenes = info.count == 0 ? 2 : info.count;
        if (!output.empty()) {
          const std::string at = output_path(output, s.id, ".json", n_scenes, files[i]);
          claims.write(at, i, seq, s.id, files[i], [&] {
            if (to == "spark-dsg") io::save_spark_dsg(s, at);
            else io::save_scene(s, at);
          });
        }
        if (!graph_out.empty()) {
          const auto doc = io::graph_to_json(s, g, ground_truth_all(s, g, rule), rule, load.limits);
          const std::string at = output_path(graph_out, s.id, ".graph.json", n_scenes, files[i]);
          claims.write(at, i, seq, s.id, files[i], [&] { io::write_file_atomic(at, doc.dump(1) + "\n"); });
        }
        const std::size_t unknown = info.unknown_assets_imported, skipped = info.unknown_assets_skipped;
        Totals& t = totals[i];
        ++t.scenes;
        t.rooms += s.rooms.size();
        t.stationary += g.num_nodes();
        t.movable += s.count(Role::movable);
        t.edges += g.num_edges() / 2;
        t.distance += rc.distance;
        t.receptacle += rc.receptacle;
        t.nearest += rc.nearest;
        t.unknown_imported += unknown;
        t.unknown_skipped += skipped;
        if (summary == "text") {
          out << tools::printable(s.id) << ": rooms " << s.rooms.size() << ", stationary " << g.num_nodes() << ", movable "
              << s.count(Role::movable) << ", edges " << g.num_edges() / 2 << " (distance " << rc.distance
              << ", receptacle " << rc.receptacle << ", nearest " << rc.nearest << ")";
          // Only houses with assets the database lacks say so, so other summaries keep their form.
          if (unknown + skipped > 0) out << ", unknown assets " << unknown << " imported, " << skipped << " skipped";
          out << '\n';
        } else if (summary == "json") {
          io::ordered_json j = {{"scene", s.id}, {"input", files[i]}, {"rooms", s.rooms.size()},
                                {"stationary", g.num_nodes()}, {"movable", s.count(Role::movable)},
                                {"edges", g.num_edges() / 2},
                                {"reasons", {{"distance", rc.distance}, {"receptacle", rc.receptacle}, {"nearest", rc.nearest}}}};
          if (info.line > 0) j["line"] = info.line;
          if (unknown + skipped > 0) j["unknown_assets"] = {{"imported", unknown}, {"skipped", skipped}};
          out << j.dump() << '\n';
        }
      });
      return out.str();
    });
    int code = tools::report_items("csg-build", results, common.fail_fast);
    if (const std::size_t collided = claims.report("csg-build"); collided > 0) {
      std::cerr << "csg-build: " << collided << " output" << (collided == 1 ? "" : "s")
                << " not written: name collision or an input as output\n";
      std::size_t scenes = 0;
      for (const auto& r : results) scenes += std::max<std::size_t>(r.parts, 1);
      // Like any failed input: its own code alone or with --fail-fast, else 1 (the batch went on).
      if (code == 0) code = (common.fail_fast || scenes <= 1) ? static_cast<int>(ErrorCode::invalid) : 1;
    }
    Totals sum;
    for (const Totals& t : totals) {
      sum.scenes += t.scenes; sum.rooms += t.rooms; sum.stationary += t.stationary; sum.movable += t.movable;
      sum.edges += t.edges; sum.distance += t.distance; sum.receptacle += t.receptacle; sum.nearest += t.nearest;
      sum.unknown_imported += t.unknown_imported; sum.unknown_skipped += t.unknown_skipped;
    }
    if (summary == "text" && sum.scenes > 1) {
      std::cout << "total: " << sum.scenes << " scenes, rooms " << sum.rooms << ", stationary " << sum.stationary
                << ", movable " << sum.movable << ", edges " << sum.edges << " (distance " << sum.distance
                << ", receptacle " << sum.receptacle << ", nearest " << sum.nearest << ")";
      if (sum.unknown_imported + sum.unknown_skipped > 0)
        std::cout << ", unknown assets " << sum.unknown_imported << " imported, " << sum.unknown_skipped << " skipped";
      std::cout << '\n';
    }
    return code;
  });
}
