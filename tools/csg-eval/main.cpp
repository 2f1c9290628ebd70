// csg-eval links: the link-prediction evaluation of paper Table I (docs/method.md §7, docs/eval.md).
#include <iostream>

#include "common/batch.hpp"
#include "common/options.hpp"
#include "common/scenes.hpp"
#include "common/tool.hpp"
#include "csg/error.hpp"
#include "csg/eval/links.hpp"
#include "csg/eval/statistical.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/ithor.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/text/target.hpp"

using namespace csg;

int main(int argc, char** argv) {
  CLI::App app{
      "Evaluates link prediction (paper Table I): statistical baselines and CSG-TL against Eq. 1.", "csg-eval"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  app.require_subcommand(1);
  app.fallthrough();
  std::vector<std::string> train, tests;
  std::string train_rooms = "1-20", test_rooms = "26-30", cooccurrence, save_cooccurrence, receptacles, model_path,
              nocs_path, json_out, unseen_arg = "marginal";
  tools::SceneRuleOptions scene;
  tools::DataOptions data;
  io::LoadOptions load;
  eval::LinkEvalOptions opts;
  auto* links = app.add_subcommand("links", "link-prediction metrics per method, dataset and room type");
  links->add_option("--test", tests, "test scenes as [NAME=]PATH (file or folder; repeat for several datasets)")
      ->required();
  links
      ->add_option("--test-rooms", test_rooms, "iTHOR rooms kept from --test: FIRST-LAST within each room type, or all")
      ->capture_default_str();
  links->add_option("--train", train, "training scenes for the co-occurrence counts (files or folders)");
  links->add_option("--train-rooms", train_rooms, "iTHOR rooms kept from --train: FIRST-LAST, or all")
      ->capture_default_str();
  links->add_option(
      "--cooccurrence", cooccurrence, "read the co-occurrence counts (csg-cooccurrence JSON) instead of --train");
  links->add_option("--save-cooccurrence", save_cooccurrence, "write the counts made from --train to this file");
  links->add_option("--unseen", unseen_arg, "score of a pair unseen in training: marginal or zero")
      ->check(CLI::IsMember({"marginal", "zero"}))
      ->capture_default_str();
  links->add_option("--receptacles", receptacles, "ProcTHOR receptacles.json: adds the receptacle-prior method");
  links->add_option("--model", model_path, "CSG-TL weights: adds the csg-tl method");
  links->add_option("--model-nocs", nocs_path, "no-commonsense CSG-TL weights: adds the csg-tl-nocs method");
  tools::add_data_options(*links, data);
  links->add_option(
      "--asset-db", load.asset_db, "ProcTHOR asset-database.json (default: found next to or above the house)");
  tools::add_scene_rule_options(*links, scene, /*format=*/false);
  links->add_option("--threshold", opts.threshold, "likelihood at which a link is predicted (the paper's 0.5)")
      ->capture_default_str();
  links->add_option("--json", json_out, "write the results (csg-eval-links JSON) to this file");

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    tools::apply_scene_rule_options(scene);
    if (!(opts.threshold > 0.0 && opts.threshold <= 1.0))
      throw Error(ErrorCode::usage, "", "--threshold", "must be in (0, 1]");
    model::Unseen unseen = model::Unseen::marginal;
    model::parse_unseen(unseen_arg, unseen);
    const auto train_range = io::IthorRoomRange::parse(train_rooms, "--train-rooms");
    const auto test_range = io::IthorRoomRange::parse(test_rooms, "--test-rooms");
    auto keep = [](const io::IthorRoomRange& r) { return [r](const Scene& s) { return r.keeps(s.id); }; };
    if (!train.empty() && !cooccurrence.empty())
      throw Error(ErrorCode::usage, "", "--cooccurrence", "give either --train or --cooccurrence, not both");
    if (!save_cooccurrence.empty() && train.empty())
      throw Error(ErrorCode::usage, "", "--save-cooccurrence", "needs --train SCENES to count on");
    if (train.empty() && cooccurrence.empty() && receptacles.empty() && model_path.empty() && nocs_path.empty())
      throw Error(ErrorCode::usage, "", "--train",
          "no method: pass --train SCENES or --cooccurrence FILE (statistical), --receptacles FILE, --model or "
          "--model-nocs");
    // Test datasets first, so that a bad --test fails before any training work.
    std::vector<eval::LinkDataset> datasets;
    for (const std::string& spec : tests) {
      auto [name, path] = tools::dataset_spec(spec, "--test");
      for (const eval::LinkDataset& other : datasets)
        if (other.name == name)
          throw Error(
              ErrorCode::usage, spec, "--test", "two test datasets are called '" + name + "'; name them NAME=PATH");
      datasets.push_back({name, tools::load_all("csg-eval", {path}, load, "--test", keep(test_range)), {}});
      if (datasets.back().scenes.empty())
        throw Error(ErrorCode::usage, path, "--test", "no scene left after --test-rooms " + test_rooms);
      std::cerr << "csg-eval: test '" << name << "': " << datasets.back().scenes.size() << " scenes\n";
    }
    std::vector<std::unique_ptr<eval::TimedScorer>> scorers;
    auto add = [&](std::unique_ptr<ItemScorer> s) {
      scorers.push_back(std::make_unique<eval::TimedScorer>(std::move(s)));
    };
    if (!train.empty()) {
      const std::vector<Scene> scenes = tools::load_all("csg-eval", train, load, "--train", keep(train_range));
      eval::check_disjoint(scenes, datasets, "--train");
      model::CooccurrenceTable table;
      for (const Scene& s : scenes) table.add_scene(s, scene.rule, load.limits);
      std::cerr << "csg-eval: co-occurrence counted on " << scenes.size() << " training scenes\n";
      if (!save_cooccurrence.empty()) table.save(save_cooccurrence);
      add(std::make_unique<eval::StatisticalScorer>(std::move(table), unseen));
    } else if (!cooccurrence.empty()) {
      add(std::make_unique<eval::StatisticalScorer>(model::CooccurrenceTable::load(cooccurrence, load.limits), unseen));
    }
    if (!receptacles.empty())
      add(std::make_unique<eval::StatisticalScorer>(model::ReceptaclePrior::load(receptacles, load.limits)));
    std::shared_ptr<const text::KnowledgeBundle> kb;
    if (!model_path.empty() || !nocs_path.empty()) kb = tools::load_knowledge(data, load.limits);
    if (!nocs_path.empty()) add(CsgTlScorer::load(kb, nocs_path, "csg-tl-nocs", load.limits));
    if (!model_path.empty()) add(CsgTlScorer::load(kb, model_path, "csg-tl", load.limits));
    opts.edges = scene.rule;
    opts.threads = common.threads;
    opts.limits = load.limits;
    if (kb)
      opts.query = [kb](const Scene&, const Object& o) { return text::category_target(o.category, *kb->resolver); };
    std::vector<const ItemScorer*> raw;
    for (const auto& s : scorers) raw.push_back(s.get());
    const eval::LinkEvaluation ev = eval::evaluate_links(datasets, raw, opts);
    if (!json_out.empty()) io::write_file_atomic(json_out, ev.to_json().dump(1) + "\n");
    std::cout << ev.to_markdown();
    for (const auto& s : scorers) std::cerr << "csg-eval: " << s->report() << "\n";
    return 0;
  });
}
