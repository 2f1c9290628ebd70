// Dropout (gradient exact for the drawn masks, full dropout leaves only the head's biases,
// inference unchanged) and the training loop (learns a learnable task, identical for 1 and 2
// threads, early stopping restores the best epoch, metrics against a hand-worked example).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "csg/error.hpp"
#include "csg/model/gradients.hpp"
#include "csg/model/model.hpp"
#include "csg/model/trainer.hpp"
#include "csg/model/weights_file.hpp"
#include "gradient_fixture.hpp"

using namespace csg::model;

namespace {

struct DropCase {
  bool beta;
  TargetFlow flow;
  int G;
  float context = 0.0f;  // context dropout; the seed below keeps v* (a dropped v* has no gradient to check)
};

class DropoutGradient : public ::testing::TestWithParam<DropCase> {};

TEST_P(DropoutGradient, ExactForTheDrawnMasks) {
  const DropCase dc = GetParam();
  const ModelConfig cfg = csg::test::gradient_config(dc.beta, dc.flow, dc.G);
  BasicModel<double> m(cfg);
  m.init_random(31);
  RandomGraphOptions o;
  o.num_nodes = 7;
  o.scale = 1.5f;
  const GraphInput in = random_graph_input(cfg, o, 9);
  const auto y = csg::test::random_labels(7, 4);
  const TrainingNoise noise{12345, 0.3f, 0.25f, 0.2f, dc.context};
  Workspace<double> ws;
  const auto p0 = m.forward(in, ws);
  const std::vector<double> p_before(p0.begin(), p0.end());

  std::vector<double> grad(m.num_parameters(), 0.0), plain(m.num_parameters(), 0.0);
  const double loss = loss_and_gradient(m, in, y, LossOptions{1.5}, ws, grad, noise);
  const double plain_loss = loss_and_gradient(m, in, y, LossOptions{1.5}, ws, plain);
  EXPECT_GT(std::abs(loss - plain_loss), 1e-6) << "dropout changed nothing";
  std::vector<double> scratch(m.num_parameters(), 0.0);
  EXPECT_EQ(loss_and_gradient(m, in, y, LossOptions{1.5}, ws, scratch, noise), loss) << "same seed, same masks";
  EXPECT_NE(
      loss_and_gradient(m, in, y, LossOptions{1.5}, ws, scratch, TrainingNoise{12346, 0.3f, 0.25f, 0.2f, dc.context}),
      loss);

  // Inference after a noisy step is the plain model again.
  const auto p_after = m.forward(in, ws);
  for (std::size_t i = 0; i < p_before.size(); ++i) EXPECT_EQ(p_after[i], p_before[i]);

  auto params = m.parameters();
  auto loss_at = [&] {
    std::fill(scratch.begin(), scratch.end(), 0.0);
    return loss_and_gradient(m, in, y, LossOptions{1.5}, ws, scratch, noise);
  };
  const double h = 1e-6;
  int differs = 0;
  for (const auto& t : m.tensors()) {
    double worst = 0, scale = 0;
    const std::size_t step = std::max<std::size_t>(1, t.size() / 15);
    for (std::size_t e = 0; e < t.size(); e += step) {
      const std::size_t i = t.offset + e;
      const double keep = params[i];
      params[i] = keep + h;
      const double lp = loss_at();
      params[i] = keep - h;
      const double lm = loss_at();
      params[i] = keep;
      const double fd = (lp - lm) / (2 * h);
      worst = std::max(worst, std::abs(fd - grad[i]));
      scale = std::max(scale, std::abs(fd));
      differs += std::abs(grad[i] - plain[i]) > 1e-9;
    }
    EXPECT_LE(worst, 1e-8 + 1e-5 * scale) << t.name << " (max |fd| " << scale << ")";
  }
  EXPECT_GT(differs, 0);
}

INSTANTIATE_TEST_SUITE_P(Model, DropoutGradient,
    ::testing::Values(DropCase{false, TargetFlow::into_target, 0}, DropCase{true, TargetFlow::into_target, 2},
        DropCase{true, TargetFlow::both_ways, 2}, DropCase{false, TargetFlow::both_ways, 2, 0.5f}));

TEST(Dropout, FullFeatureDropoutLeavesOnlyTheHeadBiases) {
  // With every input feature and v* dropped (input and feature dropout), every scene node's logit is
  // w2 . ReLU(b1) + b2 whatever the graph, computed here by hand.
  const ModelConfig cfg = csg::test::gradient_config(false, TargetFlow::into_target, 0);
  BasicModel<double> m(cfg);
  m.init_random(5);
  const GraphInput in = random_graph_input(cfg, RandomGraphOptions{}, 3);
  const auto y = csg::test::random_labels(in.num_nodes(), 8);
  const auto P = m.parameters();
  const TensorInfo *b1 = m.find_tensor("head.lin1.bias"), *w2 = m.find_tensor("head.lin2.weight"),
                   *b2 = m.find_tensor("head.lin2.bias");
  double z = P[b2->offset];
  for (int c = 0; c < cfg.mlp_hidden; ++c)
    z += P[w2->offset + static_cast<std::size_t>(c)] * std::max(0.0, P[b1->offset + static_cast<std::size_t>(c)]);
  const double p = 1 / (1 + std::exp(-z));
  double want = 0;
  for (const float yf : y) {
    const double yi = yf;
    want -= yi * std::log(p) + (1 - yi) * std::log(1 - p);
  }
  want /= static_cast<double>(y.size());
  Workspace<double> ws;
  std::vector<double> grad(m.num_parameters(), 0.0);
  const float almost_one = std::nextafter(1.0f, 0.0f);
  EXPECT_NEAR(loss_and_gradient(m, in, y, LossOptions{}, ws, grad, TrainingNoise{77, 0.0f, almost_one, almost_one}),
      want, 1e-12);
  // Context dropout of the whole v* (this seed drops it) with input dropout does the same.
  std::vector<double> g2(m.num_parameters(), 0.0);
  for (std::uint64_t seed = 1;; ++seed) {
    TrainingNoise n{seed, 0.0f, 0.0f, almost_one, 0.5f};
    std::vector<double> probe(m.num_parameters(), 0.0);
    const double l = loss_and_gradient(m, in, y, LossOptions{}, ws, probe, n);
    if (std::abs(l - want) < 1e-12) break;  // v* dropped for this seed
    ASSERT_LT(seed, 64u) << "context dropout 0.5 never dropped v* in 64 seeds";
  }
}

TEST(Dropout, RejectsBadRates) {
  const ModelConfig cfg = csg::test::gradient_config(false, TargetFlow::into_target, 0);
  Model m(cfg);
  const GraphInput in = random_graph_input(cfg, RandomGraphOptions{}, 3);
  const auto y = csg::test::random_labels(in.num_nodes(), 8);
  Workspace<float> ws;
  std::vector<float> grad(m.num_parameters());
  try {
    loss_and_gradient(m, in, y, LossOptions{}, ws, grad, TrainingNoise{1, 1.0f, 0.0f});
    FAIL() << "no error";
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.field(), "attention_dropout");
  }
  EXPECT_THROW(loss_and_gradient(m, in, y, LossOptions{}, ws, grad, TrainingNoise{1, 0.0f, std::nanf("")}), csg::Error);
  EXPECT_THROW(
      loss_and_gradient(m, in, y, LossOptions{}, ws, grad, TrainingNoise{1, 0.0f, 0.0f, 0.0f, 1.0f}), csg::Error);
  EXPECT_THROW(loss_and_gradient(m, in, y, LossOptions{-1.0}, ws, grad), csg::Error);
}

