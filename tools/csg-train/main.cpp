// csg-train: trains CSG-TL (paper Eq. 2–4) on link-prediction graphs built from scenes and writes a
// csg-model weights file. Scenes are split by the standard iTHOR rule unless --val is given.
#include <chrono>
#include <iostream>

#include "common/data_path.hpp"
#include "common/tool.hpp"
#include "csg/error.hpp"
#include "csg/io/load.hpp"
#include "csg/model/trainer.hpp"
#include "csg/model/weights_file.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/pipeline/dataset.hpp"
#include "csg/version.hpp"

using namespace csg;

namespace {

std::vector<Scene> load_all(const std::vector<std::string>& inputs, const io::LoadOptions& opts) {
  io::SceneLoader loader(opts);
  std::vector<Scene> out;
  for (const auto& in : inputs)
    for (const auto& path : io::expand_inputs(in))
      for (auto& s : loader.load(path)) out.push_back(std::move(s));
  return out;
}

std::string default_or(const std::string& given, const char* rel) {
  if (!given.empty()) return given;
  std::string p = tools::default_data_path(rel);
  if (p.empty()) throw Error(ErrorCode::io, rel, "", "shipped data file not found; pass its path explicitly");
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Trains the CSG-TL link-prediction model and writes a csg-model weights file.", "csg-train"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);

  std::vector<std::string> scenes, val_scenes, rearrangement, knowledge;
  std::string out, vectors, mode = "commonsense", numeric = "geometry", flow = "into_target", ithor_rooms, init;
  int episodes = 0;
  float text_scale = 10.0f;
  model::TrainOptions topt;
  model::ModelConfig cfg;
  std::uint64_t init_seed = 1;
  app.add_option("scenes", scenes, "training scenes (any csg-build format); iTHOR rooms are split x01-20 / x21-25")
      ->required();
  app.add_option("--val", val_scenes, "validation scenes (default: the iTHOR x21-x25 rooms among the inputs)");
  app.add_option("--rearrangement", rearrangement,
                 "rearrangement episode files: their placements of the rooms join the split of their room");
  app.add_option("--ithor-rooms", ithor_rooms, "folder of iTHOR FloorPlan*_physics.json (rearrangement base rooms)");
  app.add_option("--episodes", episodes, "rearrangement episodes used per room (0 = all)")->capture_default_str();
  app.add_option("-o,--output", out, "weights file to write")->required();
  app.add_option("--vectors", vectors, "word-vector file (default: the shipped one)");
  app.add_option("--knowledge", knowledge, "knowledge-base files (default: the shipped categories + pairs)");
  app.add_option("--features", mode, "commonsense or category_only (the no-commonsense ablation)")->capture_default_str();
  app.add_option("--edge-numeric", numeric, "numeric scene-edge attributes: geometry or none")->capture_default_str();
  app.add_option("--text-scale", text_scale, "factor on the unit-norm text encodings")->capture_default_str();
  app.add_option("--flow", flow, "target links: into_target or both_ways")->capture_default_str();
  app.add_option("--epochs", topt.epochs, "maximum epochs")->capture_default_str();
  app.add_option("--batch-size", topt.batch_size, "graphs per Adam step")->capture_default_str();
  app.add_option("--lr", topt.lr, "Adam learning rate")->capture_default_str();
  app.add_option("--pos-weight", topt.pos_weight, "positive-class weight (0 = auto)")->capture_default_str();
  app.add_option("--dropout", topt.feature_dropout, "feature dropout")->capture_default_str();
  app.add_option("--attention-dropout", topt.attention_dropout, "attention dropout")->capture_default_str();
  app.add_option("--patience", topt.patience, "early stopping patience (epochs)")->capture_default_str();
  app.add_option("--seed", topt.seed, "shuffling and dropout seed")->capture_default_str();
  app.add_option("--init-seed", init_seed, "parameter initialisation seed")->capture_default_str();
  app.add_option("--heads", cfg.gat_heads, "attention heads")->capture_default_str();
  app.add_option("--channels", cfg.gat_channels, "channels per head")->capture_default_str();

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    FeatureOptions fo;
    fo.text_scale = text_scale;
    if (!parse_feature_mode(mode, fo.mode)) throw Error(ErrorCode::usage, "", "--features", "unknown mode '" + mode + "'");
    if (!parse_edge_numeric(numeric, fo.numeric))
      throw Error(ErrorCode::usage, "", "--edge-numeric", "unknown value '" + numeric + "'");
    if (flow == "into_target") cfg.flow = model::TargetFlow::into_target;
    else if (flow == "both_ways") cfg.flow = model::TargetFlow::both_ways;
    else throw Error(ErrorCode::usage, "", "--flow", "unknown value '" + flow + "'");
    cfg.tc_heads = cfg.gat_heads;
    cfg.tc_channels = cfg.gat_channels;
    const auto t0 = std::chrono::steady_clock::now();

    if (knowledge.empty())
      knowledge = {default_or("", "knowledge/categories.json"), default_or("", "knowledge/pairs.json")};
    const std::string vec_path = default_or(vectors, "vectors/glove-wink-100d-q8.csgv");
    auto kn = Knowledge::load(vec_path, knowledge);
    FeatureBuilder fb(kn->kb, *kn->encoder, fo);

    io::LoadOptions lo;
    lo.ithor_rooms = ithor_rooms;
    std::vector<Scene> all = load_all(scenes, lo);
    if (!rearrangement.empty()) {
      io::LoadOptions ro = lo;
      ro.format = io::InputFormat::rearrangement;
      if (episodes > 0) ro.episode_last = episodes - 1;
      for (auto& s : load_all(rearrangement, ro)) all.push_back(std::move(s));
    }
    std::vector<Scene> train_s, val_s;
    if (!val_scenes.empty()) {
      train_s = std::move(all);
      val_s = load_all(val_scenes, lo);
    } else {
      for (auto& s : all) {
        const auto sp = ithor_split(s.id);
        if (!sp || *sp == Split::train) train_s.push_back(std::move(s));
        else if (*sp == Split::val) val_s.push_back(std::move(s));
        // test rooms never reach training
      }
    }
    ExampleOptions eo;
    eo.threads = static_cast<int>(common.threads);
    const auto train = make_examples(train_s, fb, eo);
    const auto val = make_examples(val_s, fb, eo);
    std::cerr << "csg-train: " << train_s.size() << " training scenes -> " << train.size() << " graphs; "
              << val_s.size() << " validation scenes -> " << val.size() << " graphs\n";
    if (train.empty()) throw Error(ErrorCode::invalid, scenes.front(), "", "no training graph (no movable object?)");

    model::Model m(fb.model_config(cfg));
    m.init_random(init_seed);
    topt.threads = static_cast<int>(common.threads);
    topt.progress = model::print_progress;
    const auto res = model::train(m, train, val, topt);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    nlohmann::ordered_json feat = fo.to_json();
    feat["vectors"] = vec_path.substr(vec_path.find_last_of('/') + 1);
    feat["vectors_dim"] = kn->encoder->dim();
    nlohmann::ordered_json tr;
    tr["tool"] = std::string("csg-train ") + CSG_VERSION_STRING;
    tr["training_scenes"] = train_s.size();
    tr["training_graphs"] = train.size();
    tr["validation_scenes"] = val_s.size();
    tr["validation_graphs"] = val.size();
    tr["epochs_run"] = res.history.size();
    tr["best_epoch"] = res.best_epoch;
    tr["pos_weight"] = res.pos_weight;
    tr["seed"] = topt.seed;
    tr["init_seed"] = init_seed;
    tr["val_recall"] = res.best.recall;
    tr["val_precision"] = res.best.precision;
    tr["val_f1"] = res.best.f1;
    tr["seconds"] = secs;
    feat["training"] = tr;
    std::vector<model::GraphInput> tests;
    for (std::size_t i = 0; i < std::min<std::size_t>(2, val.empty() ? train.size() : val.size()); ++i)
      tests.push_back(val.empty() ? train[i].input : val[i].input);
    model::save_model(out, m, feat, tests);
    std::cout << "wrote " << out << ": best epoch " << res.best_epoch << " of " << res.history.size()
              << ", validation recall " << res.best.recall << " precision " << res.best.precision << " F1 "
              << res.best.f1 << ", " << secs << " s\n";
    return 0;
  });
}
