#include "common/localize_options.hpp"

#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>

#include "common/batch.hpp"
#include "common/data_path.hpp"
#include "common/options.hpp"
#include "csg/error.hpp"
#include "csg/io/json.hpp"
#include "csg/io/lines.hpp"
#include "csg/text/bundle.hpp"
#if CSG_WITH_LLM
#include "csg/llm/client.hpp"
#include "csg/llm/target.hpp"
#endif

namespace csg::tools {

void add_localize_options(CLI::App& app, LocalizeToolOptions& o) {
  app.add_option("inputs", o.inputs, "scene files, folders of them, or a .jsonl list of {scene, targets, robot}")
      ->required();
  app.add_option("-t,--target", o.targets,
      "a category (\"mug\") or a free-form request (\"the remote I left in the living room\")");
  app.add_option("--robot", o.robot_text,
      "robot position x,y in metres (default: the scene's robot, else the middle of free space)");
  app.add_option("--model", o.model, "csg-model weights (default: the shipped data/models/csg-tl.csgm)");
  add_data_options(app, o.files);
  app.add_option("--preset", o.preset, "Eq. 5-7 hyperparameters: auto, ai2thor, procthor, real_world")
      ->capture_default_str();
  app.add_option("--radius", o.localize.params.radius, "r of Eq. 5-6 (m)")->capture_default_str();
  app.add_option("--room-hint-factor", o.localize.room_hint_factor,
         "likelihood factor for items outside the rooms a request names (1 = hints refine the text only)")
      ->capture_default_str();
  app.add_option("--top", o.top, "items and regions printed (0 = all)")->capture_default_str();
  app.add_option("-o,--output", o.out, "write the JSON (Lines) here instead of stdout (atomically)");
  app.add_option("--svg", o.svg, "draw the first localization (rooms, items, heat map, top-3 points, robot)");
  add_format_option(app, o.format);
  add_importer_options(app, o.load);
  add_scene_options(app, o.scene);
  auto* known = app.add_option("--known", o.known,
                       "ids of movable objects of the scene to mark known (already seen): they join the graph as "
                       "known movable nodes, never as answers (ID[,ID...])")
                    ->delimiter(',');
  app.add_flag("--known-all", o.known_all, "mark every movable object of the scene known")->excludes(known);
  app.add_flag("--llm", o.llm,
      "resolve free-form targets with the LLM configured by CSG_LLM_* (docs/llm.md); any --llm-* option implies it");
  add_llm_options(app, o.llm_opts);
  app.add_flag("-q,--quiet", o.quiet, "no text summary on stderr");
}

void check_localize_options(LocalizeToolOptions& o) {
  apply_format_option(o.format, o.load);
  if (!o.robot_text.empty()) {
    // Exactly two numbers: "1,2junk" was taken for (1, 2).
    const auto comma = o.robot_text.find(',');
    auto number = [&](const std::string& t) {
      std::string_view v(t);
      while (!v.empty() && v.front() == ' ') v.remove_prefix(1);
      while (!v.empty() && v.back() == ' ') v.remove_suffix(1);
      double d = 0;
      const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
      if (v.empty() || ec != std::errc() || p != v.data() + v.size() || !std::isfinite(d))
        throw Error(ErrorCode::usage, "", "--robot", "expected x,y in metres, got '" + printable(o.robot_text) + "'");
      return d;
    };
    if (comma == std::string::npos)
      throw Error(ErrorCode::usage, "", "--robot", "expected x,y in metres, got '" + printable(o.robot_text) + "'");
    o.robot = Vec2(number(o.robot_text.substr(0, comma)), number(o.robot_text.substr(comma + 1)));
  }
  // A target is text the model reads and the output repeats: it must be UTF-8 (exit 4, as for
  // every input that is not; docs/tools.md, "Exit codes").
  for (std::size_t k = 0; k < o.targets.size(); ++k) {
    std::size_t bad = 0;
    if (!io::is_valid_utf8(o.targets[k], &bad))
      throw Error(ErrorCode::parse, "", "--target",
          "'" + printable(io::to_valid_utf8(o.targets[k])) + "' is not valid UTF-8 at byte " + std::to_string(bad));
  }
  if (!is_preset_name(o.preset)) throw Error(ErrorCode::usage, "", "--preset", "unknown preset '" + o.preset + "'");
  if (o.top < 0)
    throw Error(ErrorCode::usage, "", "--top", "must be 0 (all) or a positive count, got " + std::to_string(o.top));
  csg::check_localize_options(o.localize, "--radius", "--room-hint-factor");
  o.localize.top_items = static_cast<std::size_t>(o.top);
  o.localize.top_regions = static_cast<std::size_t>(o.top);
}

std::vector<io::LocalizeJob> localize_jobs(const LocalizeToolOptions& o, const std::string& tool) {
  std::vector<io::LocalizeJob> jobs;
  for (const auto& in : o.inputs) {
    if (in.ends_with(".jsonl") && io::is_localize_job_list(in, o.load.limits)) {
      for (auto& j : io::read_localize_jobs(in, o.targets, o.robot)) jobs.push_back(std::move(j));
      continue;
    }
    if (o.targets.empty()) throw Error(ErrorCode::usage, "", "--target", "no target given");
    for (const auto& f : expand_inputs_noted(tool, in)) jobs.push_back({f, o.targets, o.robot});
  }
  return jobs;
}

void check_localize_files(const LocalizeToolOptions& o, const std::vector<io::LocalizeJob>& jobs) {
  RunFiles files;
  files.inputs(o.inputs);  // job lists and scene inputs
  for (const io::LocalizeJob& j : jobs) files.input(j.scene);
  files.input(o.model.empty() ? default_data_path(kShippedModel) : o.model)
      .input(o.load.asset_db)
      .input(o.load.scannet_labels)
      .input(o.scene.labels)
      .input(o.llm_opts.config_file);
  add_data_inputs(files, o.files);
  files.output("-o", o.out).output("--svg", o.svg).check();
}

Localizer load_localizer(LocalizeToolOptions& o) {
  DataOptions data = o.files;
  resolve_data_paths(data);
  LocalizerFiles files;
  files.model = shipped(o.model, kShippedModel, "--model");
  files.vectors = data.vectors;
  files.knowledge = data.knowledge;
  files.wordnet = wordnet_dir(data.wordnet);
  Localizer loc = Localizer::load(files, o.load.limits);  // the library's one loader
  apply_scene_options(o.scene, o.load, loc.knowledge());  // the roles of the knowledge just loaded: parsed once
  loc.options() = o.localize;
  return loc;
}

void check_llm_options(const LocalizeToolOptions& o) {
  if (!o.llm && !o.llm_opts.given()) return;
#if CSG_WITH_LLM
  (void)llm_config(o.llm_opts);
#else
  require_llm(o.llm ? "--llm" : "--llm-config");
#endif
}

TargetQuery resolve_request(const LocalizeToolOptions& o, const Localizer& loc, const std::string& request) {
#if CSG_WITH_LLM
  if (o.llm || o.llm_opts.given()) {
    // A ChatClient (its libcurl handle) serves one thread at a time: each worker makes its own.
    thread_local std::unique_ptr<llm::ChatClient> client;
    if (!client) client = std::make_unique<llm::ChatClient>(llm_config(o.llm_opts));
    return llm::resolve_target(request, *client, *loc.knowledge()->resolver);
  }
#endif
  return loc.resolve(request);
}

LocalizeOptions localize_options_for(const LocalizeToolOptions& o, const Scene& scene) {
  LocalizeOptions lo = o.localize;
  lo.params.hyper = preset_for(o.preset, scene, "--preset");
  return lo;
}

nlohmann::ordered_json unresolved_record(const std::string& scene_id, const std::string& request, const Error& e) {
  nlohmann::ordered_json rec;
  rec["format"] = "csg-localization";
  rec["version"] = 1;
  rec["scene"] = scene_id;
  rec["error"] = {{"code", static_cast<int>(e.code())}, {"kind", to_string(e.code())}, {"field", e.field()},
      {"message", e.problem()}, {"request", request}};
  return rec;
}

std::string localize_summary(const std::string& scene_id, const std::string& request, const LocalizeResult& r) {
  std::ostringstream s;
  const TargetQuery& q = r.target;
  s << printable(scene_id) << ": \"" << printable(request) << "\" -> " << printable(q.category) << " ("
    << text::to_string(q.matched_by) << (q.low_confidence ? ", low confidence" : "") << ")\n";
  for (std::size_t k = 0; k < std::min<std::size_t>(3, r.items.size()); ++k)
    s << "  item " << k + 1 << ": " << printable(r.items[k].id) << " (" << printable(r.items[k].category)
      << ") p = " << r.items[k].likelihood << '\n';
  for (std::size_t k = 0; k < std::min<std::size_t>(3, r.localization.regions.size()); ++k) {
    const auto& g = r.localization.regions[k];
    s << "  goal " << k + 1 << ": (" << g.point_world.x() << ", " << g.point_world.y() << ") W = " << g.weight
      << " D = " << g.distance << " m  C = " << g.cost << '\n';
  }
  return s.str();
}

int report_unresolved(const std::string& tool, const std::vector<std::vector<std::string>>& unresolved, int code) {
  std::size_t failed = 0;
  for (const auto& u : unresolved)
    for (const auto& msg : u) {
      std::cerr << tool << ": error: " << printable(msg) << '\n';
      ++failed;
    }
  if (failed == 0) return code;
  std::cerr << tool << ": " << failed << " target" << (failed == 1 ? "" : "s")
            << " said nothing the knowledge base, WordNet or the word vectors know (error records in the output)\n";
  return code != 0 ? code : 1;
}

}  // namespace csg::tools