/// A learnable task: node i is linked iff its first feature is positive and the target's
/// second feature is positive, or its first feature is negative and the target's is negative.
std::vector<TrainingExample> learnable(const ModelConfig& cfg, int count, int N, std::uint64_t seed) {
  std::vector<TrainingExample> out;
  for (int k = 0; k < count; ++k) {
    RandomGraphOptions o;
    o.num_nodes = N;
    o.isolated_node = false;
    TrainingExample ex;
    ex.input = random_graph_input(cfg, o, seed + static_cast<std::uint64_t>(k));
    const bool t = ex.input.target_features(1) > 0;
    for (int i = 0; i < N; ++i) ex.labels.push_back((ex.input.node_features(i, 0) > 0) == t ? 1.0f : 0.0f);
    ex.name = "g" + std::to_string(k);
    out.push_back(std::move(ex));
  }
  return out;
}

TEST(Trainer, LearnsALearnableTask) {
  const ModelConfig cfg = csg::test::gradient_config(false, TargetFlow::into_target, 1);
  Model m(cfg);
  m.init_random(3);
  const auto tr = learnable(cfg, 96, 10, 100), va = learnable(cfg, 16, 10, 900);
  const SetFigures before = evaluate_set(m, va, LossOptions{});
  TrainOptions o;
  o.epochs = 60;
  o.batch_size = 8;
  o.lr = 1e-2;
  o.schedule = Schedule::constant;
  o.pos_weight = 1.0f;
  o.patience = 0;
  o.attention_dropout = 0.05f;
  o.feature_dropout = 0.05f;
  o.calibrate = false;
  const TrainResult r = train(m, tr, va, o);
  ASSERT_EQ(r.history.size(), 60u);
  EXPECT_LT(r.history.back().train_loss, 0.5 * r.history.front().train_loss);
  const SetFigures after = evaluate_set(m, va, LossOptions{});
  EXPECT_LT(after.loss, 0.6 * before.loss) << "before " << before.loss << " after " << after.loss;
  // About half the nodes are linked: predicting every link gives F1 ~ 0.67.
  EXPECT_GT(after.links.f1.mean(), 0.85) << "recall " << after.links.recall.mean();
  EXPECT_GT(after.links.top1.mean(), 0.9);
  EXPECT_EQ(after.links.graphs, 16u);
  // The per-epoch records carry the training-set figures too, and learning shows there.
  EXPECT_GT(r.history.back().train.links.top1.mean(), r.history.front().train.links.top1.mean() - 1e-9);
  EXPECT_GT(r.history.back().graphs_per_second, 0.0);
  EXPECT_GT(r.history.front().grad_norm, 0.0);
}

