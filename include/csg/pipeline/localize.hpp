#pragma once
/// @file pipeline/localize.hpp
/// One CSG-TL → CSG-OS localization (paper Sec. IV-B): score the scene's items for a target,
/// turn the scores into the likelihood map and ranked regions (Eq. 5–7), pick the next goal.
/// csg::Localizer (csg/localizer.hpp) runs these steps with per-scene caches for a robot.

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "csg/edge_rule.hpp"
#include "csg/nav/grid.hpp"
#include "csg/nav/localize.hpp"
#include "csg/pipeline/scorer.hpp"
#include "csg/scene.hpp"

namespace csg {

/// Options of localize().
struct LocalizeOptions {
  EdgeRuleOptions edges;         ///< Eq. 1 options for the scene graph
  nav::GridOptions grid;         ///< occupancy grid
  nav::LocalizeParams params;    ///< Eq. 5–7 parameters (preset, r, threshold, fallback)
  std::size_t top_items = 0;     ///< items kept in the result (0 = all)
  std::size_t top_regions = 10;  ///< regions kept in the result (0 = all)
  /// A request that names rooms ("… in the living room") multiplies the likelihood of items outside
  /// every named room by this factor, when the scene has a room of a named type (1 = text only, as
  /// in the paper, where hints refine the location text alone).
  double room_hint_factor = 0.25;
};

/// The Eq. 5–7 hyperparameters a preset name gives for `scene`: "auto" is the AI2-THOR preset for
/// a scene of one room (or none) and ProcTHOR's multi-room preset for a house; any other name is
/// nav::preset_by_name's. Error(usage) naming `field` for an unknown name. The one rule of
/// csg-localize --preset and Python's Localizer.localize(preset=).
nav::Hyperparameters preset_for(std::string_view preset, const Scene& scene, const std::string& field = "preset");
/// True for "auto" and every name nav::preset_by_name knows.
bool is_preset_name(std::string_view preset);

/// Checks the options a caller sets before localizing: r of Eq. 5–6 in [0.05, 100] m (below a
/// grid cell or beyond a house it is a typo) and room_hint_factor in [0, 1]. Error(usage) naming
/// `radius_field` / `hint_field` (csg-localize: "--radius", "--room-hint-factor").
void check_localize_options(const LocalizeOptions& opts, const std::string& radius_field = "radius",
    const std::string& hint_field = "room_hint_factor");

/// A scene prepared once for many localizations: the scene (shared, so that the prepared scene
/// never outlives it), its Eq. 1 graph and its occupancy grid.
struct PreparedScene {
  std::shared_ptr<const Scene> scene;
  /// The CSG: the stationary items, then the scene's known movable objects (Object::known) as
  /// NodeType::known_movable nodes (build_graph_with_known). Scores, rankings and
  /// results cover the stationary nodes only.
  SceneGraph graph;
  nav::OccupancyGrid grid;
  /// graph.stationary_part(): the stationary items and the edges between them (equal to
  /// build_graph() of the scene).
  SceneGraph stationary;
  /// The graph `scorer` is given: `graph` if it reads_known_nodes(), else `stationary` (so that a
  /// model without a node-type input scores exactly as without known objects).
  const SceneGraph& scoring_graph(const ItemScorer& scorer) const noexcept {
    return scorer.reads_known_nodes() ? graph : stationary;
  }
  /// Builds `graph` and `stationary` again from `scene` (after the scene changed).
  void rebuild_graph(const EdgeRuleOptions& edges, const Limits& limits = {});
  /// Copies `scene`; builds the graph with `opts.edges` and the grid with `opts.grid`.
  static PreparedScene make(const Scene& scene, const LocalizeOptions& opts, const Limits& limits = {});
  /// Shares `scene`; the grid is given (a robot's own map, the search loop's grid).
  static PreparedScene make(std::shared_ptr<const Scene> scene, nav::OccupancyGrid grid, const LocalizeOptions& opts,
      const Limits& limits = {});
};

/// One item's score.
struct ScoredItem {
  std::size_t node = 0;  ///< index into the graph's nodes (always a stationary node)
  std::string id;
  std::string category;
  Vec3 position = Vec3::Zero();
  double likelihood = 0.0;
};

/// What a localization returns.
struct LocalizeResult {
  TargetQuery target;
  std::vector<ScoredItem> items;   ///< sorted by likelihood, highest first (ties: node order)
  nav::Localization localization;  ///< map, regions sorted by cost, goal
  Vec2 robot = Vec2::Zero();       ///< the robot position used for D
  bool robot_given = false;        ///< false: the scene's robot pose or the centre of free space
};

/// Localizes `target` in a prepared scene. `robot` overrides the scene's robot pose.
/// Scores the items with `scorer`, then localize_scored(). csg::Localizer (csg/localizer.hpp) is
/// the cached form of this for a robot.
LocalizeResult localize(const PreparedScene& scene, const ItemScorer& scorer, const TargetQuery& target,
    const std::optional<Vec2>& robot, const LocalizeOptions& opts);

/// The part of localize() after scoring: `likelihoods` (p_i of Eq. 2 per stationary graph node,
/// in node order; known movable nodes have none) times the room-hint factor, ranked, then the Eq. 5 map, Eq. 6 regions
/// and Eq. 7 goal (nav::localize_regions; docs/method.md). Error(invalid) if there is not one value per stationary
/// node.
LocalizeResult localize_scored(const PreparedScene& scene, std::span<const double> likelihoods,
    const TargetQuery& target, const std::optional<Vec2>& robot, const LocalizeOptions& opts);

/// The JSON document csg-localize prints for one result (docs/localize-format.md).
nlohmann::ordered_json to_json(const LocalizeResult& r, const PreparedScene& scene, const LocalizeOptions& opts);

}  // namespace csg
