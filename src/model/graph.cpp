#include "graph.hpp"

namespace csg::model::detail {

void build_graph(const GraphInput& in, bool with_target, TargetFlow flow, Graph& g) {
  build_graph(in, with_target, flow, g, in.target_edge_feature);
}

void build_graph(const GraphInput& in, bool with_target, TargetFlow flow, Graph& g,
    std::span<const std::int32_t> target_edge_feature) {
  const std::size_t N = static_cast<std::size_t>(in.node_features.rows()), E = in.edge_src.size();
  const std::size_t n = N + (with_target ? 1 : 0);
  const bool back = with_target && flow == TargetFlow::both_ways;
  const std::size_t Et = E + (with_target ? N : 0) + (back ? N : 0);
  g.n = static_cast<Index>(n);
  g.off.assign(n + 1, 0);
  for (std::size_t k = 0; k < E; ++k) ++g.off[static_cast<std::size_t>(in.edge_dst[k]) + 1];
  if (with_target) g.off[N + 1] += static_cast<std::int32_t>(N);
  if (back)
    for (std::size_t i = 0; i < N; ++i) ++g.off[i + 1];
  for (std::size_t i = 0; i < n; ++i) g.off[i + 1] += g.off[i];
  g.src.resize(Et);
  g.row.resize(Et);
  g.num.resize(Et);
  g.pri.resize(Et);
  g.goff.resize(n + 1);
  // goff serves as the per-node write cursor first.
  for (std::size_t i = 0; i <= n; ++i) g.goff[i] = g.off[i];
  auto put = [&](std::size_t dst, std::int32_t s, std::int32_t r, std::int32_t num, std::int32_t pri) {
    const auto p = static_cast<std::size_t>(g.goff[dst]++);
    g.src[p] = s;
    g.row[p] = r;
    g.num[p] = num;
    g.pri[p] = pri;
  };
  for (std::size_t k = 0; k < E; ++k)
    put(static_cast<std::size_t>(in.edge_dst[k]), in.edge_src[k], in.edge_feature[k], static_cast<std::int32_t>(k), -1);
  const auto target = static_cast<std::int32_t>(N);
  if (with_target)
    for (std::size_t i = 0; i < N; ++i) {
      const auto ii = static_cast<std::int32_t>(i);
      put(N, ii, target_edge_feature[i], -1, ii);
    }
  if (back)
    for (std::size_t i = 0; i < N; ++i) {
      const auto ii = static_cast<std::int32_t>(i);
      put(i, target, target_edge_feature[i], -1, ii);
    }
  g.gsrc.resize(Et + n);
  for (std::size_t i = 0; i <= n; ++i) g.goff[i] = g.off[i] + static_cast<std::int32_t>(i);
  for (std::size_t i = 0; i < n; ++i) {
    auto p = static_cast<std::size_t>(g.goff[i]);
    g.gsrc[p++] = static_cast<std::int32_t>(i);
    for (auto k = g.off[i]; k < g.off[i + 1]; ++k) g.gsrc[p++] = g.src[static_cast<std::size_t>(k)];
  }
}

void append_graph(const Graph& one, Index node_base, std::int32_t prior_base, Graph& g) {
  const auto nb = static_cast<std::int32_t>(node_base);
  if (g.off.empty()) g.off.push_back(0);
  if (g.goff.empty()) g.goff.push_back(0);
  const std::int32_t eb = g.off.back(), gb = g.goff.back();
  for (Index i = 0; i < one.n; ++i) {
    g.off.push_back(eb + one.off[static_cast<std::size_t>(i) + 1]);
    g.goff.push_back(gb + one.goff[static_cast<std::size_t>(i) + 1]);
  }
  for (std::size_t k = 0; k < one.src.size(); ++k) {
    g.src.push_back(one.src[k] + nb);
    g.row.push_back(one.row[k]);
    g.num.push_back(one.num[k]);
    g.pri.push_back(one.pri[k] >= 0 ? one.pri[k] + prior_base : -1);
  }
  for (const auto s : one.gsrc) g.gsrc.push_back(s + nb);
  g.n += one.n;
}

}  // namespace csg::model::detail
