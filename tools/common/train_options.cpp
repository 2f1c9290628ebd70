#include "common/train_options.hpp"

#include "csg/error.hpp"

namespace csg::tools {

void add_training_options(CLI::App& app, train::TrainingSpec& spec, TrainingFlags& f) {
  model::TrainOptions& t = spec.train;
  model::ModelConfig& cfg = spec.model;
  cfg.flow = model::TargetFlow::both_ways;
  app.add_option("--features", f.mode, "commonsense or category_only (the no-commonsense ablation)")
      ->capture_default_str();
  app.add_option("--edge-numeric", f.numeric, "numeric scene-edge attributes: geometry or none")->capture_default_str();
  app.add_option("--text-scale", f.text_scale, "factor on the unit-norm text encodings")->capture_default_str();
  app.add_option("--attributes", f.attributes, "map attributes of the items: none or map")->capture_default_str();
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
  if (!model::parse_target_flow(f.flow, cfg.flow)) throw bad("--flow", f.flow);
  if (!model::parse_prior_use(f.prior_use, cfg.prior_use)) throw bad("--prior-use", f.prior_use);
  if (!model::parse_schedule(f.schedule, spec.train.schedule)) throw bad("--schedule", f.schedule);
  if (f.priors != (cfg.prior_use != model::kPriorNone))
    throw Error(ErrorCode::usage, "", "--prior-use", "--priors and --prior-use go together");
  spec.priors = f.priors;
  cfg.tc_heads = cfg.gat_heads;
  cfg.tc_channels = cfg.gat_channels;
}

}  // namespace csg::tools
