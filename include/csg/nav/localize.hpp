#pragma once
/// @file nav/localize.hpp
/// Target localization to search regions: the likelihood map (paper Eq. 5), square regions
/// (Eq. 6) and the navigation cost (Eq. 7); method.md §5.
///
/// **Eq. 5 as implemented.** With S the correlated items (h_i >= `threshold`, 0.5) and K = |S|:
///   M_i[x, y] = h_i · max(0, r − ‖[x, y] − loc_i‖)
///   M[x, y]   = min(1, (1/K) Σ_{i∈S} M_i[x, y] + w · K · [∃ i ∈ S : M_i[x, y] > 0])
/// i.e. the printed `+ w·K` is read as a bonus added only where at least one correlated item
/// reaches the cell (added everywhere it would only shift the map and change nothing).
/// **Fallback** when K = 0: S is the `fallback_k` items with the highest h (ties keep input
/// order), K = |S|, and the same formula is applied, so a map is produced from the best guesses.
/// (x, y) are cell centres; the map has the occupancy grid's geometry.
///
/// **Eq. 6.** The map is tiled by squares of side 2r from the grid origin (`s = round(2r / c)`
/// cells per side; squares at the far edges are clipped); W_R = Σ_{cells ∈ R} M. Squares with
/// W_R > 0 are candidates (all squares when every W_R is 0). A square's centre is snapped to the
/// nearest free cell that is reachable from the robot, within `max_snap` metres; squares with no
/// such cell are dropped as unreachable.
///
/// **Eq. 7.** C = α (1 − W_R / max W) + β · D / max D, D = shortest-path length (the Dijkstra
/// sweep from the robot's cell, itself snapped to the nearest free cell). Maxima are over the
/// kept candidates; a zero maximum makes that term 0 for W/max W (every candidate then gets α)
/// and 0 for D/max D. The next goal is the candidate with the lowest cost.
///
/// Radius r: 0.75 m by default. A square of side 1.5 m has a half diagonal of 1.06 m, so from
/// its centre every point of the square is about within the 1.0 m success distance (d_thre), and
/// an item's influence (radius r) stays within that distance of the item.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "csg/nav/grid.hpp"
#include "csg/nav/planner.hpp"

namespace csg::nav {

/// One item of the CSG with its link likelihood h_i to the target and its floor position.
struct ItemLikelihood {
  std::string id;
  Vec2 position = Vec2::Zero();
  double likelihood = 0.0;  ///< in [0, 1]
};

/// The paper's hyperparameters (Table "Hyperparameters setting"); α + β = 1.
struct Hyperparameters {
  double w = 0.05;
  double alpha = 0.4;
  double beta = 0.6;
};

/// AI2-THOR single rooms.
struct Ai2thorPreset : Hyperparameters {
  Ai2thorPreset() : Hyperparameters{0.05, 0.4, 0.6} {}
};
/// ProcTHOR multi-room houses.
struct ProcthorMultiRoomPreset : Hyperparameters {
  ProcthorMultiRoomPreset() : Hyperparameters{0.05, 0.6, 0.4} {}
};
/// Real-world experiments.
struct RealWorldPreset : Hyperparameters {
  RealWorldPreset() : Hyperparameters{0.1, 0.5, 0.5} {}
};

/// "ai2thor", "procthor_multi_room" (or "procthor"), "real_world"; nullopt otherwise.
std::optional<Hyperparameters> preset_by_name(std::string_view name);

/// Everything localize_regions needs besides items, grid and robot.
struct LocalizeParams {
  Hyperparameters hyper = Ai2thorPreset{};
  double radius = 0.75;        ///< r of Eq. 5 / half the square side of Eq. 6 (metres)
  double threshold = 0.5;      ///< h_i >= threshold makes an item correlated
  std::size_t fallback_k = 3;  ///< items used when none reaches the threshold
  /// Largest distance (m) a square centre may be moved to reach a free, reachable cell;
  /// negative means 2r.
  double max_snap = -1.0;
};

/// The likelihood map M (Eq. 5), one value per grid cell (row-major like the grid).
struct LikelihoodMap {
  int width = 0;
  int height = 0;
  double cell_size = 0.0;
  Vec2 origin = Vec2::Zero();
  std::vector<double> values;
  std::vector<std::size_t> used_items;  ///< indices into the items: the set S
  bool fallback = false;                ///< true if S came from the top-k fallback
  double at(Cell c) const noexcept {
    return values[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(c.x)];
  }
};

/// Eq. 5 on the grid's geometry. Throws Error(invalid) naming `items[i].likelihood` /
/// `items[i].position` for a non-finite value or a likelihood outside [0, 1], and for bad params.
LikelihoodMap likelihood_map(
    const std::vector<ItemLikelihood>& items, const OccupancyGrid& grid, const LocalizeParams& params);

/// One square region of Eq. 6 that is a candidate navigation point.
struct Region {
  Cell first;                   ///< lower-left cell of the square
  Cell last;                    ///< upper-right cell (inclusive)
  Vec2 center;                  ///< geometric centre of the (clipped) square
  Cell point;                   ///< snapped candidate cell (free, reachable)
  Vec2 point_world;             ///< centre of `point`
  double weight = 0.0;          ///< W_R
  double distance = 0.0;        ///< D: path length from the robot, metres
  double cost = 0.0;            ///< C of Eq. 7
  std::size_t weight_rank = 0;  ///< 1 = largest W_R among the candidates
};

/// Result of localize_regions.
struct Localization {
  LikelihoodMap map;
  /// Reachable candidates sorted by cost (lowest first; ties: larger W, then lower square index).
  std::vector<Region> regions;
  std::size_t dropped_unreachable = 0;  ///< candidate squares without a reachable free cell
  std::optional<Cell> robot_cell;       ///< the robot's snapped cell (nullopt: no free cell)
  DistanceField distances;              ///< Dijkstra sweep from robot_cell
  /// The chosen next goal (= regions.front()), nullopt when no candidate is reachable.
  std::optional<Region> goal() const {
    if (regions.empty()) return std::nullopt;
    return regions.front();
  }
};

/// **Eq. 7** for one candidate: α (1 − W / max W) + β · D / max D over the candidates still in
/// play (max W, max D), with 1 for the weight term when max W = 0 (every candidate then costs α)
/// and 0 for the distance term when max D = 0. What localize_regions() ranks by, and what a
/// search policy re-evaluates over the squares it has not visited.
double navigation_cost(
    double weight, double distance, double max_weight, double max_distance, double alpha, double beta) noexcept;

/// Eq. 5–7 in one call: map, candidate regions with W, D and C, and the next goal.
Localization localize_regions(const std::vector<ItemLikelihood>& items, const OccupancyGrid& grid, const Vec2& robot,
    const LocalizeParams& params = {});

}  // namespace csg::nav
