// csg-search: runs object-search episodes (method.md §6) on scenes for a set of policies and
// reports SR / SPL per room type; one JSON line per episode; an SVG of one trajectory.
#include <atomic>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>

#include "common/batch.hpp"
#include "common/scenes.hpp"
#include "common/data_path.hpp"
#include "common/tool.hpp"
#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/load.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/search/episodes.hpp"
#include "csg/search/policies.hpp"
#include "csg/text/target.hpp"
#if __has_include("csg/eval/statistical.hpp")
#include "csg/eval/statistical.hpp"
#define CSG_SEARCH_HAVE_STATISTICAL 1
#endif

using namespace csg;
using namespace csg::search;

namespace {

const std::vector<std::string> kAllPolicies = {"csg-os", "csg-os-nocs", "statistical", "frontier", "random"};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (const char ch : s + ",") {
    if (ch == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else if (ch != ' ') {
      cur.push_back(ch);
    }
  }
  return out;
}

struct Row {
  std::string room_type, policy;
  bool success = false;
  double shortest = 0.0, path = 0.0;
};

struct SceneOutput {
  std::vector<Row> rows;
  std::string svg;
  std::size_t episodes = 0;
};

std::string pct(double v) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << 100.0 * v;
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Runs object-search episodes (CSG-OS and baselines) and reports SR / SPL per room type.", "csg-search"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);

  std::vector<std::string> inputs;
  std::string format = "auto", policies_arg = "csg-os,csg-os-nocs,statistical,frontier,random";
  std::string model_path, nocs_path, stat_prior, out_path, summary_path, svg_path, svg_scene, svg_policy;
  // Default: the shipped files, found like every other tool finds them (tools/common/data_path.hpp).
  std::string vectors;
  std::vector<std::string> knowledge;
  int per_scene = 20, svg_episode = 0, max_steps = 100, max_steps_house = 500;
  std::uint64_t seed = 1;
  double radius = 0.75, miss = 0.0, visibility = 1.5, cell = 0.05;
  io::LoadOptions load;
  bool quiet = false;

