#pragma once
// Internal to the model component: the message-passing graph of one query as incoming-edge lists.

#include <cstdint>
#include <span>
#include <vector>

#include "csg/model/graph_input.hpp"
#include "csg/model/model.hpp"
#include "kernels.hpp"

namespace csg::model::detail {

/// Incoming-edge lists (CSR by destination) of the N scene nodes [+ the target, node N].
/// TransformerConv edges have no self-loops; GATConv lists are the same edges with one self-loop
/// first (PyG removes existing self-loops and adds one per node; scene edges have none).
struct Graph {
  Index n = 0;                              // nodes (N [+ 1])
  std::vector<std::int32_t> off;            // n+1: TransformerConv edges of node i are off[i]..off[i+1]-1
  std::vector<std::int32_t> src, row, num;  // per edge: source, edge_table row, edge_numeric row or -1
  std::vector<std::int32_t> pri;            // per edge: pair_priors row (the scene node) of a target link, or -1
  std::vector<std::int32_t> goff, gsrc;     // GATConv lists
};

/// Builds `g` for `in`; with_target adds node N and its links as `flow` says.
void build_graph(const GraphInput& in, bool with_target, TargetFlow flow, Graph& g);
/// The same with the target links' table rows taken from `target_edge_feature` (N entries).
void build_graph(const GraphInput& in, bool with_target, TargetFlow flow, Graph& g,
    std::span<const std::int32_t> target_edge_feature);

/// Appends `one` to `g` as a disjoint copy whose nodes start at `node_base` (= g.n before the
/// call) and whose target links read pair-prior rows from `prior_base` on; table and numeric
/// rows stay shared. Start from a Graph with n = 0 and empty lists.
void append_graph(const Graph& one, Index node_base, std::int32_t prior_base, Graph& g);

}  // namespace csg::model::detail
