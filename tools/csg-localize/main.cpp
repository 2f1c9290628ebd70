// csg-localize: where to look for a target (paper Sec. IV): scores the scene's items with CSG-TL,
// ranks square regions by Eq. 5–7 and prints the next goal. One scene and one target print one
// JSON document; several print JSON Lines, one per (scene, target), in input order.
#include <fstream>
#include <iostream>
#include <sstream>

#include "common/batch.hpp"
#include "common/scenes.hpp"
#include "common/data_path.hpp"
#include "common/options.hpp"
#include "common/tool.hpp"
#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/json.hpp"
#include "csg/io/load.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/pipeline/localize.hpp"
#include "csg/text/target.hpp"
#include "csg/viz/localization.hpp"

#if CSG_WITH_LLM
#include "csg/llm/target.hpp"
#endif

using namespace csg;

namespace {

std::string shipped(const std::string& given, const char* rel) {
  if (!given.empty()) return given;
  std::string p = tools::default_data_path(rel);
  if (p.empty())
    throw Error(ErrorCode::io, rel, "", "shipped data file not found; pass its path explicitly or set CSG_SHARE_DIR");
  return p;
}

struct Job {
  std::string input;               // scene file or folder entry
  std::vector<std::string> targets;
  std::optional<Vec2> robot;
};

// A .jsonl list: one {"scene": path, "targets": [..], "robot": [x, y]} per line; relative scene
// paths are relative to the list's folder.
std::vector<Job> read_list(const std::string& path, const std::vector<std::string>& default_targets,
                           const std::optional<Vec2>& default_robot) {
  std::istringstream in(io::read_file(path));
  std::vector<Job> jobs;
  std::string line;
  const std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.find_last_of('/'));
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string field = "line " + std::to_string(n);
    const nlohmann::json j = io::parse_json(line, path);
    if (!j.is_object() || !j.contains("scene") || !j["scene"].is_string())
      throw Error(ErrorCode::parse, path, field + ".scene", "expected an object with a string \"scene\"");
    Job job;
    job.input = j["scene"].get<std::string>();
    if (!job.input.starts_with('/')) job.input = dir + "/" + job.input;
    if (j.contains("targets")) {
      if (!j["targets"].is_array()) throw Error(ErrorCode::parse, path, field + ".targets", "expected an array of strings");
      for (std::size_t k = 0; k < j["targets"].size(); ++k) {
        if (!j["targets"][k].is_string())
          throw Error(ErrorCode::parse, path, field + ".targets[" + std::to_string(k) + "]", "expected a string");
        job.targets.push_back(j["targets"][k].get<std::string>());
      }
    } else {
      job.targets = default_targets;
    }
    job.robot = default_robot;
    if (j.contains("robot")) {
      const auto& r = j["robot"];
      if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number())
        throw Error(ErrorCode::parse, path, field + ".robot", "expected [x, y] in metres");
      job.robot = Vec2(r[0].get<double>(), r[1].get<double>());
    }
    if (job.targets.empty()) throw Error(ErrorCode::usage, path, field + ".targets", "no target (and no --target)");
    jobs.push_back(std::move(job));
  }
  return jobs;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Localizes a target object in scenes with CSG-TL and ranks where to look (Eq. 5-7).", "csg-localize"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);

  std::vector<std::string> inputs, targets, knowledge;
  std::string model_path, vectors, preset = "auto", out, svg, robot_s, format = "auto", llm_config, wordnet;
  io::LoadOptions load;
  LocalizeOptions lopt;
  long long top = 5;
  bool quiet = false, llm = false;
  app.add_option("inputs", inputs, "scene files, folders of them, or a .jsonl list of {scene, targets, robot}")->required();
  app.add_option("-t,--target", targets, "a category (\"mug\") or a free-form request (\"the remote I left in the living room\")");
  app.add_option("--robot", robot_s, "robot position x,y in metres (default: the scene's robot, else the middle of free space)");
  app.add_option("--model", model_path, "csg-model weights (default: the shipped data/models/csg-tl.csgm)");
  app.add_option("--vectors", vectors, "word-vector file (default: the shipped one)");
  app.add_option("--knowledge", knowledge, "knowledge-base files (default: the shipped categories + pairs)");
  app.add_option("--wordnet", wordnet,
                 "WordNet 3.0 database folder for resolving names the knowledge base lacks, or none "
                 "(default: $CSG_WORDNET_DIR, else /usr/share/wordnet if installed)");
  app.add_option("--preset", preset, "Eq. 5-7 hyperparameters: auto, ai2thor, procthor, real_world")->capture_default_str();
  app.add_option("--radius", lopt.params.radius, "r of Eq. 5-6 (m)")->capture_default_str();
  app.add_option("--room-hint-factor", lopt.room_hint_factor,
                 "likelihood factor for items outside the rooms a request names (1 = hints refine the text only)")
      ->capture_default_str();
  app.add_option("--top", top, "items and regions printed (0 = all)")->capture_default_str();
  app.add_option("-o,--output", out, "write the JSON (Lines) here instead of stdout (atomically)");
  app.add_option("--svg", svg, "draw the first localization (rooms, items, heat map, top-3 points, robot)");
  app.add_option("--format", format, "input format: auto, csg-scene, ithor, procthor, rearrangement, scannet, spark-dsg")
      ->capture_default_str();
  app.add_option("--asset-db", load.asset_db, "ProcTHOR asset-database.json");
  tools::SceneOptions scene_opts;
  tools::add_scene_options(app, scene_opts);
  app.add_flag("--llm", llm, "resolve free-form targets with the LLM configured by CSG_LLM_* (docs/llm.md)");
  app.add_option("--llm-config", llm_config, "LLM config JSON (docs/llm.md); implies --llm");
  app.add_flag("-q,--quiet", quiet, "no text summary on stderr");

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    if (!io::parse_input_format(format, load.format)) throw Error(ErrorCode::usage, "", "--format", "unknown format '" + format + "'");
    std::optional<Vec2> robot;
    if (!robot_s.empty()) {
      double x = 0, y = 0;
      char comma = 0;
      std::istringstream rs(robot_s);
      if (!(rs >> x >> comma >> y) || comma != ',' || !std::isfinite(x) || !std::isfinite(y))
        throw Error(ErrorCode::usage, "", "--robot", "expected x,y in metres, got '" + robot_s + "'");
      robot = Vec2(x, y);
    }
    if (preset != "auto" && !nav::preset_by_name(preset))
      throw Error(ErrorCode::usage, "", "--preset", "unknown preset '" + preset + "'");
    if (top < 0) throw Error(ErrorCode::usage, "", "--top", "must be 0 (all) or a positive count, got " + std::to_string(top));
    // r sets the size of the ranked squares: below a grid cell or beyond a house it is a typo.
    if (!(lopt.params.radius >= 0.05 && lopt.params.radius <= 100.0))
      throw Error(ErrorCode::usage, "", "--radius", "must be in [0.05, 100] m, got " + std::to_string(lopt.params.radius));
    if (!(lopt.room_hint_factor >= 0.0 && lopt.room_hint_factor <= 1.0))
      throw Error(ErrorCode::usage, "", "--room-hint-factor",
                  "must be in [0, 1] (a factor on the likelihood of items outside the named rooms), got " +
                      std::to_string(lopt.room_hint_factor));
    lopt.top_items = static_cast<std::size_t>(top);
    lopt.top_regions = static_cast<std::size_t>(top);

    std::vector<Job> jobs;
    for (const auto& in : inputs) {
      if (in.ends_with(".jsonl") && !io::is_scene_lines(in, load.limits)) {
        for (auto& j : read_list(in, targets, robot)) jobs.push_back(std::move(j));
        continue;
      }
      if (targets.empty()) throw Error(ErrorCode::usage, "", "--target", "no target given");
      for (const auto& f : tools::expand_inputs_noted("csg-localize", in)) jobs.push_back({f, targets, robot});
    }

    if (knowledge.empty()) knowledge = {shipped("", "knowledge/categories.json"), shipped("", "knowledge/pairs.json")};
    tools::apply_scene_options(scene_opts, load, knowledge);
    auto kn = text::KnowledgeBundle::load(shipped(vectors, "vectors/glove-wink-100d-q8.csgv"), knowledge, load.limits,
                              tools::wordnet_dir(wordnet));
    const auto scorer = CsgTlScorer::load(kn, shipped(model_path, "models/csg-tl.csgm"), "csg-tl", load.limits);
    // A ChatClient (its libcurl handle) serves one thread at a time: each worker makes its own.
