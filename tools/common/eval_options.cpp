#include "common/eval_options.hpp"

#include <functional>
#include <iostream>
#include <memory>
#include <set>

#include "common/scenes.hpp"
#include "csg/error.hpp"
#include "csg/eval/placements.hpp"
#include "csg/eval/statistical.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/text/bundle.hpp"
#include "csg/text/target.hpp"
#include "csg/text/tokenize.hpp"

namespace csg::tools {

namespace {

/// The method group every subcommand shares.
void add_method_options(CLI::App& sub, EvalToolOptions& o) {
  sub.add_option("--methods", o.methods,
         "methods to evaluate, comma-separated: statistical, receptacles, csg-tl-nocs, csg-tl; a method's own "
         "option gives its file, else the shipped one (receptacles needs --receptacles)")
      ->delimiter(',')
      ->check(CLI::IsMember(kEvalMethods));
  sub.add_option("--train", o.train, "training scenes for the co-occurrence counts (files or folders)");
  sub.add_option("--train-rooms", o.train_rooms, "iTHOR rooms kept from --train: FIRST-LAST, or all")
      ->capture_default_str();
  sub.add_option(
      "--cooccurrence", o.cooccurrence, "read the co-occurrence counts (csg-cooccurrence JSON) instead of --train");
  sub.add_option("--save-cooccurrence", o.save_cooccurrence, "write the counts made from --train to this file");
  sub.add_option("--unseen", o.unseen_text, "score of a pair unseen in training: marginal or zero")
      ->check(CLI::IsMember({"marginal", "zero"}))
      ->capture_default_str();
  sub.add_option("--receptacles", o.receptacles, "ProcTHOR receptacles.json: adds the receptacle-prior method");
  sub.add_option("--model", o.model, "CSG-TL weights: adds the csg-tl method");
  sub.add_option("--model-nocs", o.model_nocs, "no-commonsense CSG-TL weights: adds the csg-tl-nocs method");
  add_data_options(sub, o.data);
  add_importer_options(sub, o.load);
  add_scene_rule_options(sub, o.rule, /*format=*/false);
}

}  // namespace

void add_eval_options(CLI::App& app, EvalToolOptions& o) {
  app.require_subcommand(1);
  app.fallthrough();
  auto* links = app.add_subcommand("links", "link-prediction metrics per method, dataset and room type");
  o.links_cmd = links;
  links->add_option("--test", o.tests, "test scenes as [NAME=]PATH (file or folder; repeat for several datasets)")
      ->required();
  links
      ->add_option(
          "--test-rooms", o.test_rooms, "iTHOR rooms kept from --test: FIRST-LAST within each room type, or all")
      ->capture_default_str();
  add_method_options(*links, o);
  links->add_option("--threshold", o.links.threshold, "likelihood at which a link is predicted (the paper's 0.5)")
      ->capture_default_str();
  links->add_option("--json", o.json_out, "write the results (csg-eval-links JSON) to this file");
  links->add_option("--targets", o.targets, "evaluate only targets of the categories listed in this file");
  links->add_option("--exclude-targets", o.exclude_targets, "evaluate only targets of categories not in this file");
  links
      ->add_option("--known-fraction", o.links.known_fractions,
          "evaluation with context: this fraction of each target's other movable objects is known (comma-separated "
          "list, each in [0, 1]; a row per fraction)")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1.0));
  links->add_option("--known-seed", o.links.known_seed, "seed of the known objects' draw")->capture_default_str();

  auto* placements = app.add_subcommand("placements",
      "ranking of the stationary items against each movable object's acceptable items (Housekeep's end_matrix): "
      "top-1, top-3, AP and the random ranking's");
  o.placements_cmd = placements;
  placements
      ->add_option("scenes", o.scenes,
          "scenes with acceptable items as [NAME=]PATH (file or folder; inputs of one NAME form one dataset)")
      ->required();
  placements->add_option("--categories", o.categories,
      "evaluate only objects of the categories listed in this file (one name per line; '#' comments)");
  add_method_options(*placements, o);
  placements->add_option("--json", o.json_out, "write the results (csg-eval-placements JSON) to this file");

  auto* orr = app.add_subcommand("orr",
      "Housekeep's object-room-receptacle protocol: mAP of each room type's receptacles ranked per object, "
      "against the human votes");
  o.orr_cmd = orr;
  orr->add_option("--votes", o.votes, "the votes file (human/orm_votes_trainval.json of the public data)")->required();
  orr->add_option("--split", o.split, "objects of this split of the votes file, or all")->capture_default_str();
  orr->add_option("--votes-threshold", o.votes_threshold,
         "a receptacle is correct when at least this many annotators voted it correct")
      ->capture_default_str();
  add_method_options(*orr, o);
  orr->add_option("--json", o.json_out, "write the results (csg-eval-orr JSON) to this file");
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
  const bool links = o.links_cmd && o.links_cmd->parsed();
  const bool any = !o.train.empty() || !o.cooccurrence.empty() || !o.receptacles.empty() || !o.model.empty() ||
                   !o.model_nocs.empty() || !o.methods.empty();
  if (!any && !links) o.methods = {"statistical", "csg-tl-nocs", "csg-tl"};  // the shipped files
  for (const std::string& m : o.methods) {
    if (m == "statistical" && o.train.empty() && o.cooccurrence.empty())
      o.cooccurrence = shipped("", kShippedPrior, "--cooccurrence");
    if (m == "receptacles" && o.receptacles.empty())
      throw Error(ErrorCode::usage, "", "--methods",
          "receptacles needs --receptacles FILE (ProcTHOR's receptacles.json; not shipped)");
    if (m == "csg-tl-nocs" && o.model_nocs.empty()) o.model_nocs = shipped("", kShippedNocsModel, "--model-nocs");
    if (m == "csg-tl" && o.model.empty()) o.model = shipped("", kShippedModel, "--model");
  }
  if (o.train.empty() && o.cooccurrence.empty() && o.receptacles.empty() && o.model.empty() && o.model_nocs.empty())
    throw Error(ErrorCode::usage, "", "--train",
        "no method: pass --methods, --train SCENES or --cooccurrence FILE (statistical), --receptacles FILE, "
        "--model or --model-nocs");
  if (o.orr_cmd && o.orr_cmd->parsed() && o.votes_threshold < 1)
    throw Error(ErrorCode::usage, "", "--votes-threshold", "must be at least 1");
}

