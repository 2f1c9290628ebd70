#pragma once
// The tiny architecture and label pattern shared by the gradient checks (test_backward.cpp) and the
// dropout / training tests (test_trainer.cpp): small enough for finite differences in double.

#include <cstdint>
#include <random>
#include <vector>

#include "csg/model/model.hpp"

namespace csg::test {

inline model::ModelConfig gradient_config(bool beta, model::TargetFlow flow, int G) {
  model::ModelConfig c;
  c.node_features = 5;
  c.edge_text_features = 4;
  c.edge_numeric_features = G;
  c.gat_heads = 2;
  c.gat_channels = 3;
  c.tc_heads = 2;
  c.tc_channels = 3;
  c.mlp_hidden = 6;
  c.beta = beta;
  c.flow = flow;
  return c;
}

/// About one label in three is 1, node 0 always (so every graph has a positive).
inline std::vector<float> random_labels(int N, std::uint64_t seed) {
  std::mt19937_64 r(seed);
  std::vector<float> y(static_cast<std::size_t>(N));
  for (auto& v : y) v = (r() % 3 == 0) ? 1.0f : 0.0f;
  y[0] = 1.0f;
  return y;
}

}  // namespace csg::test
