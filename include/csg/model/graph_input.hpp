#pragma once
/// @file model/graph_input.hpp
/// The plain input of one CSG-TL query (paper Eq. 2): the scene's nodes, the target node, the
/// scene's edges and the edge-feature table. The model does not know about scenes; the feature
/// builder fills this struct from a scene graph and the knowledge base.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace csg::model {

/// One CSG-TL query: N scene nodes + one target node (index N in the model's internal graph).
///
/// The target is linked to every scene node (method.md §2). The features of a target–node pair
/// come from category-pair knowledge only (`target_edge_feature`); they carry no numeric
/// attributes, so nothing the model sees depends on where the target really is.
struct GraphInput {
  Eigen::MatrixXf node_features;                   ///< N x F (rows: [x_cat, x_loc, x_usage])
  Eigen::RowVectorXf target_features;              ///< 1 x F
  std::vector<std::int32_t> edge_src, edge_dst;    ///< E directed scene edges (no self-loops)
  Eigen::MatrixXf edge_table;                      ///< U x D_text (rows: [e_geo, e_fun])
  std::vector<std::int32_t> edge_feature;          ///< E: row of edge_table for scene edge k
  std::vector<std::int32_t> target_edge_feature;   ///< N: row of edge_table for pair (target, i)
  Eigen::MatrixXf edge_numeric;                    ///< E x G numeric attributes (G may be 0)

  /// Number of scene nodes N.
  int num_nodes() const noexcept { return static_cast<int>(node_features.rows()); }
  /// Number of directed scene edges E.
  int num_edges() const noexcept { return static_cast<int>(edge_src.size()); }
};

}  // namespace csg::model
