#include "common/search_options.hpp"

#include <algorithm>
#include <charconv>
#include <iostream>

#include "csg/error.hpp"
#include "csg/eval/statistical.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/pipeline/csgtl.hpp"

namespace csg::tools {

using search::PolicyKind;

void add_search_options(CLI::App& app, SearchToolOptions& o) {
  search::RunOptions& r = o.run;
  app.add_option("inputs", o.inputs, "scenes: files or folders (anything csg-build reads)");
  app.add_option("--summarize", o.summarize,
      "print the table of episode files written by --out (e.g. the --shard runs of one search) and exit");
  add_format_option(app, o.format);
  add_importer_options(app, o.load);
  add_scene_options(app, o.scene);
  app.add_option("--policies", o.policies, "comma-separated: csg-os, csg-os-nocs, statistical, frontier, random")
      ->capture_default_str();
  app.add_option("--model", o.model, "CSG-TL weights for csg-os (default: the shipped data/models/csg-tl.csgm)");
  app.add_option("--model-nocs", o.model_nocs,
      "no-commonsense CSG-TL weights for csg-os-nocs (default: the shipped data/models/csg-tl-nocs.csgm)");
  app.add_option("--stat-prior", o.stat_prior,
      "statistical prior file (csg-cooccurrence JSON) for the statistical policy (default: the shipped "
      "data/models/cooccurrence.json)");
  add_data_options(app, o.files);
  app.add_option("--episodes-per-scene", r.per_scene, "episodes drawn per scene")->capture_default_str();
  app.add_option_function<std::string>(
      "--seed",
      [&r](const std::string& s) {
        // Digits only, within 0..2^64-1: CLI11 took -1 and out-of-range values for 2^64-1.
        std::uint64_t v = 0;
        const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || s.front() == '-' || s.front() == '+' || ec != std::errc() || p != s.data() + s.size())
          throw CLI::ValidationError("--seed", "expected an integer in 0..18446744073709551615, got '" + s + "'");
        r.seed = v;
      },
      "seed of episodes, detector misses and the random walk (default 1)");
  app.add_option("--max-steps", r.max_steps, "step limit in a single room")->capture_default_str();
  app.add_option("--max-steps-house", r.max_steps_house, "step limit in a multi-room house")->capture_default_str();
  app.add_option("--radius", r.radius, "r of Eq. 5 / 6 in metres")->capture_default_str();
  app.add_option("--miss-prob", r.miss_probability, "per-look probability that a visible object is missed")
      ->capture_default_str();
  app.add_option("--visibility", r.visibility, "visibility distance in metres")->capture_default_str();
  app.add_option("--cell-size", r.cell_size, "occupancy grid cell size in metres")->capture_default_str();
  app.add_option("--out", o.out, "write one JSON line per episode to this file");
  app.add_option("--summary", o.summary, "also write the Markdown summary table to this file");
  app.add_option("--summary-json", o.summary_json, "also write the summary as JSON (csg-search-summary) to this file");
  app.add_option("--svg", o.svg, "draw one episode's trajectory to this SVG file");
  app.add_option("--svg-scene", o.svg_scene, "scene id of the drawn episode (default: the first scene)");
  app.add_option("--svg-episode", o.svg_episode, "index of the drawn episode within its scene")->capture_default_str();
  app.add_option("--svg-policy", o.svg_policy, "policy of the drawn episode (default: the first one)");
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
}

void check_search_options(SearchToolOptions& o) {
  apply_format_option(o.format, o.load);
  apply_scene_options(o.scene, o.load);
  o.kinds = search::parse_policy_list(o.policies);
  const search::RunOptions& r = o.run;
  if (r.per_scene < 1 || r.per_scene > 100000)
    throw Error(ErrorCode::usage, "", "--episodes-per-scene", "must be in 1..100000");
  if (r.max_steps < 1 || r.max_steps_house < 1) throw Error(ErrorCode::usage, "", "--max-steps", "must be positive");
  if (!(r.radius > 0.0 && r.radius < 100.0)) throw Error(ErrorCode::usage, "", "--radius", "must be in (0, 100) m");
  if (!(r.miss_probability >= 0.0 && r.miss_probability <= 1.0))
    throw Error(ErrorCode::usage, "", "--miss-prob", "must be in [0, 1]");
  if (!(r.visibility > 0.0 && r.visibility < 100.0))
    throw Error(ErrorCode::usage, "", "--visibility", "must be in (0, 100) m");
  if (!(r.cell_size >= 0.01 && r.cell_size <= 0.25))
    throw Error(ErrorCode::usage, "", "--cell-size", "must be in [0.01, 0.25] m");
  // As csg-localize: the shipped model (and no-commonsense model, and prior) unless one is given,
  // so that csg-search works with no option beyond the scenes.
  auto wants = [&](PolicyKind k) { return std::find(o.kinds.begin(), o.kinds.end(), k) != o.kinds.end(); };
  if (wants(PolicyKind::csg_os)) o.model = shipped(o.model, kShippedModel, "--model");
  if (wants(PolicyKind::csg_os_nocs)) o.model_nocs = shipped(o.model_nocs, kShippedNocsModel, "--model-nocs");
  if (wants(PolicyKind::statistical)) o.stat_prior = shipped(o.stat_prior, kShippedPrior, "--stat-prior");
  o.run.limits = o.load.limits;
}