TEST(Trainer, SameSeedSameModelForOneAndTwoThreads) {
  const ModelConfig cfg = csg::test::gradient_config(true, TargetFlow::both_ways, 1);
  const auto tr = learnable(cfg, 20, 9, 5), va = learnable(cfg, 6, 9, 50);
  auto run = [&](int threads) {
    Model m(cfg);
    m.init_random(11);
    TrainOptions o;
    o.epochs = 3;
    o.batch_size = 6;
    o.threads = threads;
    o.seed = 99;
    o.patience = 0;
    o.attention_dropout = 0.2f;
    o.feature_dropout = 0.2f;
    o.context_dropout = 0.3f;
    o.ema = 0.9;
    o.weight_decay = 0.01;
    o.listwise_weight = 0.5;
    const TrainResult r = train(m, tr, va, o);
    return std::make_pair(std::vector<float>(m.parameters().begin(), m.parameters().end()), r.history.back().val.loss);
  };
  const auto a = run(1), b = run(2);
  ASSERT_EQ(a.first.size(), b.first.size());
  for (std::size_t i = 0; i < a.first.size(); ++i) ASSERT_EQ(a.first[i], b.first[i]) << "parameter " << i;
  EXPECT_EQ(a.second, b.second);
  Model m0(cfg);
  m0.init_random(11);
  EXPECT_NE(std::vector<float>(m0.parameters().begin(), m0.parameters().end()), a.first) << "nothing trained";
}