  app.add_option("inputs", inputs, "scenes: files or folders (anything csg-build reads)")->required();
  app.add_option("--format", format, "input format: auto, csg-scene, ithor, procthor, rearrangement, scannet, spark-dsg")
      ->capture_default_str();
  app.add_option("--asset-db", load.asset_db, "ProcTHOR asset-database.json (default: found next to or above the house)");
  tools::SceneOptions scene_opts;
  tools::add_scene_options(app, scene_opts);
  app.add_option("--policies", policies_arg, "comma-separated: csg-os, csg-os-nocs, statistical, frontier, random")
      ->capture_default_str();
  app.add_option("--model", model_path, "CSG-TL weights for csg-os");
  app.add_option("--model-nocs", nocs_path, "no-commonsense CSG-TL weights for csg-os-nocs");
  app.add_option("--stat-prior", stat_prior, "statistical prior file (csg-cooccurrence JSON) for the statistical policy");
  app.add_option("--vectors", vectors, "word vectors the models were trained with (default: the shipped ones)");
  app.add_option("--knowledge", knowledge, "knowledge-base files, merged in order (default: the shipped categories + pairs)");
  std::string wordnet;
  app.add_option("--wordnet", wordnet, "WordNet 3.0 database folder, or none (default: $CSG_WORDNET_DIR, else /usr/share/wordnet if installed)");
  app.add_option("--episodes-per-scene", per_scene, "episodes drawn per scene")->capture_default_str();
  app.add_option("--seed", seed, "seed of episodes, detector misses and the random walk")->capture_default_str();
  app.add_option("--max-steps", max_steps, "step limit in a single room")->capture_default_str();
  app.add_option("--max-steps-house", max_steps_house, "step limit in a multi-room house")->capture_default_str();
  app.add_option("--radius", radius, "r of Eq. 5 / 6 in metres")->capture_default_str();
  app.add_option("--miss-prob", miss, "per-look probability that a visible object is missed")->capture_default_str();
  app.add_option("--visibility", visibility, "visibility distance in metres")->capture_default_str();
  app.add_option("--cell-size", cell, "occupancy grid cell size in metres")->capture_default_str();
  app.add_option("--out", out_path, "write one JSON line per episode to this file");
  app.add_option("--summary", summary_path, "also write the Markdown summary table to this file");
  app.add_option("--svg", svg_path, "draw one episode's trajectory to this SVG file");
  app.add_option("--svg-scene", svg_scene, "scene id of the drawn episode (default: the first scene)");
  app.add_option("--svg-episode", svg_episode, "index of the drawn episode within its scene")->capture_default_str();
  app.add_option("--svg-policy", svg_policy, "policy of the drawn episode (default: the first one)");
  app.add_flag("--quiet", quiet, "no progress on stderr");

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    if (!io::parse_input_format(format, load.format)) throw Error(ErrorCode::usage, "", "--format", "unknown format '" + format + "'");
    tools::apply_scene_options(scene_opts, load);
    const std::vector<std::string> policies = split_list(policies_arg);
    if (policies.empty()) throw Error(ErrorCode::usage, "", "--policies", "no policy given");
    for (const std::string& p : policies)
      if (std::find(kAllPolicies.begin(), kAllPolicies.end(), p) == kAllPolicies.end())
        throw Error(ErrorCode::usage, "", "--policies", "unknown policy '" + p + "' (csg-os, csg-os-nocs, statistical, frontier, random)");
    auto wants = [&](const char* p) { return std::find(policies.begin(), policies.end(), p) != policies.end(); };
    if (per_scene < 1 || per_scene > 100000) throw Error(ErrorCode::usage, "", "--episodes-per-scene", "must be in 1..100000");
    if (max_steps < 1 || max_steps_house < 1) throw Error(ErrorCode::usage, "", "--max-steps", "must be positive");
    if (!(radius > 0.0 && radius < 100.0)) throw Error(ErrorCode::usage, "", "--radius", "must be in (0, 100) m");
    if (!(miss >= 0.0 && miss <= 1.0)) throw Error(ErrorCode::usage, "", "--miss-prob", "must be in [0, 1]");
    if (!(visibility > 0.0 && visibility < 100.0)) throw Error(ErrorCode::usage, "", "--visibility", "must be in (0, 100) m");
    if (!(cell >= 0.01 && cell <= 0.25)) throw Error(ErrorCode::usage, "", "--cell-size", "must be in [0.01, 0.25] m");
    if (wants("csg-os") && model_path.empty()) throw Error(ErrorCode::usage, "", "--model", "the csg-os policy needs --model WEIGHTS");
    if (wants("csg-os-nocs") && nocs_path.empty())
      throw Error(ErrorCode::usage, "", "--model-nocs", "the csg-os-nocs policy needs --model-nocs WEIGHTS");
    if (wants("statistical") && stat_prior.empty())
      throw Error(ErrorCode::usage, "", "--stat-prior", "the statistical policy needs --stat-prior FILE");

    // Scorers are immutable and shared by all workers.
    std::shared_ptr<const text::KnowledgeBundle> kb;
    auto shipped = [](const char* rel) {
      std::string p = tools::default_data_path(rel);
      if (p.empty())
        throw Error(ErrorCode::io, rel, "", "shipped data file not found; pass its path explicitly or set CSG_SHARE_DIR");
      return p;
    };
    if (wants("csg-os") || wants("csg-os-nocs") || wants("statistical")) {
      if (vectors.empty()) vectors = shipped("vectors/glove-wink-100d-q8.csgv");
      if (knowledge.empty()) knowledge = {shipped("knowledge/categories.json"), shipped("knowledge/pairs.json")};
      kb = text::KnowledgeBundle::load(vectors, knowledge, load.limits, tools::wordnet_dir(wordnet));
    }
    std::unique_ptr<ItemScorer> csg_scorer, nocs_scorer, stat_scorer;
    if (wants("csg-os")) csg_scorer = CsgTlScorer::load(kb, model_path, "csg-tl", load.limits);
    if (wants("csg-os-nocs")) nocs_scorer = CsgTlScorer::load(kb, nocs_path, "csg-tl-nocs", load.limits);
    if (wants("statistical")) {
#ifdef CSG_SEARCH_HAVE_STATISTICAL
      stat_scorer = eval::StatisticalScorer::load(stat_prior);
#else
      throw Error(ErrorCode::unsupported, stat_prior, "--stat-prior",
                  "this build has no eval::StatisticalScorer (include/csg/eval/statistical.hpp); drop 'statistical' from --policies");
#endif
    }