#if CSG_WITH_LLM
    std::optional<llm::LlmConfig> llm_cfg;
    if (llm || !llm_config.empty()) {
      llm::LlmConfig cfg = llm_config.empty() ? llm::LlmConfig{} : llm::load_llm_config(llm_config);
      llm::apply_llm_env(cfg);
      llm::validate(cfg);
      llm_cfg = cfg;
    }
#else
    if (llm || !llm_config.empty()) tools::require_llm(llm ? "--llm" : "--llm-config");
#endif

    std::string first_svg;
    const bool single = jobs.size() == 1 && jobs[0].targets.size() == 1;
    // Targets that named nothing, per job: reported after the run; the job's other targets and
    // every other job are still answered (docs/localize-format.md, "Error records").
    std::vector<std::vector<std::string>> unresolved(jobs.size());
    const auto results = tools::run_items(jobs.size(), common.threads, common.fail_fast, [&](std::size_t i) {
      thread_local std::unique_ptr<io::SceneLoader> loader;
      if (!loader) loader = std::make_unique<io::SceneLoader>(load);
#if CSG_WITH_LLM
      thread_local std::unique_ptr<llm::ChatClient> client;
      if (llm_cfg && !client) client = std::make_unique<llm::ChatClient>(*llm_cfg);
#endif
      std::ostringstream os, summary;
      tools::for_each_scene(*loader, jobs[i].input, common.fail_fast, [&](const Scene& scene, const io::SceneInfo&) {
        LocalizeOptions o = lopt;
        if (preset == "auto")
          o.params.hyper = scene.rooms.size() > 1 ? nav::Hyperparameters(nav::ProcthorMultiRoomPreset{})
                                                  : nav::Hyperparameters(nav::Ai2thorPreset{});
        else
          o.params.hyper = *nav::preset_by_name(preset);
        const PreparedScene ps = PreparedScene::make(scene, o, load.limits);
        if (ps.graph.num_nodes() == 0)
          throw Error(ErrorCode::invalid, jobs[i].input, "objects", "the scene has no stationary item to search near");
        for (const auto& t : jobs[i].targets) {
#if CSG_WITH_LLM
          const TargetQuery q = client ? llm::resolve_target(t, *client, *kn->resolver) : text::resolve_target(t, *kn->resolver);
#else
          const TargetQuery q = text::resolve_target(t, *kn->resolver);
#endif
          // Nothing of the request names a category (no name, alias, WordNet neighbour or near
          // word vector): any ranking would be noise, so say so instead of guessing.
          if (!q.known) {
            const Error e(ErrorCode::invalid, jobs[i].input, "target",
                          "'" + t + "' names no known category (no name, alias, WordNet noun or word vector near one)");
            if (single || common.fail_fast) throw e;
            nlohmann::ordered_json rec;
            rec["format"] = "csg-localization";
            rec["version"] = 1;
            rec["scene"] = scene.id;
            rec["error"] = {{"code", static_cast<int>(e.code())}, {"kind", to_string(e.code())}, {"field", e.field()},
                            {"message", e.problem()}, {"request", t}};
            os << rec.dump() << '\n';
            unresolved[i].push_back(e.what());
            continue;
          }
          const LocalizeResult r = localize(ps, *scorer, q, jobs[i].robot, o);
          os << to_json(r, ps, o).dump(single ? 2 : -1) << '\n';
          if (!svg.empty() && i == 0 && first_svg.empty()) first_svg = viz::localization_svg(r, ps);
          if (!quiet) {
            summary << tools::printable(scene.id) << ": \"" << tools::printable(t) << "\" -> " << tools::printable(q.category) << " (" << text::to_string(q.matched_by)
                    << (q.low_confidence ? ", low confidence" : "") << ")\n";
            for (std::size_t k = 0; k < std::min<std::size_t>(3, r.items.size()); ++k)
              summary << "  item " << k + 1 << ": " << tools::printable(r.items[k].id) << " ("
                      << tools::printable(r.items[k].category) << ") p = "
                      << r.items[k].likelihood << '\n';
            for (std::size_t k = 0; k < std::min<std::size_t>(3, r.localization.regions.size()); ++k) {
              const auto& g = r.localization.regions[k];
              summary << "  goal " << k + 1 << ": (" << g.point_world.x() << ", " << g.point_world.y() << ") W = "
                      << g.weight << " D = " << g.distance << " m  C = " << g.cost << '\n';
            }
          }
        }
      });
      if (!quiet) std::cerr << summary.str();
      return os.str();
    });
    // The output file is replaced only by a run that produced something: when every input failed
    // (or --fail-fast stopped the run) the previous output stays as it was.
    const bool write_outputs = tools::batch_output_wanted(results, common.fail_fast);
    if (!out.empty() && write_outputs) {
      std::string all;
      for (const auto& r : results)
        if (r.ok) all += r.output;
      io::write_file_atomic(out, all);
    }
    if (!svg.empty() && !first_svg.empty() && write_outputs) io::write_file_atomic(svg, first_svg);
    auto printed = results;
    if (!out.empty())
      for (auto& r : printed) r.output.clear();
    const int code = tools::report_items("csg-localize", printed, common.fail_fast);
    std::size_t failed_targets = 0;
    for (const auto& u : unresolved)
      for (const auto& msg : u) {
        std::cerr << "csg-localize: error: " << tools::printable(msg) << '\n';
        ++failed_targets;
      }
    if (failed_targets == 0) return code;
    std::cerr << "csg-localize: " << failed_targets << " target" << (failed_targets == 1 ? "" : "s")
              << " named no known category (error records in the output)\n";
    return code != 0 ? code : 1;
  });
}