namespace {
std::function<bool(const Scene&)> rooms_kept(const io::IthorRoomRange& r) {
  return [r](const Scene& s) { return r.keeps(s.id); };
}
}  // namespace

void check_eval_files(const EvalToolOptions& o) {
  RunFiles files;
  for (const std::string& spec : o.tests) files.input(dataset_spec(spec, "--test").second);
  for (const std::string& spec : o.scenes) files.input(dataset_spec(spec, "SCENES").second);
  files.input(o.votes).input(o.categories).input(o.targets).input(o.exclude_targets);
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
    if (!o.train.empty()) {
      // Loaded whole: --train is checked to share no scene with the test sets (check_disjoint).
      datasets.push_back({name, load_all("csg-eval", {path}, o.load, "--test", rooms_kept(o.test_range)), {}, {}});
      if (datasets.back().scenes.empty())
        throw Error(ErrorCode::usage, path, "--test", "no scene left after --test-rooms " + o.test_rooms);
      std::cerr << "csg-eval: test '" << name << "': " << datasets.back().scenes.size() << " scenes\n";
      continue;
    }
    // Streamed: the scenes are read while they are scored, a batch at a time, so a ProcTHOR-10K
    // file takes the memory of one batch. The files are listed (and checked) now.
    std::vector<std::string> files = expand_inputs_noted("csg-eval", path);
    if (files.empty()) throw Error(ErrorCode::usage, path, "--test", "no scene files found");
    const std::function<bool(const Scene&)> keep = rooms_kept(o.test_range);
    auto count = std::make_shared<std::size_t>(0);
    eval::LinkDataset ds{name, {}, {}, {}};
    // Clang 14 cannot capture a structured binding: named copies.
    ds.source = [files, keep, count, load = o.load, set_path = std::string(path), set_name = std::string(name),
                    rooms = o.test_rooms](const std::function<void(Scene &&)>& deliver) {
      io::SceneLoader loader(load);
      for (const std::string& f : files)
        loader.for_each(f, [&](Scene&& s, const io::SceneInfo&) {
          if (keep && !keep(s)) return;
          ++*count;
          deliver(std::move(s));
        });
      if (*count == 0) throw Error(ErrorCode::usage, set_path, "--test", "no scene left after --test-rooms " + rooms);
      std::cerr << "csg-eval: test '" << set_name << "': " << *count << " scenes\n";
    };
    datasets.push_back(std::move(ds));
  }
  return datasets;
}

