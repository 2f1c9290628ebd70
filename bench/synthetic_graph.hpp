#pragma once
// Synthetic CSG-TL queries whose scene graphs have the in-degree distribution of the real Eq. 1
// graphs (measured by csg_bench_degrees on the iTHOR and ProcTHOR scenes), at any size N, for
// the model benchmarks and the PyTorch comparison.
//
// Nodes are scattered uniformly over a square at a fixed density, each gets a target degree
// drawn from a shifted negative binomial with the measured mean and spread, and edges join
// spatially nearest nodes that still have free degree. That keeps the locality of real graphs
// (neighbours of a node are close to each other) and gives every node at least one edge, as
// Eq. 1's nearest-item fallback does.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "csg/model/graph_input.hpp"
#include "csg/model/model.hpp"

namespace csg::bench {

/// In-degree profile of a family of scene graphs.
struct DegreeProfile {
  double mean = 0;  ///< mean in-degree (= mean out-degree; edges are stored both ways)
  double sd = 0;    ///< standard deviation of the in-degree
  int max = 0;      ///< largest in-degree drawn
};

/// Measured with `csg_bench_degrees` (Eq. 1 graphs, d_thre = 1 m, centre-3d, nearest fallback)
/// on the 120 iTHOR rooms (N = 15..64, mean 30.5) and the 27 ProcTHOR houses (N = 13..51).
inline constexpr DegreeProfile kIthorProfile{5.06, 4.01, 23};
inline constexpr DegreeProfile kProcthorProfile{1.75, 1.04, 6};
/// The benchmarks' default: iTHOR, the denser (more expensive) of the two.
inline constexpr DegreeProfile kRealProfile = kIthorProfile;

/// Undirected edge list (i < j) of a synthetic graph with N nodes and the given profile.
inline std::vector<std::pair<int, int>> synthetic_edges(int N, const DegreeProfile& p, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Degree - 1 ~ negative binomial with mean m = mean - 1 and variance sd^2, drawn as a
  // gamma-Poisson mixture (shape r = m^2 / (sd^2 - m) need not be an integer).
  const double m = std::max(p.mean - 1.0, 1e-3), var = std::max(p.sd * p.sd, m * 1.05);
  std::gamma_distribution<double> rate(m * m / (var - m), (var - m) / m);
  std::vector<int> want(static_cast<std::size_t>(N));
  for (int& d : want) {
    std::poisson_distribution<int> extra(std::max(rate(rng), 1e-9));
    d = std::min(1 + extra(rng), std::min(p.max, N - 1));
  }
  std::vector<double> x(static_cast<std::size_t>(N)), y(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i) x[static_cast<std::size_t>(i)] = u(rng), y[static_cast<std::size_t>(i)] = u(rng);
  // Visit nodes in a spatial (row-major cell) order so that close nodes get close indices, as
  // scene files list objects room by room.
  const int cells = std::max(1, static_cast<int>(std::sqrt(N / 4.0)));
  std::vector<int> order(static_cast<std::size_t>(N));
  std::iota(order.begin(), order.end(), 0);
  auto cell = [&](int i) {
    const int cx = std::min(cells - 1, static_cast<int>(x[static_cast<std::size_t>(i)] * cells));
    const int cy = std::min(cells - 1, static_cast<int>(y[static_cast<std::size_t>(i)] * cells));
    return cy * cells + ((cy % 2) ? cells - 1 - cx : cx);
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cell(a) < cell(b); });
  std::vector<double> xs(x), ys(y);
  for (int k = 0; k < N; ++k)
    xs[static_cast<std::size_t>(k)] = x[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])],
    ys[static_cast<std::size_t>(k)] = y[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
  std::vector<int> have(static_cast<std::size_t>(N), 0);
  std::set<std::pair<int, int>> edges;
  std::vector<std::pair<double, int>> cand;
  // Candidate neighbours: a window of nearby indices is enough with the spatial order (and keeps
  // generation O(N * window) for N = 5000).
  const int window = std::min(N - 1, 160);
  for (int i = 0; i < N; ++i) {
    const auto si = static_cast<std::size_t>(i);
    if (have[si] >= want[si] && have[si] > 0) continue;
    cand.clear();
    for (int j = std::max(0, i - window); j <= std::min(N - 1, i + window); ++j) {
      if (j == i) continue;
      const double dx = xs[si] - xs[static_cast<std::size_t>(j)], dy = ys[si] - ys[static_cast<std::size_t>(j)];
      cand.emplace_back(dx * dx + dy * dy, j);
    }
    std::sort(cand.begin(), cand.end());
    bool first = true;
    for (const auto& [d2, j] : cand) {
      if (have[si] >= want[si]) break;
      const auto sj = static_cast<std::size_t>(j);
      const auto e = std::minmax(i, j);
      if (edges.count({e.first, e.second})) continue;
      // the nearest node is always acceptable for a node without edges (Eq. 1 clause 3)
      if (have[sj] >= want[sj] && !(first && have[si] == 0)) continue;
      first = false;
      edges.insert({e.first, e.second});
      ++have[si];
      ++have[sj];
    }
    if (have[si] == 0 && !cand.empty()) {
      const int j = cand.front().second;
      const auto e = std::minmax(i, j);
      edges.insert({e.first, e.second});
      ++have[si];
      ++have[static_cast<std::size_t>(j)];
    }
  }
  return {edges.begin(), edges.end()};
}