// A batch whose graphs all weigh 0 takes no step, and its gradient buffers must not carry into
// the next batch: training on {a weight-0 graph, A} (batches of one) ends where training on {A}
// alone does, bit for bit (no dropout, constant rate, so nothing else depends on the order).
TEST(Trainer, AWeightZeroBatchLeavesNoGradientBehind) {
  const ModelConfig cfg = csg::test::gradient_config(true, TargetFlow::both_ways, 1);
  auto ex = learnable(cfg, 2, 9, 21);
  ex[0].weight = 0.0f;
  auto run = [&](const std::vector<TrainingExample>& set, int threads) {
    Model m(cfg);
    m.init_random(4);
    TrainOptions o;
    o.epochs = 4;
    o.batch_size = 1;
    o.threads = threads;
    o.lr = 1e-2;
    o.schedule = Schedule::constant;
    o.pos_weight = 1.0f;
    o.patience = 0;
    o.calibrate = false;
    train(m, set, {}, o);
    return std::vector<float>(m.parameters().begin(), m.parameters().end());
  };
  const auto alone = run({ex[1]}, 1);
  for (int threads : {1, 2}) {
    const auto both = run(ex, threads);
    ASSERT_EQ(both.size(), alone.size());
    for (std::size_t i = 0; i < both.size(); ++i)
      ASSERT_EQ(both[i], alone[i]) << "parameter " << i << ", threads " << threads;
  }
  Model m0(cfg);
  m0.init_random(4);
  EXPECT_NE(std::vector<float>(m0.parameters().begin(), m0.parameters().end()), alone) << "nothing trained";
}

TEST(Trainer, EarlyStoppingRestoresTheBestEpoch) {
  // Validation labels are the opposite of the training rule, so validation loss rises as the
  // model learns: the best epoch is early and training stops `patience` epochs later.
  const ModelConfig cfg = csg::test::gradient_config(false, TargetFlow::into_target, 0);
  Model m(cfg);
  m.init_random(8);
  const auto tr = learnable(cfg, 24, 8, 300);
  auto va = learnable(cfg, 8, 8, 700);
  for (auto& ex : va)
    for (auto& y : ex.labels) y = 1.0f - y;
  TrainOptions o;
  o.epochs = 50;
  o.batch_size = 8;
  o.lr = 1e-2;
  o.pos_weight = 1.0f;
  o.patience = 3;
  o.select = "loss";
  o.schedule = Schedule::constant;
  o.calibrate = false;
  int calls = 0;
  o.progress = [&](const TrainProgress& p) {
    ++calls;
    EXPECT_EQ(p.record->epoch, calls);
    EXPECT_EQ(p.max_epochs, 50);
  };
  const TrainResult r = train(m, tr, va, o);
  ASSERT_TRUE(r.stopped_early);
  ASSERT_EQ(static_cast<int>(r.history.size()), r.best_epoch + 3);
  EXPECT_EQ(calls, static_cast<int>(r.history.size()));
  std::size_t argmin = 0;
  for (std::size_t e = 0; e < r.history.size(); ++e)
    if (r.history[e].val.loss < r.history[argmin].val.loss) argmin = e;
  EXPECT_EQ(r.best_epoch, static_cast<int>(argmin) + 1);
  // The model now holds the best epoch's parameters: re-evaluating gives its recorded figures.
  const SetFigures now = evaluate_set(m, va, LossOptions{r.pos_weight});
  EXPECT_DOUBLE_EQ(now.loss, r.history[argmin].val.loss);
  EXPECT_DOUBLE_EQ(now.links.f1.mean(), r.best.links.f1.mean());
  EXPECT_LT(now.loss, r.history.back().val.loss);
}