    std::vector<std::string> files;
    for (const std::string& in : inputs)
      for (std::string& f : tools::expand_inputs_noted("csg-search", in)) files.push_back(std::move(f));
    if (files.empty()) throw Error(ErrorCode::usage, inputs.front(), "", "no scene files found");
    if (svg_policy.empty()) svg_policy = policies.front();
    if (!svg_path.empty() && std::find(policies.begin(), policies.end(), svg_policy) == policies.end())
      throw Error(ErrorCode::usage, "", "--svg-policy", "'" + svg_policy + "' is not one of --policies");

    std::vector<SceneOutput> outputs(files.size());
    std::atomic<std::size_t> done{0};
    std::mutex err_mutex;
    const auto results = tools::run_items(files.size(), common.threads, common.fail_fast, [&](std::size_t i) {
      thread_local std::unique_ptr<io::SceneLoader> loader;
      if (!loader) loader = std::make_unique<io::SceneLoader>(load);
      const std::vector<Scene> scenes = tools::load_scenes(*loader, files[i], common.fail_fast);
      std::ostringstream lines;
      SceneOutput& so = outputs[i];
      for (std::size_t si = 0; si < scenes.size(); ++si) {
        const Scene& truth = scenes[si];
        nav::GridOptions gopt;
        gopt.cell_size = cell;
        gopt.limits = load.limits;
        const nav::OccupancyGrid grid = nav::OccupancyGrid::from_scene(truth, gopt, files[i]);
        const Visibility vis(truth, grid);
        EpisodeOptions eo;
        eo.per_scene = per_scene;
        const std::vector<Episode> episodes = make_episodes(truth, vis, eo, seed);
        const bool house = room_type_of(truth) == "house";
        SensorOptions sensor;
        sensor.visibility = visibility;
        sensor.miss_probability = miss;
        SearchOptions so_opts;
        so_opts.max_steps = house ? max_steps_house : max_steps;
        so_opts.sensor = sensor;
        so_opts.sensor.miss_probability = 0.0;
        LocalizeOptions lo;
        lo.grid = gopt;
        lo.params.radius = radius;
        lo.params.hyper = house ? nav::Hyperparameters(nav::ProcthorMultiRoomPreset{}) : nav::Hyperparameters(nav::Ai2thorPreset{});
        const Scene known = known_map(truth);
        for (const Episode& e : episodes) {
          TargetQuery q;
          if (kb) {
            q = text::category_target(e.target, *kb->resolver);
          } else {
            q.category = e.target;
          }
          q.request = e.target;
          for (const std::string& pname : policies) {
            std::unique_ptr<Policy> policy;
            if (pname == "frontier") policy = std::make_unique<FrontierPolicy>();
            else if (pname == "random") policy = std::make_unique<RandomWalkPolicy>(so_opts.motion);
            else if (pname == "csg-os") policy = std::make_unique<RankingPolicy>(csg_scorer.get(), pname, lo);
            else if (pname == "csg-os-nocs") policy = std::make_unique<RankingPolicy>(nocs_scorer.get(), pname, lo);
            else policy = std::make_unique<RankingPolicy>(stat_scorer.get(), pname, lo);
            Simulator sim(truth, grid, e.start, sensor, so_opts.motion, e.seed);
            SearchLoop loop(known, grid, so_opts);
            const SearchResult r = loop.run(sim, sim, *policy, q, mix_seed(e.seed, 2));
            lines << episode_json(e, pname, r).dump() << '\n';
            so.rows.push_back(Row{e.room_type, pname, r.success, e.shortest_path, r.path_length});
            const bool draw_scene = svg_scene.empty() ? (i == 0 && si == 0) : truth.id == svg_scene;
            if (!svg_path.empty() && draw_scene && e.index == svg_episode && pname == svg_policy)
              so.svg = trajectory_svg(truth, grid, e, pname, r);
          }
        }
        so.episodes += episodes.size();
        if (!quiet) {
          const std::lock_guard<std::mutex> lock(err_mutex);
          std::cerr << "csg-search: [" << done.load() + 1 << "/" << files.size() << "] " << tools::printable(truth.id) << ": "
                    << episodes.size() << " episodes x " << policies.size() << " policies\n";
        }
      }
      ++done;
      return lines.str();
    });