std::vector<eval::LinkDataset> load_placement_datasets(const EvalToolOptions& o) {
  std::vector<eval::LinkDataset> datasets;
  for (const std::string& spec : o.scenes) {
    auto [name, path] = dataset_spec(spec, "SCENES");
    if (spec.find('=') == std::string::npos && name.ends_with(".json")) name.resize(name.size() - 5);
    eval::LinkDataset* ds = nullptr;
    for (eval::LinkDataset& d : datasets)
      if (d.name == name) ds = &d;
    if (!ds) ds = &datasets.emplace_back(eval::LinkDataset{name, {}, {}, {}});
    std::vector<Scene> scenes = load_all("csg-eval", {path}, o.load, "SCENES");
    if (scenes.empty()) throw Error(ErrorCode::usage, path, "SCENES", "no scene found");
    for (Scene& s : scenes) ds->scenes.push_back(std::move(s));
  }
  for (const eval::LinkDataset& d : datasets)
    std::cerr << "csg-eval: placements '" << d.name << "': " << d.scenes.size() << " scenes\n";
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
  // A category is named by its knowledge-base key where the knowledge base has it, so that a list
  // of keys (csg-train --exclude-targets) meets the scenes' spellings ("Cellphone": cell phone).
  auto key = [knowledge](std::string_view name) {
    if (knowledge)
      if (auto k = knowledge->kb.resolve(name)) return *k;
    return text::normalize_name(name);
  };
  for (const auto& [file, listed_means_keep] : {std::pair{o.targets, true}, std::pair{o.exclude_targets, false}}) {
    if (file.empty()) continue;
    const bool keep = listed_means_keep;  // Clang 14 cannot capture a structured binding
    auto listed = std::make_shared<std::set<std::string>>();
    for (const std::string& n : eval::load_category_list(file, o.load.limits)) listed->insert(key(n));
    auto before = opts.keep_target;
    opts.keep_target = [listed, keep, key, before](const Object& ob) {
      return (!before || before(ob)) && (listed->count(key(ob.category)) > 0) == keep;
    };
  }
  return opts;
}

eval::PlacementEvalOptions placement_eval_options(
    const EvalToolOptions& o, unsigned threads, const std::shared_ptr<const text::KnowledgeBundle>& knowledge) {
  const eval::LinkEvalOptions l = link_eval_options(o, threads, knowledge);
  eval::PlacementEvalOptions p;
  p.edges = l.edges;
  p.threads = l.threads;
  p.limits = l.limits;
  p.query = l.query;
  if (!o.categories.empty()) p.categories = eval::load_category_list(o.categories, o.load.limits);
  return p;
}

eval::OrrOptions orr_eval_options(
    const EvalToolOptions& o, unsigned threads, const std::shared_ptr<const text::KnowledgeBundle>& knowledge) {
  const eval::LinkEvalOptions l = link_eval_options(o, threads, knowledge);
  eval::OrrOptions r;
  r.edges = l.edges;
  r.threads = l.threads;
  r.limits = l.limits;
  r.query = l.query;
  r.split = o.split;
  r.votes_threshold = o.votes_threshold;
  return r;
}

}  // namespace csg::tools