TEST(Trainer, MetricsOfAConstantModel) {
  // All parameters 0 except the output bias ln 3: every p_i = 0.75, every link predicted.
  const ModelConfig cfg = csg::test::gradient_config(false, TargetFlow::into_target, 0);
  Model m(cfg);
  m.parameters()[m.find_tensor("head.lin2.bias")->offset] = std::log(3.0f);
  auto make = [&](std::vector<float> y) {
    RandomGraphOptions o;
    o.num_nodes = static_cast<int>(y.size());
    TrainingExample ex{random_graph_input(cfg, o, y.size()), std::move(y), "", "", 1.0f};
    return ex;
  };
  const std::vector<TrainingExample> ex = {make({1, 0, 0, 0}), make({1, 1}), make({0, 0, 0})};
  const SetFigures f = evaluate_set(m, ex, LossOptions{}, 2);
  const auto& r = f.links;
  EXPECT_EQ(r.graphs, 3u);
  EXPECT_EQ(r.graphs_without_positives, 1u);
  EXPECT_NEAR(r.recall.mean(), 1.0, 1e-12);
  EXPECT_NEAR(r.precision.mean(), (0.25 + 1.0) / 2, 1e-12);
  EXPECT_NEAR(r.f1.mean(), (0.4 + 1.0) / 2, 1e-12);
  // Constant scores: top-1 is the chance of drawing a link, 1/4 and 1; AUROC ½ where defined.
  EXPECT_NEAR(r.top1.mean(), (0.25 + 1.0) / 2, 1e-12);
  EXPECT_NEAR(r.auroc.mean(), 0.5, 1e-12);
  EXPECT_EQ(r.auroc.count, 1u);
  // Brier over the 9 items: 3 links at (0.25)², 6 non-links at (0.75)².
  EXPECT_NEAR(r.calibration.brier(), (3 * 0.0625 + 6 * 0.5625) / 9, 1e-6);
  EXPECT_NEAR(r.calibration.ece(), std::abs(0.75 - 3.0 / 9), 1e-6);
  const double l1 = std::log(4.0 / 3.0), l0 = std::log(4.0);
  EXPECT_NEAR(f.loss, ((l1 + 3 * l0) / 4 + l1 + l0) / 3, 1e-6);
  // Auto weight: 6 negatives / 3 positives -> sqrt(2).
  EXPECT_NEAR(auto_pos_weight(ex), std::sqrt(2.0f), 1e-6);
}

