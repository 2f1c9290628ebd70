#pragma once
/// @file nav/planner.hpp
/// Shortest paths and line of sight on an OccupancyGrid (navigable layer unless stated).
///
/// Moves are 8-connected: straight moves cost one cell size, diagonal moves √2 cell sizes. A
/// diagonal move is allowed only when both orthogonal neighbours it passes between are free, so
/// paths never cut the corner of an occupied cell. A* (octile heuristic, which is admissible
/// and consistent for these costs) and the Dijkstra sweep therefore give identical lengths.

#include <cstdint>
#include <optional>
#include <vector>

#include "csg/nav/grid.hpp"

namespace csg::nav {

/// A path: the cells from start to goal (both included) and its length in metres.
struct Path {
  std::vector<Cell> cells;
  double length = 0.0;
};

/// A* from `start` to `goal`. nullopt if either is not free or the goal is unreachable.
std::optional<Path> astar(const OccupancyGrid& grid, Cell start, Cell goal);

/// Distances (metres) from one source cell to every cell, from one Dijkstra sweep; used to get
/// the path length to all candidate points at once (Eq. 7's D).
class DistanceField {
 public:
  DistanceField() = default;
  /// Distance to `c`; +infinity when unreachable or out of bounds.
  double distance(Cell c) const noexcept;
  bool reachable(Cell c) const noexcept;
  /// The shortest path from the source to `c`, or nullopt if unreachable.
  std::optional<Path> path_to(Cell c) const;
  Cell source() const noexcept { return source_; }
  const std::vector<double>& distances() const noexcept { return dist_; }

 private:
  friend DistanceField dijkstra(const OccupancyGrid& grid, Cell source);
  int width_ = 0;
  int height_ = 0;
  Cell source_;
  std::vector<double> dist_;
  std::vector<std::int32_t> parent_;  ///< predecessor index, -1 for none
};

/// One Dijkstra sweep from `source` over the free cells. If `source` is not free every distance
/// is infinite.
DistanceField dijkstra(const OccupancyGrid& grid, Cell source);

/// Which layer line_of_sight tests.
enum class SightLayer : std::uint8_t {
  navigable,  ///< cells must be free (inflated obstacles block)
  obstacle,   ///< cells must not be raw obstacles (un-inflated footprints and outside block)
};

/// True if the segment between the centres of `a` and `b` passes only through clear cells
/// (`a` and `b` included). Exact integer grid traversal: every cell the segment touches is
/// tested, and where it passes exactly through a cell corner both cells beside that corner are
/// tested too (a conservative choice consistent with no corner cutting).
bool line_of_sight(const OccupancyGrid& grid, Cell a, Cell b, SightLayer layer = SightLayer::navigable);

/// The cells visited by line_of_sight, in order from `a` to `b` (corner cells included).
std::vector<Cell> sight_cells(Cell a, Cell b);

}  // namespace csg::nav