    std::size_t failed = 0;
    int code = 0;
    std::string jsonl, svg;
    std::map<std::pair<std::string, std::string>, MetricsAccumulator> cells;
    std::vector<std::string> room_types;
    for (std::size_t i = 0; i < results.size(); ++i) {
      const tools::ItemResult& r = results[i];
      for (const tools::PartFailure& p : r.part_failures) {  // bad houses of a JSON Lines input
        ++failed;
        if (code == 0) code = p.code;
        std::cerr << "csg-search: error: " << tools::printable(p.message) << '\n';
      }
      if (!r.ok) {
        if (r.code == 0) continue;  // skipped after --fail-fast
        ++failed;
        code = r.code;
        std::cerr << "csg-search: error: " << tools::printable(r.message) << '\n';
        continue;
      }
      jsonl += r.output;
      if (svg.empty()) svg = outputs[i].svg;
      for (const Row& row : outputs[i].rows) {
        cells[{row.room_type, row.policy}].add(row.success, row.shortest, row.path);
        cells[{"all", row.policy}].add(row.success, row.shortest, row.path);
        if (std::find(room_types.begin(), room_types.end(), row.room_type) == room_types.end())
          room_types.push_back(row.room_type);
      }
    }
    // Paper order first, then anything else, then all.
    std::vector<std::string> order;
    for (const char* t : {"kitchen", "living_room", "bedroom", "bathroom", "house"})
      if (std::find(room_types.begin(), room_types.end(), t) != room_types.end()) order.push_back(t);
    for (const std::string& t : room_types)
      if (std::find(order.begin(), order.end(), t) == order.end()) order.push_back(t);
    if (!order.empty()) order.push_back("all");

    std::ostringstream md;
    md << "| room type | episodes |";
    for (const std::string& p : policies) md << ' ' << p << " SR % | " << p << " SPL % |";
    md << "\n|---|---:|";
    for (std::size_t k = 0; k < policies.size(); ++k) md << "---:|---:|";
    md << '\n';
    for (const std::string& t : order) {
      const Metrics first = cells[{t, policies.front()}].result();
      md << "| " << t << " | " << first.episodes << " |";
      for (const std::string& p : policies) {
        const Metrics m = cells[{t, p}].result();
        md << ' ' << pct(m.sr) << " | " << pct(m.spl) << " |";
      }
      md << '\n';
    }
    std::cout << md.str();
    // Files are replaced only by a run that produced episodes: a run in which every scene failed
    // (or that --fail-fast stopped) leaves the previous --out / --summary / --svg as they were.
    const bool write_outputs = tools::batch_output_wanted(results, common.fail_fast);
    if (!out_path.empty() && write_outputs) io::write_file_atomic(out_path, jsonl);
    if (!summary_path.empty() && write_outputs) io::write_file_atomic(summary_path, md.str());
    if (!svg_path.empty() && write_outputs) {
      if (svg.empty()) {
        std::cerr << "csg-search: error: --svg: no episode " << svg_episode << " of policy " << svg_policy
                  << (svg_scene.empty() ? std::string(" in the first scene") : " in scene " + svg_scene) << '\n';
        if (code == 0) code = static_cast<int>(ErrorCode::usage);
      } else {
        io::write_file_atomic(svg_path, svg);
      }
    }
    if (failed == 0) return code;
    return (files.size() == 1 || common.fail_fast) ? code : 1;
  });
}