search::PolicyScorers load_scorers(
    const SearchToolOptions& o, std::shared_ptr<const text::KnowledgeBundle>& knowledge) {
  auto wants = [&](PolicyKind k) { return std::find(o.kinds.begin(), o.kinds.end(), k) != o.kinds.end(); };
  search::PolicyScorers s;
  if (std::any_of(o.kinds.begin(), o.kinds.end(), search::uses_scorer)) {
    DataOptions files = o.files;
    knowledge = load_knowledge(files, o.load.limits);
  }
  // Scorers are immutable and shared by all workers.
  if (wants(PolicyKind::csg_os)) s.csg_os = CsgTlScorer::load(knowledge, o.model, "csg-tl", o.load.limits);
  if (wants(PolicyKind::csg_os_nocs))
    s.csg_os_nocs = CsgTlScorer::load(knowledge, o.model_nocs, "csg-tl-nocs", o.load.limits);
  if (wants(PolicyKind::statistical)) {
    s.statistical = eval::StatisticalScorer::load(o.stat_prior);
  }
  return s;
}

namespace {
void add_search_outputs(RunFiles& files, const SearchToolOptions& o) {
  files.output("--out", o.out)
      .output("--summary", o.summary)
      .output("--summary-json", o.summary_json)
      .output("--svg", o.svg)
      .check();
}
}  // namespace

void check_search_files(const SearchToolOptions& o, const std::vector<std::string>& files) {
  RunFiles run;
  run.inputs(o.inputs)
      .inputs(files)
      .input(o.model)
      .input(o.model_nocs)
      .input(o.stat_prior)
      .input(o.load.asset_db)
      .input(o.load.scannet_labels)
      .input(o.scene.labels);
  add_data_inputs(run, o.files);
  add_search_outputs(run, o);
}

int summarize_search(const SearchToolOptions& o) {
  // The same file twice would count its episodes twice; no output may be one of the files.
  RunFiles::check_distinct(o.summarize, "--summarize");
  RunFiles run;
  run.inputs(o.summarize);
  add_search_outputs(run, o);
  std::vector<search::PolicyKind> kinds;
  const std::vector<search::EpisodeRow> rows = search::read_episode_rows(o.summarize, kinds, o.load.limits);
  search::SearchSummary summary(kinds);
  for (const search::EpisodeRow& row : rows) summary.add(row);
  const std::string md = summary.markdown();
  std::cout << md;
  if (!o.summary.empty()) io::write_file_atomic(o.summary, md);
  if (!o.summary_json.empty()) io::write_file_atomic(o.summary_json, summary.to_json().dump(2) + "\n");
  return 0;
}

int finish_search(const SearchToolOptions& o, const std::vector<ItemResult>& results,
    const std::vector<SearchInputOutput>& outputs, bool fail_fast) {
  // Failed inputs and failed lines of a JSON Lines input, counted as csg-build counts them
  // ("1 of 3 inputs failed", exit 1).
  int code = report_failures("csg-search", results, fail_fast);
  std::string jsonl, svg;
  search::SearchSummary summary(o.kinds);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const ItemResult& r = results[i];
    if (!r.ok) continue;
    jsonl += r.output;
    if (svg.empty()) svg = outputs[i].svg;
    for (const search::EpisodeRow& row : outputs[i].rows) summary.add(row);
  }
  const std::string md = summary.markdown();
  std::cout << md;
  // Files are replaced only by a run that produced episodes: a run in which every scene failed
  // (or that --fail-fast stopped) leaves the previous --out / --summary / --svg as they were.
  const bool write_outputs = batch_output_wanted(results, fail_fast);
  if (!o.out.empty() && write_outputs) io::write_file_atomic(o.out, jsonl);
  if (!o.summary.empty() && write_outputs) io::write_file_atomic(o.summary, md);
  if (!o.summary_json.empty() && write_outputs) io::write_file_atomic(o.summary_json, summary.to_json().dump(2) + "\n");
  if (!o.svg.empty() && write_outputs) {
    if (svg.empty()) {
      std::cerr << "csg-search: error: --svg: no episode " << o.svg_episode << " of policy "
                << search::to_string(o.svg_kind)
                << (o.svg_scene.empty() ? std::string(" in the first scene") : " in scene " + o.svg_scene) << '\n';
      if (code == 0) code = static_cast<int>(ErrorCode::usage);
    } else {
      io::write_file_atomic(o.svg, svg);
    }
  }
  return code;
}

}  // namespace csg::tools
