#pragma once
/// @file nav/grid.hpp
/// A 2-D occupancy grid of a scene's floor (library frame: metres, floor plane (x, y)).
///
/// Cells are squares of side `cell_size`. Cell (ix, iy) covers
/// [origin.x + ix·c, origin.x + (ix+1)·c) × [origin.y + iy·c, origin.y + (iy+1)·c); its centre is
/// origin + (ix + ½, iy + ½)·c. `from_scene` places the origin so that cell centres fall on
/// multiples of c, hence the 0.25 m positions of AI2-THOR / ALFRED are exact cell centres when
/// 0.25 is a multiple of c (it is for the default 0.05 m).
///
/// Two layers are kept:
///  - **obstacle** (raw): the cell is outside every room's free space, or it overlaps the footprint
///    of an obstacle item (see GridOptions for the rule);
///  - **free** (navigable): the cell is not an obstacle and its centre is at least `robot_radius`
///    (+ half a cell, to cover the rasterisation) away from the centre of every obstacle cell.
///    This is the layer the planner uses.
///
/// Thread-safety: a grid is a value; concurrent reads are safe.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "csg/geometry.hpp"
#include "csg/limits.hpp"
#include "csg/scene.hpp"

namespace csg::nav {

/// Integer cell coordinates (column ix along +x, row iy along +y).
struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

/// How `OccupancyGrid::from_scene` turns a scene into a grid.
///
/// Free space is the union of the room polygons; a room without a polygon contributes the
/// bounding rectangle of the footprints of its objects (`Object::room == id`); a scene without
/// rooms uses the bounding rectangle of all object footprints. Room borders are not walls (the
/// scene model has no walls or doors), so adjacent rooms of a house are connected along their
/// whole shared border.
///
/// An object is an **obstacle** when it stands on the floor: role stationary, category not
/// "floor", a non-empty footprint, box bottom `box.min().z() <= floor_tolerance`, and no
/// stationary parent (no parent, an unknown parent, a movable parent, or a parent that is the
/// floor). Items resting on furniture are thus covered by their furniture; wall-mounted and
/// overhead items (upper cabinets, paintings, counter tops whose box is only the slab) are not.
struct GridOptions {
  /// Cell side in metres. 0.05 m: five cells per 0.25 m move (moves and turns land on cell
  /// centres), inflation error ≤ 2.5 cm, and a 30 m × 30 m house is only 360 000 cells.
  double cell_size = 0.05;
  /// Robot radius in metres used to inflate obstacles and room borders. 0.2 m: the LoCoBot /
  /// AI2-THOR agent's half width is about 0.2 m.
  double robot_radius = 0.2;
  /// Largest box bottom height (m) of an item that still "stands on the floor". 0.15 m admits
  /// kitchen base cabinets, whose AI2-THOR boxes start above the toe kick at about 0.12 m.
  double floor_tolerance = 0.15;
  /// Limits (max_map_cells is enforced).
  Limits limits;
};

/// Occupancy grid; see the file comment for the two layers.
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// A grid of `width` × `height` cells, all free (and no obstacle). Throws Error(invalid) for a
  /// non-positive or non-finite cell size / negative sizes, Error(limit) above
  /// `limits.max_map_cells` (and above 2³¹ − 1 cells in any case).
  OccupancyGrid(int width, int height, double cell_size, const Vec2& origin, const Limits& limits = {});

  /// Builds the grid of a scene (rules in GridOptions). `file` names the scene in errors.
  /// Throws Error(invalid) for bad options or a scene without any extent, Error(limit) when the
  /// grid would exceed `options.limits.max_map_cells`.
  static OccupancyGrid from_scene(const Scene& scene, const GridOptions& options = {}, const std::string& file = {});

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  double cell_size() const noexcept { return cell_; }
  /// World position of the lower-left corner of cell (0, 0).
  const Vec2& origin() const noexcept { return origin_; }
  std::size_t size() const noexcept { return free_.size(); }

  bool in_bounds(Cell c) const noexcept { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  /// Row-major index (iy · width + ix); `c` must be in bounds.
  std::size_t index(Cell c) const noexcept {
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(c.x);
  }
  Cell cell_of_index(std::size_t i) const noexcept {
    return Cell{
        static_cast<int>(i % static_cast<std::size_t>(width_)), static_cast<int>(i / static_cast<std::size_t>(width_))};
  }

  /// Navigable (false outside the grid).
  bool free(Cell c) const noexcept { return in_bounds(c) && free_[index(c)] != 0; }
  bool occupied(Cell c) const noexcept { return !free(c); }
  /// Raw obstacle layer, before inflation (true outside the grid).
  bool obstacle(Cell c) const noexcept { return !in_bounds(c) || obstacle_[index(c)] != 0; }
  /// Sets one cell of the navigable layer (tests, hand-made maps); out-of-bounds cells are ignored.
  void set_free(Cell c, bool is_free) noexcept;
  /// Sets one cell of the raw obstacle layer; out-of-bounds cells are ignored.
  void set_obstacle(Cell c, bool is_obstacle) noexcept;
  std::size_t free_count() const noexcept;

  /// Centre of a cell in world coordinates.
  Vec2 cell_center(Cell c) const noexcept;
  /// The cell containing `p` (may be out of bounds; far-away or non-finite points give a cell
  /// far out of bounds, never UB).
  Cell world_to_cell(const Vec2& p) const noexcept;

  /// The cell whose centre is nearest to `p` (Euclidean) among cells satisfying `pred`, searched
  /// within `max_dist` metres (ties: lower row, then lower column); nullopt if none.
  std::optional<Cell> nearest_cell(const Vec2& p, const std::function<bool(Cell)>& pred, double max_dist = 1e300) const;
  /// nearest_cell with pred = free.
  std::optional<Cell> nearest_free(const Vec2& p, double max_dist = 1e300) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double cell_ = 0.05;
  Vec2 origin_ = Vec2::Zero();
  std::vector<std::uint8_t> free_;
  std::vector<std::uint8_t> obstacle_;
};

/// True if an item stands on the floor in the sense of GridOptions (exposed for tools and tests).
bool is_floor_obstacle(const Scene& scene, const Object& object, double floor_tolerance);

}  // namespace csg::nav
