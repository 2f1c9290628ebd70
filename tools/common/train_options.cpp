#include "common/train_options.hpp"

#include <algorithm>
#include <memory>
#include <set>

#include "common/scenes.hpp"
#include "csg/error.hpp"
#include "csg/eval/orr.hpp"
#include "csg/eval/placements.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/text/tokenize.hpp"
#include "csg/viz/learning_curve.hpp"

namespace csg::tools {

void add_training_options(CLI::App& app, train::TrainingSpec& spec, TrainingFlags& f) {
  model::TrainOptions& t = spec.train;
  model::ModelConfig& cfg = spec.model;
  cfg.flow = model::TargetFlow::both_ways;
  app.add_option("--features", f.mode, "commonsense or category_only (the no-commonsense ablation)")
      ->capture_default_str();
  app.add_option("--edge-numeric", f.numeric, "numeric scene-edge attributes: geometry or none")->capture_default_str();
  app.add_option("--text-scale", f.text_scale, "factor on the unit-norm text encodings")->capture_default_str();
  app.add_option("--attributes", f.attributes, "map attributes of the items: none, map or map_rooms")
      ->capture_default_str();
  app.add_option("--knowledge-match", f.knowledge, "knowledge-match pair features: none or lists")
      ->capture_default_str();
  app.add_flag("--priors", f.priors, "pair priors: one co-occurrence table per training source");
  app.add_option("--prior-use", f.prior_use, "where priors enter: node_input, target_edge, head, logit (joined by +)")
      ->capture_default_str();
  app.add_option("--flow", f.flow, "target links: into_target or both_ways")->capture_default_str();
  app.add_option("--gat-layers", cfg.gat_layers, "GATConv layers")->capture_default_str();
  app.add_option("--heads", cfg.gat_heads, "attention heads")->capture_default_str();
  app.add_option("--channels", cfg.gat_channels, "channels per head")->capture_default_str();
  app.add_option("--hidden", cfg.mlp_hidden, "link-head hidden width")->capture_default_str();
  app.add_option("--bilinear", cfg.bilinear_rank, "rank of the head's bilinear term (0 = off)")->capture_default_str();
  app.add_flag("--beta", cfg.beta, "TransformerConv gate");
  app.add_option("--epochs", t.epochs, "maximum epochs")->capture_default_str();
  app.add_option("--batch-size", t.batch_size, "graphs per Adam step")->capture_default_str();
  app.add_option("--lr", t.lr, "peak learning rate")->capture_default_str();
  app.add_option("--schedule", f.schedule, "learning rate: cosine or constant")->capture_default_str();
  app.add_option("--warmup", t.warmup_epochs, "warm-up epochs (cosine)")->capture_default_str();
  app.add_option("--weight-decay", t.weight_decay, "AdamW weight decay")->capture_default_str();
  app.add_option("--pos-weight", t.pos_weight, "positive-class weight (0 = auto)")->capture_default_str();
  app.add_option("--bce", t.bce_weight, "weight of the BCE term")->capture_default_str();
  app.add_option("--listwise", t.listwise_weight, "weight of the listwise term")->capture_default_str();
  app.add_option("--dropout", t.feature_dropout, "feature dropout (layer outputs)")->capture_default_str();
  app.add_option("--attention-dropout", t.attention_dropout, "attention dropout")->capture_default_str();
  app.add_option("--input-dropout", t.input_dropout, "input dropout")->capture_default_str();
  app.add_option("--context-dropout", t.context_dropout, "drop the whole message-passing output of a graph")
      ->capture_default_str();
  app.add_option("--category-dropout", t.category_dropout,
         "per graph and epoch, zero the target's category encoding x_cat with this probability")
      ->capture_default_str();
  app.add_option("--prior-dropout", t.prior_dropout,
         "per graph and epoch, give the target the priors of an unseen category with this probability")
      ->capture_default_str();
  app.add_flag("--known-context", spec.known_context,
      "known movable objects are graph nodes: each training graph gets a random fraction of the other movable "
      "objects as known (features known_nodes)");
  app.add_option("--known-none", spec.known_none, "with --known-context, the share of graphs with none known")
      ->capture_default_str();
  app.add_option("--ema", t.ema, "decay of the weights' moving average (0 = off)")->capture_default_str();
  app.add_option("--patience", t.patience, "early stopping patience (epochs; 0 = off)")->capture_default_str();
  app.add_option("--select", t.select, "best-epoch criterion: top1, top3, auroc, f1, recall, loss or rank")
      ->capture_default_str();
  app.add_option("--seed", t.seed, "shuffling and dropout seed")->capture_default_str();
  app.add_option("--init-seed", spec.init_seed, "parameter initialisation seed")->capture_default_str();
}

void apply_training_options(const TrainingFlags& f, train::TrainingSpec& spec) {
  model::FeatureOptions& fo = spec.features;
  model::ModelConfig& cfg = spec.model;
  fo.text_scale = f.text_scale;
  auto bad = [](const char* option, const std::string& v) {
    return Error(ErrorCode::usage, "", option,
        std::string(option == std::string("--features") ? "unknown mode '" : "unknown value '") + v + "'");
  };
  if (!model::parse_feature_mode(f.mode, fo.mode)) throw bad("--features", f.mode);
  if (!model::parse_edge_numeric(f.numeric, fo.numeric)) throw bad("--edge-numeric", f.numeric);
  if (!model::parse_node_attributes(f.attributes, fo.attributes)) throw bad("--attributes", f.attributes);
  if (!model::parse_knowledge_match(f.knowledge, fo.knowledge)) throw bad("--knowledge-match", f.knowledge);
  if (!model::parse_target_flow(f.flow, cfg.flow)) throw bad("--flow", f.flow);
  if (!model::parse_prior_use(f.prior_use, cfg.prior_use)) throw bad("--prior-use", f.prior_use);
  if (!model::parse_schedule(f.schedule, spec.train.schedule)) throw bad("--schedule", f.schedule);
  if (f.priors != (cfg.prior_use != model::kPriorNone))
    throw Error(ErrorCode::usage, "", "--prior-use", "--priors and --prior-use go together");
  spec.priors = f.priors;
  fo.known_nodes = spec.known_context;
  cfg.tc_heads = cfg.gat_heads;
  cfg.tc_channels = cfg.gat_channels;
}

void add_train_options(CLI::App& app, TrainToolOptions& o) {
  app.add_option("scenes", o.train, "training scenes of the source 'main' (same as --train main=PATH)");
  app.add_option("--train", o.train,
      "NAME=PATH: training scenes of source NAME (iTHOR rooms x21-25 go to validation, x26-30 are dropped)");
  app.add_option("--val", o.val, "NAME=PATH: validation scenes of source NAME");
  app.add_option("--source-weight", o.source_weights, "NAME=W: weight of source NAME's graphs in the loss");
  app.add_option("--rearrangement", o.rearrangement,
      "rearrangement episode files: placements in their base rooms, a source of their own");
  app.add_option(
         "--rearrangement-weight", o.rearrangement_weight, "weight of the rearrangement placements (0 = not used)")
      ->capture_default_str();
  app.add_option("--rearrangement-of", o.rearrangement_of,
         "the source holding their base rooms (its priors leave the room out)")
      ->capture_default_str();
  app.add_option("--ithor-rooms", o.ithor_rooms, "folder of iTHOR FloorPlan*_physics.json (rearrangement base rooms)");
  app.add_option("--episodes", o.episodes, "rearrangement episodes used per room (0 = all)")->capture_default_str();
  app.add_option("--placement", o.placement_sources,
      "NAME: source NAME is labelled by its objects' acceptable receptacles (Housekeep), not by Eq. 1");
  app.add_option("--orm-votes", o.orm_votes, "Housekeep's human votes: synthetic-room graphs of --orm-split's objects");
  app.add_option("--orm-split", o.orm_split, "the votes' split to train on")->capture_default_str();
  app.add_option("--orm-val-split", o.orm_val_split, "the votes' split to validate on (empty = none)");
  app.add_option("--orm-weight", o.orm_weight, "weight of the votes' graphs in the loss")->capture_default_str();
  app.add_option("--orm-threshold", o.orm_threshold, "votes that make a receptacle correct (hard labels)")
      ->capture_default_str();
  app.add_option("--exclude-targets", o.exclude_targets,
      "file of target categories held out from training (one per line): no training graph or prior count");
  app.add_option("--dump", o.dump, "write every example's pairwise features to this folder (PyTorch prototype)");
  app.add_flag("--dump-only", o.spec.examples_only, "with --dump: write the examples, do not train");
  app.add_option("-o,--output", o.out, "weights file to write");
  add_data_options(app, o.data);
  add_training_options(app, o.spec, o.flags);
  app.add_option("--log", o.log, "write one JSON line per epoch to this file");
  app.add_option("--curve", o.curve, "write the learning curve (SVG) to this file");
  app.add_option("--plot", o.plot, "draw the learning curve of a past --log (with --curve) and exit");
}

void plot_training_log(const TrainToolOptions& o) {
  if (o.curve.empty()) throw Error(ErrorCode::usage, "", "--curve", "--plot needs --curve FILE.svg");
  io::write_file_atomic(o.curve, viz::learning_curve_svg(viz::read_training_log(o.plot), o.plot, o.plot));
}

void check_train_options(TrainToolOptions& o, unsigned threads) {
  if (o.spec.examples_only && o.dump.empty()) throw Error(ErrorCode::usage, "", "--dump-only", "needs --dump DIR");
  if (o.out.empty() && !o.spec.examples_only) throw Error(ErrorCode::usage, "", "--output", "required");
  if (o.train.empty())
    throw Error(ErrorCode::usage, "", "--train", "give training scenes: SCENES or --train NAME=PATH");
  apply_training_options(o.flags, o.spec);
  o.spec.threads = static_cast<int>(threads);
  o.spec.train.threads = o.spec.threads;
}

namespace {

// One synthetic room per (object of `split`, room type with a correct receptacle): the room of
// eval::orr_scene and the object as a movable thing whose acceptable set is the receptacles its
// annotators called correct. The scene id "orm-<room>" keeps one graph per object and room.
std::vector<Scene> orm_scenes(const eval::OrmVotes& votes, const std::string& split, int threshold) {
  std::vector<Scene> out;
  for (const std::string& room : votes.room_types()) {
    const auto recs = votes.receptacles_of(room);
    std::vector<std::string> names;
    for (const auto& [name, index] : recs) names.push_back(name);
    const Scene base = eval::orr_scene(room, names);
    for (const auto& obj : votes.objects) {
      if (obj.split != split) continue;
      Scene s = base;
      s.id = "orm-" + room + "/" + obj.name;
      Object t;
      t.id = "target";
      t.category = obj.name;
      t.role = Role::movable;
      t.box.center = Vec3(0.3, 0.3, 0.1);
      t.box.size = Vec3(0.2, 0.2, 0.2);
      t.position = t.box.center;
      t.room = s.rooms.front().id;
      for (std::size_t k = 0; k < recs.size(); ++k)
        if (obj.correct[recs[k].second] >= threshold) t.acceptable.push_back(s.objects[k].id);
      if (t.acceptable.empty()) continue;
      s.objects.push_back(std::move(t));
      s.reindex();
      out.push_back(std::move(s));
    }
  }
  return out;
}

}  // namespace

void apply_exclusions(TrainToolOptions& o, const text::KnowledgeBase& kb) {
  if (o.exclude_targets.empty()) return;
  auto held = std::make_shared<std::set<std::string>>();
  for (const std::string& name : eval::load_category_list(o.exclude_targets))
    held->insert(kb.resolve(name).value_or(text::normalize_name(name)));
  if (held->empty())
    throw Error(ErrorCode::usage, o.exclude_targets, "--exclude-targets", "the file names no category");
  o.spec.keep_target = [held](std::string_view key) { return held->count(std::string(key)) == 0; };
}

void check_train_files(const TrainToolOptions& o) {
  RunFiles files;
  for (const auto& s : o.train) files.input(split_named(s, "--train", "main").second);
  for (const auto& s : o.val) files.input(split_named(s, "--val", "main").second);
  files.inputs(o.rearrangement).input(o.ithor_rooms).input(o.plot).input(o.orm_votes).input(o.exclude_targets);
  if (o.plot.empty()) add_data_inputs(files, o.data);
  files.output("-o", o.out).output("--log", o.log).output("--curve", o.curve).check();
}

void load_training_sources(TrainToolOptions& o) {
  train::TrainingSpec& spec = o.spec;
  io::LoadOptions lo;
  lo.ithor_rooms = o.ithor_rooms;
  for (const auto& s : o.train) {
    const auto [name, path] = split_named(s, "--train", "main");
    train::add_split_scenes(train::source(spec, name), load_all("csg-train", {path}, lo, "--train"));
  }
  for (const auto& s : o.val) {
    const auto [name, path] = split_named(s, "--val", "main");
    for (auto& sc : load_all("csg-train", {path}, lo, "--val")) train::source(spec, name).val.push_back(std::move(sc));
  }
  if (!o.rearrangement.empty() && o.rearrangement_weight > 0) {
    io::LoadOptions ro = lo;
    ro.format = "rearrangement";
    if (o.episodes > 0) ro.episode_last = o.episodes - 1;
    train::TrainingSource& r = train::source(spec, "rearrangement");
    r.weight = o.rearrangement_weight, r.count_priors = false, r.exclude_from = o.rearrangement_of;
    train::add_split_scenes(r, load_all("csg-train", o.rearrangement, ro, "--rearrangement"), /*train_only=*/true);
  }
  for (const auto& name : o.placement_sources) {
    auto it = std::find_if(spec.sources.begin(), spec.sources.end(), [&](const auto& x) { return x.name == name; });
    if (it == spec.sources.end()) throw Error(ErrorCode::usage, "", "--placement", "no source '" + name + "'");
    it->labels = train::Labels::placement;
    it->count_priors = false;
  }
  if (!o.orm_votes.empty()) {
    const eval::OrmVotes votes = eval::OrmVotes::load(o.orm_votes);
    if (o.orm_threshold < 1 || o.orm_threshold > votes.annotators)
      throw Error(ErrorCode::usage, "", "--orm-threshold", "must be in 1.." + std::to_string(votes.annotators));
    train::TrainingSource& r = train::source(spec, "orm");
    r.labels = train::Labels::placement;
    r.count_priors = false;
    r.weight = o.orm_weight;
    r.train = orm_scenes(votes, o.orm_split, o.orm_threshold);
    if (r.train.empty())
      throw Error(ErrorCode::usage, o.orm_votes, "--orm-split", "no object of split '" + o.orm_split + "'");
    if (!o.orm_val_split.empty()) r.val = orm_scenes(votes, o.orm_val_split, o.orm_threshold);
  }
  for (const auto& s : o.source_weights) {
    // Not a structured binding: Clang 14 cannot capture one in the lambda below.
    const std::pair<std::string, std::string> named = split_named(s, "--source-weight", "main");
    const std::string& name = named.first;
    const std::string& w = named.second;
    auto it = std::find_if(spec.sources.begin(), spec.sources.end(), [&](const auto& x) { return x.name == name; });
    if (it == spec.sources.end()) throw Error(ErrorCode::usage, "", "--source-weight", "no source '" + name + "'");
    it->weight = static_cast<float>(parse_number(w, "--source-weight"));
  }
}

}  // namespace csg::tools