TEST(Trainer, RejectsBadInputBeforeTraining) {
  const ModelConfig cfg = csg::test::gradient_config(false, TargetFlow::into_target, 0);
  Model m(cfg);
  auto tr = learnable(cfg, 3, 5, 1);
  auto field_of = [&](const std::vector<TrainingExample>& t, const TrainOptions& o) -> std::string {
    try {
      train(m, t, {}, o);
    } catch (const csg::Error& e) {
      return e.field();
    }
    return "(no error)";
  };
  TrainOptions o;
  o.batch_size = 0;
  EXPECT_EQ(field_of(tr, o), "batch_size");
  o = TrainOptions{};
  o.threads = -1;
  EXPECT_EQ(field_of(tr, o), "threads");
  o = TrainOptions{};
  o.feature_dropout = 1.0f;
  EXPECT_EQ(field_of(tr, o), "feature_dropout");
  o = TrainOptions{};
  o.select = "precision@7";
  EXPECT_EQ(field_of(tr, o), "select");
  o = TrainOptions{};
  o.ema = 1.0;
  EXPECT_EQ(field_of(tr, o), "ema");
  o = TrainOptions{};
  o.bce_weight = 0.0;
  EXPECT_EQ(field_of(tr, o), "bce_weight");
  tr[0].weight = -1.0f;
  EXPECT_EQ(field_of(tr, TrainOptions{}), "train[0].weight");
  tr[0].weight = 1.0f;
  tr[1].labels.pop_back();
  EXPECT_EQ(field_of(tr, TrainOptions{}), "train[1].labels");
  tr[1].labels.push_back(2.0f);
  EXPECT_EQ(field_of(tr, TrainOptions{}), "train[1].labels[4]");
  tr[1].labels.back() = 0.0f;
  tr[2].input.edge_dst[0] = 99;
  EXPECT_EQ(field_of(tr, TrainOptions{}), "train[2].input.edge_dst[0]");
  tr[2].input.edge_dst[0] = tr[2].input.edge_src[0] == 0 ? 1 : 0;
  EXPECT_EQ(field_of(tr, TrainOptions{}), "(no error)");
  // The blurred target that category / prior dropout swaps in is checked before training too.
  tr[0].blurred = target_input(tr[0].input);
  tr[0].blurred->features(0) = std::nanf("");
  EXPECT_EQ(field_of(tr, TrainOptions{}), "train[0].blurred.features");
  tr[0].blurred->features = Eigen::RowVectorXf::Zero(cfg.node_features + 1);
  EXPECT_EQ(field_of(tr, TrainOptions{}), "train[0].blurred.features");
  tr[0].blurred = target_input(tr[0].input);
  tr[0].blurred->pair_priors = Eigen::MatrixXf::Zero(tr[0].input.pair_priors.rows() + 1, 1);
  EXPECT_EQ(field_of(tr, TrainOptions{}), "train[0].blurred.pair_priors");
  tr[0].blurred.reset();
  EXPECT_EQ(field_of({}, TrainOptions{}), "train");
}

TEST(Trainer, ProgressPrinterWritesOneLine) {
  EpochRecord rec;
  rec.epoch = 3;
  rec.lr = 1e-3;
  rec.train.loss = 0.5;
  rec.val.links.graphs = 4;
  rec.val.links.f1.add(0.625);
  rec.improved = true;
  TrainProgress p;
  p.record = &rec;
  p.max_epochs = 60;
  p.elapsed_s = 12.0;
  p.remaining_s = 245.0;
  ::testing::internal::CaptureStderr();
  print_progress(p);
  const std::string s = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(s.find("epoch   3/60"), std::string::npos) << s;
  EXPECT_NE(s.find("F1 0.625 *"), std::string::npos) << s;
  EXPECT_NE(s.find("4m05s left"), std::string::npos) << s;
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 1);
  // The JSON Lines record of the same epoch.
  const auto j = rec.to_json();
  EXPECT_EQ(j["epoch"], 3);
  EXPECT_DOUBLE_EQ(j["val"]["f1"].get<double>(), 0.625);
  EXPECT_TRUE(j["val"]["top1"].is_null());
}

/// `count` random graphs with `nodes(k)` items each, labelled with p = σ(0.5·z + shift(N)) from
/// the model's own logits z (N = the graph's item count).
std::vector<TrainingExample> labelled_by_map(const Model& m, int count, std::uint64_t seed,
    const std::function<int(int)>& nodes, const std::function<double(double)>& shift) {
  std::mt19937_64 rng(seed);
  std::vector<TrainingExample> ex;
  Workspace<float> ws;
  for (int k = 0; k < count; ++k) {
    RandomGraphOptions o;
    o.num_nodes = nodes(k);
    o.scale = 3.0f;
    TrainingExample e;
    e.input = random_graph_input(m.config(), o, seed * 1000 + static_cast<std::uint64_t>(k));
    m.forward(e.input, ws);
    const auto z = m.last_logits(ws);
    const double b = shift(static_cast<double>(z.size()));
    for (const float zi : z) {
      const double p = 1 / (1 + std::exp(-(0.5 * zi + b)));
      e.labels.push_back(static_cast<double>(rng() >> 11) * 0x1.0p-53 < p ? 1.0f : 0.0f);
    }
    ex.push_back(std::move(e));
  }
  return ex;
}

