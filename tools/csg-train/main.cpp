// csg-train: trains CSG-TL (paper Eq. 2–4) on link-prediction graphs built from named sources of
// scenes and writes a csg-model weights file; --plot draws the learning curve of a past run.
#include <fstream>
#include <iostream>
#include <map>

#include "common/batch.hpp"
#include "common/data_path.hpp"
#include "common/tool.hpp"
#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/load.hpp"
#include "csg/model/weights_file.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/pipeline/learning_curve.hpp"
#include "csg/pipeline/training_run.hpp"
#include "csg/version.hpp"

using namespace csg;

namespace {

std::vector<Scene> load_all(const std::string& path, const io::LoadOptions& opts) {
  io::SceneLoader loader(opts);
  std::vector<Scene> out;
  for (const auto& p : tools::expand_inputs_noted("csg-train", path))
    for (auto& s : loader.load(p)) out.push_back(std::move(s));
  return out;
}

/// NAME=VALUE, or a bare VALUE for the source "main".
std::pair<std::string, std::string> split_spec(const std::string& spec, const char* option) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) return {"main", spec};
  if (eq == 0 || eq + 1 == spec.size()) throw Error(ErrorCode::usage, "", option, "expected NAME=VALUE, got '" + spec + "'");
  return {spec.substr(0, eq), spec.substr(eq + 1)};
}

