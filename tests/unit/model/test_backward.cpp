// Backward pass: every parameter tensor (i.e. every layer) of the whole model against central
// finite differences in double precision, the loss against Eq. 4 computed from the
// probabilities, and Adam against its closed-form first step.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "csg/error.hpp"
#include "csg/model/gradients.hpp"
#include "csg/model/model.hpp"
#include "csg/model/weights_file.hpp"
#include "gradient_fixture.hpp"

using namespace csg::model;

namespace {

struct GradCase {
  bool beta;
  TargetFlow flow;
  int G;
  double pos_weight;
  // beyond the paper
  int attributes = 0, priors = 0;
  std::uint8_t prior_use = kPriorNone;
  int bilinear = 0, gat_layers = 2;
  double listwise = 0.0;
  int known = 0;  ///< trailing known movable nodes: in the graph, not in the loss
};

ModelConfig config_of(const GradCase& gc) {
  ModelConfig cfg = csg::test::gradient_config(gc.beta, gc.flow, gc.G);
  cfg.node_attributes = gc.attributes;
  cfg.pair_priors = gc.priors;
  cfg.prior_use = gc.prior_use;
  cfg.bilinear_rank = gc.bilinear;
  cfg.gat_layers = gc.gat_layers;
  return cfg;
}

class GradientCheck : public ::testing::TestWithParam<GradCase> {};

TEST_P(GradientCheck, EveryTensorMatchesFiniteDifferences) {
  const GradCase gc = GetParam();
  const ModelConfig cfg = config_of(gc);
  BasicModel<double> m(cfg);
  m.init_random(21);
  RandomGraphOptions o;
  o.num_nodes = 7;
  o.scale = 1.5f;
  GraphInput in = random_graph_input(cfg, o, 5);
  in.scored = 7 - gc.known;
  const auto y = csg::test::random_labels(7 - gc.known, 3);
  Workspace<double> ws;
  std::vector<double> grad(m.num_parameters(), 0.0);
  const LossOptions lo{gc.pos_weight, 1.0, gc.listwise};
  const double loss = loss_and_gradient(m, in, y, lo, ws, grad);
  // Eq. 4 from the probabilities (and the listwise term from a softmax of the logits),
  // independently of the logit-based formulas.
  const auto p = m.forward(in, ws);
  double want = 0;
  for (std::size_t i = 0; i < y.size(); ++i)
    want -= gc.pos_weight * y[i] * std::log(p[i]) + (1 - y[i]) * std::log(1 - p[i]);
  want /= static_cast<double>(y.size());
  if (gc.listwise > 0) {
    const auto z = m.last_logits(ws);
    double se = 0, ysum = 0, ce = 0;
    for (std::size_t i = 0; i < y.size(); ++i) se += std::exp(z[i]), ysum += y[i];
    for (std::size_t i = 0; i < y.size(); ++i) ce -= y[i] / ysum * std::log(std::exp(z[i]) / se);
    want += gc.listwise * ce;
  }
  EXPECT_NEAR(loss, want, 1e-12);

  auto params = m.parameters();
  auto loss_at = [&] {
    std::vector<double> scratch(m.num_parameters(), 0.0);
    return loss_and_gradient(m, in, y, lo, ws, scratch);
  };
  const double h = 1e-6;
  for (const auto& t : m.tensors()) {
    double worst = 0, scale = 0;
    const std::size_t step = std::max<std::size_t>(1, t.size() / 20);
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
    }
    EXPECT_LE(worst, 1e-8 + 1e-5 * scale) << t.name << " (max |fd| " << scale << ")";
    // A gradient that is identically zero would pass trivially, so every tensor must matter -
    // except the key bias: q_i . b_k is the same for all edges into i, and softmax ignores it.
    if (t.name != "tc.lin_key.bias") {
      EXPECT_GT(scale, 1e-9) << t.name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Model, GradientCheck,
    ::testing::Values(GradCase{false, TargetFlow::into_target, 0, 1.0}, GradCase{true, TargetFlow::into_target, 2, 2.5},
        GradCase{false, TargetFlow::both_ways, 2, 1.0}, GradCase{true, TargetFlow::both_ways, 0, 3.0},
        // every option beyond the paper, each prior use alone and all together
        GradCase{false, TargetFlow::both_ways, 2, 1.5, 3, 6, kPriorNodeInput},
        GradCase{false, TargetFlow::both_ways, 2, 1.5, 0, 6, kPriorTargetEdge},
        GradCase{true, TargetFlow::into_target, 2, 1.5, 0, 3, kPriorTargetEdge | kPriorHead},
        GradCase{false, TargetFlow::both_ways, 0, 1.0, 2, 6, kPriorLogit, 0, 2, 0.7},
        GradCase{true, TargetFlow::both_ways, 2, 2.0, 3, 6,
            kPriorNodeInput | kPriorTargetEdge | kPriorHead | kPriorLogit, 4, 2, 0.5},
        GradCase{false, TargetFlow::both_ways, 2, 1.0, 2, 0, kPriorNone, 3, 0, 0.0},
        GradCase{false, TargetFlow::into_target, 2, 1.0, 0, 0, kPriorNone, 0, 1, 1.0},
        GradCase{false, TargetFlow::both_ways, 2, 1.0, 1, 3, kPriorHead, 2, 3, 0.0},
        // three known movable nodes: their states shape the scored nodes' logits, and no loss term is theirs
        GradCase{true, TargetFlow::both_ways, 2, 1.5, 3, 6, kPriorNodeInput | kPriorHead | kPriorLogit, 4, 2, 0.5, 3}));

// The loss must not read a known node's logit: labels on the scored nodes only, and a loss that
// does not move when a known node's logit would.
TEST(Backward, KnownNodesTakeNoLossTerm) {
  const ModelConfig cfg = csg::test::gradient_config(false, TargetFlow::both_ways, 2);
  BasicModel<double> m(cfg);
  m.init_random(3);
  RandomGraphOptions o;
  o.num_nodes = 6;
  GraphInput in = random_graph_input(cfg, o, 9);
  in.scored = 4;
  Workspace<double> ws;
  std::vector<double> grad(m.num_parameters(), 0.0);
  const LossOptions lo{1.0, 1.0, 0.5};
  EXPECT_THROW(loss_and_gradient(m, in, csg::test::random_labels(6, 1), lo, ws, grad), csg::Error);
  const auto y = csg::test::random_labels(4, 1);
  const double loss = loss_and_gradient(m, in, y, lo, ws, grad);
  m.forward(in, ws);
  const auto z = m.last_logits(ws);
  ASSERT_EQ(z.size(), 6u);
  // Eq. 4 and the listwise term over the four scored logits, by hand.
  double bce = 0, se = 0, ysum = 0, ce = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const double p = 1 / (1 + std::exp(-z[i]));
    bce -= y[i] * std::log(p) + (1 - y[i]) * std::log(1 - p);
    se += std::exp(z[i]);
    ysum += y[i];
  }
  for (std::size_t i = 0; i < 4; ++i) ce -= y[i] / ysum * (z[i] - std::log(se));
  EXPECT_NEAR(loss, bce / 4 + 0.5 * ce, 1e-12);
}

TEST(Backward, GradientAccumulates) {
  const ModelConfig cfg = csg::test::gradient_config(false, TargetFlow::into_target, 0);
  BasicModel<double> m(cfg);
  m.init_random(2);
  RandomGraphOptions o;
  const GraphInput in = random_graph_input(cfg, o, 8);
  const auto y = csg::test::random_labels(in.num_nodes(), 1);
  Workspace<double> ws;
  std::vector<double> g1(m.num_parameters(), 0.0), g2(m.num_parameters(), 0.0);
  loss_and_gradient(m, in, y, LossOptions{}, ws, g1);
  loss_and_gradient(m, in, y, LossOptions{}, ws, g2);
  loss_and_gradient(m, in, y, LossOptions{}, ws, g2);
  for (std::size_t i = 0; i < g1.size(); ++i) ASSERT_NEAR(g2[i], 2 * g1[i], 1e-12);
  std::vector<double> wrong(3);
  EXPECT_THROW(loss_and_gradient(m, in, y, LossOptions{}, ws, std::span<double>(wrong)), csg::Error);
}

TEST(Adam, FirstStepIsLearningRateTimesSign) {
  Adam opt(3, 0.01);
  std::vector<float> p = {1.0f, -2.0f, 0.5f}, g = {0.3f, -4.0f, 0.0f};
  opt.step(p, g);
  // m̂ = g, v̂ = g², so the step is lr · g / (|g| + eps)
  EXPECT_NEAR(p[0], 1.0f - 0.01f, 1e-6);
  EXPECT_NEAR(p[1], -2.0f + 0.01f, 1e-6);
  EXPECT_EQ(p[2], 0.5f);
  EXPECT_EQ(opt.steps(), 1);
}

TEST(Training, ShortRunLowersTheLoss) {
  const ModelConfig cfg = csg::test::gradient_config(false, TargetFlow::into_target, 1);
  Model m(cfg);
  m.init_random(4);
  std::vector<GraphInput> graphs;
  std::vector<std::vector<float>> labels;
  for (int k = 0; k < 4; ++k) {
    RandomGraphOptions o;
    o.num_nodes = 10;
    graphs.push_back(random_graph_input(cfg, o, 40 + static_cast<std::uint64_t>(k)));
    labels.push_back(csg::test::random_labels(10, 9 + static_cast<std::uint64_t>(k)));
  }
  Workspace<float> ws;
  Adam opt(m.num_parameters(), 0.01);
  std::vector<float> grad(m.num_parameters());
  auto epoch = [&](bool update) {
    std::fill(grad.begin(), grad.end(), 0.0f);
    float total = 0;
    for (std::size_t k = 0; k < graphs.size(); ++k)
      total += loss_and_gradient(m, graphs[k], labels[k], LossOptions{}, ws, std::span<float>(grad));
    if (update) {
      for (auto& gi : grad) gi /= static_cast<float>(graphs.size());
      opt.step(m.parameters(), grad);
    }
    return total / static_cast<float>(graphs.size());
  };
  const float first = epoch(false);
  for (int it = 0; it < 60; ++it) epoch(true);
  const float last = epoch(false);
  EXPECT_LT(last, 0.5f * first) << "first " << first << " last " << last;
}

}  // namespace
