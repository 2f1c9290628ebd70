#pragma once
/// @file model/graph_input.hpp
/// The plain input of one CSG-TL query (paper Eq. 2): the scene's nodes, the target node, the
/// scene's edges and the edge-feature table. The model does not know about scenes; the feature
/// builder fills this struct from a scene graph and the knowledge base (docs/method.md §3).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace csg::model {

/// One CSG-TL query: N scene nodes + one target node (index N in the model's internal graph).
///
/// The target is linked to every scene node (docs/method.md §2). The features of a target–node
/// pair come from category-pair knowledge and from statistics of the training scenes only
/// (`target_edge_feature`, `pair_priors`); nothing the model sees depends on where the target
/// really is.
struct GraphInput {
  Eigen::MatrixXf node_features;                  ///< N x F text part of each node: [x_cat, x_loc, x_usage]
  Eigen::RowVectorXf target_features;             ///< 1 x F
  Eigen::MatrixXf node_attributes;                ///< N x A map attributes of each item (A may be 0)
  Eigen::MatrixXf pair_priors;                    ///< N x P prior features of each (target, item) pair (P may be 0)
  std::vector<std::int32_t> edge_src, edge_dst;   ///< E directed scene edges (no self-loops)
  Eigen::MatrixXf edge_table;                     ///< U x D_text (rows: [e_geo, e_fun])
  std::vector<std::int32_t> edge_feature;         ///< E: row of edge_table for scene edge k
  std::vector<std::int32_t> target_edge_feature;  ///< N: row of edge_table for pair (target, i)
  Eigen::MatrixXf edge_numeric;                   ///< E x G numeric attributes (G may be 0)
  /// N room kinds of the items (index into csg::room_kinds(), -1 unknown): the feature builder's
  /// own record for the target's knowledge-match features; the model does not read it.
  std::vector<std::int16_t> node_room_kinds;
  /// The scored nodes: the first `scored` of the N (the stationary items); the rest are known
  /// movable objects, context that is never an answer (docs/method.md §1.1). -1: all N. Only the
  /// calibration's ln N term reads it (N = the number of scored items).
  int scored = -1;

  /// Number of scene nodes N.
  int num_nodes() const noexcept { return static_cast<int>(node_features.rows()); }
  /// Number of scored nodes (the stationary items).
  int num_scored() const noexcept { return scored < 0 ? num_nodes() : scored; }
  /// Number of directed scene edges E.
  int num_edges() const noexcept { return static_cast<int>(edge_src.size()); }
};

/// The target-specific part of a query, for a scene prepared once (BasicModel::prepare_scene).
struct TargetInput {
  Eigen::RowVectorXf features;             ///< 1 x F, as GraphInput::target_features
  std::vector<std::int32_t> edge_feature;  ///< N, as GraphInput::target_edge_feature
  Eigen::MatrixXf pair_priors;             ///< N x P, as GraphInput::pair_priors
};

/// The target part of a full query.
inline TargetInput target_input(const GraphInput& in) {
  return {in.target_features, in.target_edge_feature, in.pair_priors};
}

}  // namespace csg::model