/// A full query of N scene nodes: features uniform in ±1, categories drawn from
/// K = clamp(N / 3, 4, 150) with one edge-table row per distinct (source category, destination
/// category) pair on the scene edges and per (target category, node category) pair, as the
/// feature builder makes them.
inline model::GraphInput synthetic_query(
    const model::ModelConfig& c, int N, const DegreeProfile& p, std::uint64_t seed) {
  model::GraphInput in;
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const int K = std::clamp(N / 3, 4, 150);
  std::uniform_int_distribution<int> cat(0, K - 1);
  std::vector<int> category(static_cast<std::size_t>(N));
  for (int& k : category) k = cat(rng);
  const int target_cat = K;  // movable categories are disjoint from stationary ones
  in.node_features = Eigen::MatrixXf::NullaryExpr(N, c.node_features, [&] { return u(rng); });
  in.target_features = Eigen::RowVectorXf::NullaryExpr(c.node_features, [&] { return u(rng); });
  std::map<std::pair<int, int>, int> rows;
  auto row = [&](int a, int b) {
    return rows.emplace(std::make_pair(a, b), static_cast<int>(rows.size())).first->second;
  };
  for (const auto& [i, j] : synthetic_edges(N, p, seed)) {
    for (const auto& [s, d] : {std::make_pair(i, j), std::make_pair(j, i)}) {
      in.edge_src.push_back(s);
      in.edge_dst.push_back(d);
      in.edge_feature.push_back(row(category[static_cast<std::size_t>(s)], category[static_cast<std::size_t>(d)]));
    }
  }
  for (int i = 0; i < N; ++i) in.target_edge_feature.push_back(row(target_cat, category[static_cast<std::size_t>(i)]));
  in.edge_table = Eigen::MatrixXf::NullaryExpr(
      static_cast<Eigen::Index>(rows.size()), c.edge_text_features, [&] { return u(rng); });
  in.edge_numeric = Eigen::MatrixXf::NullaryExpr(
      c.edge_numeric_features > 0 ? in.num_edges() : 0, c.edge_numeric_features, [&] { return u(rng); });
  return in;
}

/// The widths the benchmarks use: F = 300 (three 100-d text vectors), D_text = 200 (two 100-d
/// vectors), G = 4 numeric edge attributes, the default layer sizes (GAT 4 x 32 twice, TC 4 x 32,
/// MLP 64).
inline model::ModelConfig bench_config(model::TargetFlow flow = model::TargetFlow::into_target) {
  model::ModelConfig c;
  c.node_features = 300;
  c.edge_text_features = 200;
  c.edge_numeric_features = 4;
  c.flow = flow;
  return c;
}

/// Floating-point operations of one forward() (a multiply-add counts 2), from the layer shapes.
struct FlopCount {
  double dense = 0;   ///< the dense products (node and edge-table projections, link-head node half)
  double sparse = 0;  ///< per-edge attention and aggregation, per-node head tail
  double total() const noexcept { return dense + sparse; }
};

/// `N` scene nodes, `E` directed scene edges, `U` edge-table rows; flow as in `c`.
inline FlopCount flops(const model::ModelConfig& c, double N, double E, double U) {
  const double n = N + 1;                                                      // + target
  const double Et = E + N + (c.flow == model::TargetFlow::both_ways ? N : 0);  // TC edges
  const double Eg = Et + n;                                                    // + self-loops
  // F: the first layer's input width (node features, attributes and node-input priors).
  const double F = c.input_width(), G1 = c.gat_width(), H = c.gat_heads, T = c.tc_width(), Ht = c.tc_heads;
  const double Dt = c.edge_text_features, G = c.edge_numeric_features, M = c.mlp_hidden, D = c.fused_width();
  FlopCount f;
  // GATConv: h = W x; attention scores a_s.h, a_d.h; softmax (~5 per edge and head); alpha * h_j.
  f.dense += 2 * n * F * G1 + 2 * n * G1 * G1;
  f.sparse += 2 * (4 * n * G1 + 5 * Eg * H + 2 * Eg * G1);
  // TransformerConv: q, k, v, skip; edge projections per table row and per numeric edge.
  f.dense += 4 * 2 * n * G1 * T + 2 * U * Dt * T;
  f.sparse += 2 * E * G * T;
  // score q.(k + e_text + e_num) and message alpha (v + e_text + e_num), softmax per head.
  f.sparse += Et * (3 * T + 3 * T) + E * (2 * T + 2 * T) * (G > 0 ? 1 : 0) + 5 * Et * Ht + 2 * n * T;
  if (c.beta) f.sparse += n * (2 * 3 * T + 4 * T);
  // Link head: node half W1[:, D:] v̂_i for every node, target half once, then hidden + output.
  f.dense += 2 * N * D * M;
  f.sparse += 2 * D * M + N * (2 * M + 2 * M);
  // Bilinear head term (rank R): item and target projections, then one dot per item.
  if (c.bilinear_rank > 0) {
    f.dense += 2 * N * D * c.bilinear_rank;
    f.sparse += 2 * D * c.bilinear_rank + 2 * N * c.bilinear_rank;
  }
  return f;
}

}  // namespace csg::bench