TEST(Trainer, CalibrationFitRecoversAKnownScaling) {
  // Labels drawn with p = σ(0.5·z − 1) from a model's own logits z: the fit must find the map.
  Model m(csg::test::gradient_config(false, TargetFlow::into_target, 0));
  m.init_random(17);
  const auto ex = labelled_by_map(
      m, 400, 1, [](int) { return 12; }, [](double) { return -1.0; });
  const Calibration c = fit_calibration(m, ex, 2);
  EXPECT_NEAR(c.scale, 0.5, 0.1);
  EXPECT_NEAR(c.bias, -1.0, 0.15);
  EXPECT_EQ(c.log_items, 0.0);  // one graph size: the ln N term is not identifiable and stays off
}

TEST(Trainer, CalibrationFitRecoversTheItemCountTerm) {
  // Graphs of 6 to 60 items, labels drawn with p = σ(0.5·z + 1 − 0.8·ln N).
  Model m(csg::test::gradient_config(false, TargetFlow::into_target, 0));
  m.init_random(17);
  const auto ex = labelled_by_map(
      m, 3000, 5, [](int k) { return 6 + (k % 10) * 6; }, [](double n) { return 1.0 - 0.8 * std::log(n); });
  Workspace<float> ws;
  const Calibration c = fit_calibration(m, ex, 2);
  EXPECT_NEAR(c.scale, 0.5, 0.1);
  EXPECT_NEAR(c.log_items, -0.8, 0.2) << "bias " << c.bias;
  // bias and log_items are correlated estimates: check the shift they give at both ends of the sizes.
  for (const double n : {6.0, 60.0}) EXPECT_NEAR(c.bias + c.log_items * std::log(n), 1.0 - 0.8 * std::log(n), 0.2) << n;
  // The fitted map is what forward() applies: p = σ(scale·z + bias + log_items·ln N).
  m.set_calibration(c);
  const auto p = m.forward(ex[7].input, ws);
  const auto z = m.last_logits(ws);
  const double n = static_cast<double>(z.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_NEAR(p[i], 1 / (1 + std::exp(-(c.scale * z[i] + c.bias + c.log_items * std::log(n)))), 1e-6);
}

// With known movable nodes the N of ln N is the number of scored items, in every forward path.
TEST(Trainer, CalibrationCountsTheScoredItems) {
  const ModelConfig cfg = csg::test::gradient_config(false, TargetFlow::into_target, 0);
  Model m(cfg);
  m.init_random(5);
  m.set_calibration({0.9, 0.2, -0.7});
  RandomGraphOptions o;
  o.num_nodes = 12;
  GraphInput in = random_graph_input(cfg, o, 3);
  in.scored = 8;
  Workspace<float> ws;
  const auto p = m.forward(in, ws);
  const std::vector<float> pf(p.begin(), p.end());
  const auto z = m.last_logits(ws);
  ASSERT_EQ(pf.size(), 12u);
  for (std::size_t i = 0; i < pf.size(); ++i)
    EXPECT_NEAR(pf[i], 1 / (1 + std::exp(-(0.9 * z[i] + 0.2 - 0.7 * std::log(8.0)))), 1e-6) << i;
  SceneCache<float> cache;
  m.prepare_scene(in, cache);
  const auto pt = m.forward_target(cache, target_input(in), ws);
  for (std::size_t i = 0; i < pf.size(); ++i) EXPECT_NEAR(pt[i], pf[i], 1e-5) << i;
  const TargetInput t = target_input(in);
  const auto pm = m.forward_many(in, std::span<const TargetInput>(&t, 1), ws);
  for (std::size_t i = 0; i < pf.size(); ++i) EXPECT_NEAR(pm[i], pf[i], 1e-5) << i;
  in.scored = 13;
  EXPECT_THROW(m.forward(in, ws), csg::Error);
}

}  // namespace
