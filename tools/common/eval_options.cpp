#include "common/eval_options.hpp"

#include <functional>
#include <iostream>

#include "common/scenes.hpp"
#include "csg/error.hpp"
#include "csg/eval/statistical.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/text/bundle.hpp"
#include "csg/text/target.hpp"

namespace csg::tools {

void add_eval_options(CLI::App& app, EvalToolOptions& o) {
  app.require_subcommand(1);
  app.fallthrough();
  auto* links = app.add_subcommand("links", "link-prediction metrics per method, dataset and room type");
  links->add_option("--test", o.tests, "test scenes as [NAME=]PATH (file or folder; repeat for several datasets)")
      ->required();
  links
      ->add_option(
          "--test-rooms", o.test_rooms, "iTHOR rooms kept from --test: FIRST-LAST within each room type, or all")
      ->capture_default_str();
  links->add_option("--train", o.train, "training scenes for the co-occurrence counts (files or folders)");
  links->add_option("--train-rooms", o.train_rooms, "iTHOR rooms kept from --train: FIRST-LAST, or all")
      ->capture_default_str();
  links->add_option(
      "--cooccurrence", o.cooccurrence, "read the co-occurrence counts (csg-cooccurrence JSON) instead of --train");
  links->add_option("--save-cooccurrence", o.save_cooccurrence, "write the counts made from --train to this file");
  links->add_option("--unseen", o.unseen_text, "score of a pair unseen in training: marginal or zero")
      ->check(CLI::IsMember({"marginal", "zero"}))
      ->capture_default_str();
  links->add_option("--receptacles", o.receptacles, "ProcTHOR receptacles.json: adds the receptacle-prior method");
  links->add_option("--model", o.model, "CSG-TL weights: adds the csg-tl method");
  links->add_option("--model-nocs", o.model_nocs, "no-commonsense CSG-TL weights: adds the csg-tl-nocs method");
  add_data_options(*links, o.data);
  links->add_option(
      "--asset-db", o.load.asset_db, "ProcTHOR asset-database.json (default: found next to or above the house)");
  add_scene_rule_options(*links, o.rule, /*format=*/false);
  links->add_option("--threshold", o.links.threshold, "likelihood at which a link is predicted (the paper's 0.5)")
      ->capture_default_str();
  links->add_option("--json", o.json_out, "write the results (csg-eval-links JSON) to this file");
}

void check_eval_options(EvalToolOptions& o) {
  apply_scene_rule_options(o.rule);
  if (!(o.links.threshold > 0.0 && o.links.threshold <= 1.0))
    throw Error(ErrorCode::usage, "", "--threshold", "must be in (0, 1]");
  model::parse_unseen(o.unseen_text, o.unseen);
  o.train_range = io::IthorRoomRange::parse(o.train_rooms, "--train-rooms");
  o.test_range = io::IthorRoomRange::parse(o.test_rooms, "--test-rooms");
  if (!o.train.empty() && !o.cooccurrence.empty())
    throw Error(ErrorCode::usage, "", "--cooccurrence", "give either --train or --cooccurrence, not both");
  if (!o.save_cooccurrence.empty() && o.train.empty())
    throw Error(ErrorCode::usage, "", "--save-cooccurrence", "needs --train SCENES to count on");
  if (o.train.empty() && o.cooccurrence.empty() && o.receptacles.empty() && o.model.empty() && o.model_nocs.empty())
    throw Error(ErrorCode::usage, "", "--train",
        "no method: pass --train SCENES or --cooccurrence FILE (statistical), --receptacles FILE, --model or "
        "--model-nocs");
}

namespace {
std::function<bool(const Scene&)> rooms_kept(const io::IthorRoomRange& r) {
  return [r](const Scene& s) { return r.keeps(s.id); };
}
}  // namespace

void check_eval_files(const EvalToolOptions& o) {
  RunFiles files;
  for (const std::string& spec : o.tests) files.input(dataset_spec(spec, "--test").second);
  files.inputs(o.train)
      .input(o.cooccurrence)
      .input(o.receptacles)
      .input(o.model)
      .input(o.model_nocs)
      .input(o.load.asset_db);
  if (!o.model.empty() || !o.model_nocs.empty()) add_data_inputs(files, o.data);
  files.output("--json", o.json_out).output("--save-cooccurrence", o.save_cooccurrence).check();
}

std::vector<eval::LinkDataset> load_test_datasets(const EvalToolOptions& o) {
  std::vector<eval::LinkDataset> datasets;
  for (const std::string& spec : o.tests) {
    auto [name, path] = dataset_spec(spec, "--test");
    for (const eval::LinkDataset& other : datasets)
      if (other.name == name)
        throw Error(
            ErrorCode::usage, spec, "--test", "two test datasets are called '" + name + "'; name them NAME=PATH");
    datasets.push_back({name, load_all("csg-eval", {path}, o.load, "--test", rooms_kept(o.test_range)), {}});
    if (datasets.back().scenes.empty())
      throw Error(ErrorCode::usage, path, "--test", "no scene left after --test-rooms " + o.test_rooms);
    std::cerr << "csg-eval: test '" << name << "': " << datasets.back().scenes.size() << " scenes\n";
  }
  return datasets;
}

std::vector<std::unique_ptr<eval::TimedScorer>> load_link_scorers(EvalToolOptions& o,
    const std::vector<eval::LinkDataset>& datasets, std::shared_ptr<const text::KnowledgeBundle>& knowledge) {
  std::vector<std::unique_ptr<eval::TimedScorer>> scorers;
  auto add = [&](std::unique_ptr<ItemScorer> s) {
    scorers.push_back(std::make_unique<eval::TimedScorer>(std::move(s)));
  };
  const Limits& limits = o.load.limits;
  if (!o.train.empty()) {
    const std::vector<Scene> scenes = load_all("csg-eval", o.train, o.load, "--train", rooms_kept(o.train_range));
    eval::check_disjoint(scenes, datasets, "--train");
    model::CooccurrenceTable table;
    for (const Scene& s : scenes) table.add_scene(s, o.rule.rule, limits);
    std::cerr << "csg-eval: co-occurrence counted on " << scenes.size() << " training scenes\n";
    if (!o.save_cooccurrence.empty()) table.save(o.save_cooccurrence);
    add(std::make_unique<eval::StatisticalScorer>(std::move(table), o.unseen));
  } else if (!o.cooccurrence.empty()) {
    add(std::make_unique<eval::StatisticalScorer>(model::CooccurrenceTable::load(o.cooccurrence, limits), o.unseen));
  }
  if (!o.receptacles.empty())
    add(std::make_unique<eval::StatisticalScorer>(model::ReceptaclePrior::load(o.receptacles, limits)));
  knowledge = nullptr;
  if (!o.model.empty() || !o.model_nocs.empty()) knowledge = load_knowledge(o.data, limits);
  if (!o.model_nocs.empty()) add(CsgTlScorer::load(knowledge, o.model_nocs, "csg-tl-nocs", limits));
  if (!o.model.empty()) add(CsgTlScorer::load(knowledge, o.model, "csg-tl", limits));
  return scorers;
}

eval::LinkEvalOptions link_eval_options(
    const EvalToolOptions& o, unsigned threads, const std::shared_ptr<const text::KnowledgeBundle>& knowledge) {
  eval::LinkEvalOptions opts = o.links;
  opts.edges = o.rule.rule;
  opts.threads = threads;
  opts.limits = o.load.limits;
  if (knowledge)
    opts.query = [knowledge](const Scene&, const Object& ob) {
      return text::category_target(ob.category, *knowledge->resolver);
    };
  return opts;
}

}  // namespace csg::tools