std::string shipped(const std::string& given, const char* rel) {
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
  std::vector<std::string> train_specs, val_specs, weight_specs, rearrangement, knowledge;
  std::string out, vectors, mode = "commonsense", numeric = "geometry", flow = "both_ways", ithor_rooms, attributes = "none";
  std::string prior_use = "none", schedule = "cosine", log_path, curve_path, plot_path, rearr_of = "ithor";
  int episodes = 1;
  float text_scale = 10.0f, rearr_weight = 0.0f;
  bool priors = false;
  TrainingSpec spec;
  model::TrainOptions& t = spec.train;
  model::ModelConfig& cfg = spec.model;
  cfg.flow = model::TargetFlow::both_ways;
  app.add_option("scenes", train_specs, "training scenes of the source 'main' (same as --train main=PATH)");
  app.add_option("--train", train_specs, "NAME=PATH: training scenes of source NAME (iTHOR rooms x21-25 go to validation, x26-30 are dropped)");
  app.add_option("--val", val_specs, "NAME=PATH: validation scenes of source NAME");
  app.add_option("--source-weight", weight_specs, "NAME=W: weight of source NAME's graphs in the loss");
  app.add_option("--rearrangement", rearrangement, "rearrangement episode files: placements in their base rooms, a source of their own");
  app.add_option("--rearrangement-weight", rearr_weight, "weight of the rearrangement placements (0 = not used)")->capture_default_str();
  app.add_option("--rearrangement-of", rearr_of, "the source holding their base rooms (its priors leave the room out)")->capture_default_str();
  app.add_option("--ithor-rooms", ithor_rooms, "folder of iTHOR FloorPlan*_physics.json (rearrangement base rooms)");
  app.add_option("--episodes", episodes, "rearrangement episodes used per room (0 = all)")->capture_default_str();
  app.add_option("-o,--output", out, "weights file to write");
  app.add_option("--vectors", vectors, "word-vector file (default: the shipped one)");
  app.add_option("--knowledge", knowledge, "knowledge-base files (default: the shipped categories + pairs)");
  std::string wordnet;
  app.add_option("--wordnet", wordnet, "WordNet 3.0 database folder, or none (default: $CSG_WORDNET_DIR, else /usr/share/wordnet)");
  app.add_option("--features", mode, "commonsense or category_only (the no-commonsense ablation)")->capture_default_str();
  app.add_option("--edge-numeric", numeric, "numeric scene-edge attributes: geometry or none")->capture_default_str();
  app.add_option("--text-scale", text_scale, "factor on the unit-norm text encodings")->capture_default_str();
  app.add_option("--attributes", attributes, "map attributes of the items: none or map")->capture_default_str();
  app.add_flag("--priors", priors, "pair priors: one co-occurrence table per training source");
  app.add_option("--prior-use", prior_use, "where priors enter: node_input, target_edge, head, logit (joined by +)")->capture_default_str();
  app.add_option("--flow", flow, "target links: into_target or both_ways")->capture_default_str();
  app.add_option("--gat-layers", cfg.gat_layers, "GATConv layers")->capture_default_str();
  app.add_option("--heads", cfg.gat_heads, "attention heads")->capture_default_str();
  app.add_option("--channels", cfg.gat_channels, "channels per head")->capture_default_str();
  app.add_option("--hidden", cfg.mlp_hidden, "link-head hidden width")->capture_default_str();
  app.add_option("--bilinear", cfg.bilinear_rank, "rank of the head's bilinear term (0 = off)")->capture_default_str();
  app.add_flag("--beta", cfg.beta, "TransformerConv gate");
  app.add_option("--epochs", t.epochs, "maximum epochs")->capture_default_str();
  app.add_option("--batch-size", t.batch_size, "graphs per Adam step")->capture_default_str();
  app.add_option("--lr", t.lr, "peak learning rate")->capture_default_str();
  app.add_option("--schedule", schedule, "learning rate: cosine or constant")->capture_default_str();
  app.add_option("--warmup", t.warmup_epochs, "warm-up epochs (cosine)")->capture_default_str();
  app.add_option("--weight-decay", t.weight_decay, "AdamW weight decay")->capture_default_str();
  app.add_option("--pos-weight", t.pos_weight, "positive-class weight (0 = auto)")->capture_default_str();
  app.add_option("--bce", t.bce_weight, "weight of the BCE term")->capture_default_str();
  app.add_option("--listwise", t.listwise_weight, "weight of the listwise term")->capture_default_str();
  app.add_option("--dropout", t.feature_dropout, "feature dropout (layer outputs)")->capture_default_str();
  app.add_option("--attention-dropout", t.attention_dropout, "attention dropout")->capture_default_str();
  app.add_option("--input-dropout", t.input_dropout, "input dropout")->capture_default_str();
  app.add_option("--context-dropout", t.context_dropout, "drop the whole message-passing output of a graph")->capture_default_str();
  app.add_option("--ema", t.ema, "decay of the weights' moving average (0 = off)")->capture_default_str();
  app.add_option("--patience", t.patience, "early stopping patience (epochs; 0 = off)")->capture_default_str();
  app.add_option("--select", t.select, "best-epoch criterion: top1, top3, auroc, f1, recall, loss or rank")->capture_default_str();
  app.add_option("--seed", t.seed, "shuffling and dropout seed")->capture_default_str();
  app.add_option("--init-seed", spec.init_seed, "parameter initialisation seed")->capture_default_str();
  app.add_option("--log", log_path, "write one JSON line per epoch to this file");
  app.add_option("--curve", curve_path, "write the learning curve (SVG) to this file");
  app.add_option("--plot", plot_path, "draw the learning curve of a past --log (with --curve) and exit");

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    if (!plot_path.empty()) {
      if (curve_path.empty()) throw Error(ErrorCode::usage, "", "--curve", "--plot needs --curve FILE.svg");
      io::write_file_atomic(curve_path, learning_curve_svg(read_training_log(plot_path), plot_path, plot_path));
      return 0;
    }
    if (out.empty()) throw Error(ErrorCode::usage, "", "--output", "required");
    if (train_specs.empty()) throw Error(ErrorCode::usage, "", "--train", "give training scenes: SCENES or --train NAME=PATH");
    FeatureOptions& fo = spec.features;
    fo.text_scale = text_scale;
    if (!parse_feature_mode(mode, fo.mode)) throw Error(ErrorCode::usage, "", "--features", "unknown mode '" + mode + "'");
    if (!parse_edge_numeric(numeric, fo.numeric)) throw Error(ErrorCode::usage, "", "--edge-numeric", "unknown value '" + numeric + "'");
    if (!parse_node_attributes(attributes, fo.attributes)) throw Error(ErrorCode::usage, "", "--attributes", "unknown value '" + attributes + "'");
    if (!model::parse_target_flow(flow, cfg.flow)) throw Error(ErrorCode::usage, "", "--flow", "unknown value '" + flow + "'");
    if (!model::parse_prior_use(prior_use, cfg.prior_use)) throw Error(ErrorCode::usage, "", "--prior-use", "unknown value '" + prior_use + "'");
    if (!model::parse_schedule(schedule, t.schedule)) throw Error(ErrorCode::usage, "", "--schedule", "unknown value '" + schedule + "'");
    if (priors != (cfg.prior_use != model::kPriorNone))
      throw Error(ErrorCode::usage, "", "--prior-use", "--priors and --prior-use go together");
    spec.priors = priors;
    cfg.tc_heads = cfg.gat_heads;
    cfg.tc_channels = cfg.gat_channels;
    spec.threads = static_cast<int>(common.threads);
    t.threads = spec.threads;
    io::LoadOptions lo;
    lo.ithor_rooms = ithor_rooms;
    std::map<std::string, TrainingSource> sources;
    std::vector<std::string> order;
    auto source = [&](const std::string& name) -> TrainingSource& {
      if (!sources.count(name)) order.push_back(name), sources[name].name = name;
      return sources[name];
    };
    for (const auto& s : train_specs) {
      const auto [name, path] = split_spec(s, "--train");
      for (auto& sc : load_all(path, lo)) {
        const auto sp = ithor_split(sc.id);
        if (!sp || *sp == Split::train) source(name).train.push_back(std::move(sc));
        else if (*sp == Split::val) source(name).val.push_back(std::move(sc));
      }
    }
    for (const auto& s : val_specs) {
      const auto [name, path] = split_spec(s, "--val");
      for (auto& sc : load_all(path, lo)) source(name).val.push_back(std::move(sc));
    }
    if (!rearrangement.empty() && rearr_weight > 0) {
      io::LoadOptions ro = lo;
      ro.format = io::InputFormat::rearrangement;
      if (episodes > 0) ro.episode_last = episodes - 1;
      TrainingSource& r = source("rearrangement");
      r.weight = rearr_weight, r.count_priors = false, r.exclude_from = rearr_of;
      for (const auto& f : rearrangement)
        for (auto& sc : load_all(f, ro))
          if (const auto sp = ithor_split(sc.id); sp && *sp == Split::train) r.train.push_back(std::move(sc));
    }
    for (const auto& s : weight_specs) {
      const auto [name, w] = split_spec(s, "--source-weight");
      if (!sources.count(name)) throw Error(ErrorCode::usage, "", "--source-weight", "no source '" + name + "'");
      sources[name].weight = std::stof(w);
    }
    for (const auto& n : order) spec.sources.push_back(std::move(sources[n]));
    if (knowledge.empty()) knowledge = {shipped("", "knowledge/categories.json"), shipped("", "knowledge/pairs.json")};
    const std::string vec_path = shipped(vectors, "vectors/glove-wink-100d-q8.csgv");
    auto kn = Knowledge::load(vec_path, knowledge, {}, tools::wordnet_dir(wordnet));
    spec.resolver = kn->resolver.get();
    std::ofstream log;
    if (!log_path.empty()) log.open(log_path);
    std::vector<nlohmann::json> records;
    t.progress = [&](const model::TrainProgress& p) {
      model::print_progress(p);
      records.push_back(p.record->to_json());
      if (log) log << records.back().dump() << "\n" << std::flush;
    };
    TrainingOutcome res = run_training(kn->kb, *kn->encoder, spec);
    std::cerr << "csg-train: " << res.train_scenes << " training scenes -> " << res.train_graphs << " graphs; "
              << res.val_scenes << " validation scenes -> " << res.val_graphs << " graphs\n";
    nlohmann::ordered_json feat = res.features.to_json();
    feat["vectors"] = vec_path.substr(vec_path.find_last_of('/') + 1);
    feat["vectors_dim"] = kn->encoder->dim();
    nlohmann::ordered_json tr = {{"tool", std::string("csg-train ") + CSG_VERSION_STRING}, {"sources", res.sources},
                                 {"epochs_run", res.result.history.size()}, {"best_epoch", res.result.best_epoch},
                                 {"pos_weight", res.result.pos_weight}, {"seed", t.seed}, {"init_seed", spec.init_seed},
                                 {"select", t.select}, {"validation", res.result.best.links.to_json()},
                                 {"seconds", res.result.seconds}};
    feat["training"] = tr;
    model::save_model(out, *res.model, feat, res.self_tests);
    if (!curve_path.empty()) io::write_file_atomic(curve_path, learning_curve_svg(records, out));
    std::cout << "wrote " << out << ": best epoch " << res.result.best_epoch << " of " << res.result.history.size()
              << " (" << t.select << " " << res.result.best.criterion(t.select) << "), calibration scale "
              << res.result.calibration.scale << " bias " << res.result.calibration.bias << " log_items "
              << res.result.calibration.log_items << ", "
              << res.result.seconds << " s\n";
    return 0;
  });
}
