#pragma once
/// @file search/simulator.hpp
/// A 2-D object-search simulator over an occupancy grid (method.md §6) and the perception /
/// motion interfaces that the search loop (search/loop.hpp) drives, so a real robot can supply
/// its own implementations.
///
/// **Poses.** A pose is a grid cell (the robot stands on its centre) and a heading that is a
/// multiple of 45° (heading k ∈ [0, 8) means yaw k·45°, counter-clockwise from +x).
/// **MoveAhead** moves 0.25 m along the heading: round(0.25 / c) cells along an axis, or
/// round(0.25 / (c·√2)) cells in x and in y on a diagonal (with the default c = 0.05 m that is
/// 5 cells = 0.25 m, or 4 + 4 cells = 0.283 m; the path length counts the real displacement).
/// The move is **blocked** (the robot stays, the step still counts) when the destination is not
/// free or the straight segment between the two cell centres touches a non-free cell
/// (nav::line_of_sight on the navigable layer). **RotateLeft / RotateRight** turn by 45°.
///
/// **Detection** (Visibility::visible): an object is seen when (1) it is not inside a closed
/// openable receptacle (any ancestor link `in` a parent with openable && !is_open), (2) its floor
/// point — the centre of its box, or its position when the box is empty — lies within the
/// visibility distance (1.5 m) of the robot's cell centre, (3) within the horizontal field of
/// view (90°, ±45° about the heading), and (4) in line of sight on the grid's raw obstacle layer:
/// every cell from the robot to the object is clear, except cells under the object's own
/// supporting items — its chain of parents and every stationary item whose footprint contains
/// the object's floor point (an apple on a counter top stands above the base cabinets too).
/// Room borders are not walls (the scene model has none), so sight, like motion, passes between
/// adjacent rooms. A per-look miss probability drops each visible object independently.
///
/// **Looks cost no step**: the robot observes after every action (as AI2-THOR returns a frame
/// after every action); only actions count as steps.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "csg/geometry.hpp"
#include "csg/nav/grid.hpp"
#include "csg/scene.hpp"

namespace csg::search {

/// The robot's primitive actions; each is one step.
enum class Action : std::uint8_t { move_ahead, rotate_left, rotate_right };
const char* to_string(Action a) noexcept;

/// Number of discrete headings (45° apart).
inline constexpr int kHeadings = 8;

/// A pose on the grid: a cell and a heading in [0, 8).
struct GridPose {
  nav::Cell cell;
  int heading = 0;
  friend bool operator==(const GridPose&, const GridPose&) = default;
};

/// Yaw (radians) of a heading index.
double heading_yaw(int heading) noexcept;
/// The heading nearest to a yaw (radians, any range).
int yaw_heading(double yaw) noexcept;
/// World pose of a grid pose (cell centre, heading yaw).
RobotPose to_robot_pose(const nav::OccupancyGrid& grid, const GridPose& p);
/// Grid pose of a world pose (containing cell, nearest heading).
GridPose to_grid_pose(const nav::OccupancyGrid& grid, const RobotPose& p);

/// What MoveAhead does on a grid.
struct MotionModel {
  double step = 0.25;  ///< metres per MoveAhead
  /// Cell offset of one MoveAhead for a heading (see the file comment).
  nav::Cell offset(double cell_size, int heading) const noexcept;
  /// The pose after `a` and whether the robot moved (false for a blocked move and for turns).
  GridPose apply(const nav::OccupancyGrid& grid, const GridPose& p, Action a, bool* moved = nullptr) const;
};

/// Sensor parameters shared by the simulator and the loop's exploration map.
struct SensorOptions {
  double fov = 1.5707963267948966;  ///< horizontal field of view, radians (90°)
  double visibility = 1.5;          ///< metres (AI2-THOR's visibilityDistance)
  double miss_probability = 0.0;    ///< chance that a visible object is not reported by one look
};

/// One detected object, in the map frame.
struct Detection {
  std::string id;
  std::string category;
  Vec3 position = Vec3::Zero();  ///< floor point used for distances (z: box centre height)
  Role role = Role::movable;
};

/// What the robot perceives. A real robot's detector implements this.
class Perception {
 public:
  virtual ~Perception() = default;
  /// Detections of the current view (one camera frame).
  virtual std::vector<Detection> look() = 0;
};

/// How the robot moves. A real robot's controller implements this.
class Motion {
 public:
  virtual ~Motion() = default;
  /// Executes one action; returns false if a MoveAhead did not move the robot (blocked).
  virtual bool execute(Action a) = 0;
  /// The current pose in the map frame.
  virtual RobotPose pose() const = 0;
};

/// Per-object visibility facts of one scene, precomputed for fast repeated tests.
class Visibility {
 public:
  Visibility() = default;
  /// `scene` must be indexed; `grid` is its occupancy grid. Both must outlive this object.
  Visibility(const Scene& scene, const nav::OccupancyGrid& grid);

  /// The floor point of object `i` (box centre, or position for an empty box).
  Vec2 floor_point(std::size_t i) const { return info_.at(i).point; }
  /// True if object `i` is inside a closed openable receptacle (never visible).
  bool hidden(std::size_t i) const { return info_.at(i).hidden; }
  /// Line of sight from cell `from` to object `i` (rule (4) of the file comment).
  bool line_of_sight(nav::Cell from, std::size_t i) const;
  /// Line of sight from `from` to a floor point, exempting the stationary items whose footprint
  /// contains the point (for objects the loop detected but does not know the parents of).
  bool line_of_sight_to_point(nav::Cell from, const Vec2& point) const;
  /// Rules (1)–(4) for object `i` seen from `pose`; `check_fov = false` ignores the heading.
  bool visible(const GridPose& pose, std::size_t i, const SensorOptions& sensor, bool check_fov = true) const;
  /// rules (1), (2) with `max_distance` and (4): could the object be detected from `cell` after
  /// turning to face it?
  bool detectable_from(nav::Cell cell, std::size_t i, double max_distance) const;

  const Scene& scene() const { return *scene_; }
  const nav::OccupancyGrid& grid() const { return *grid_; }

 private:
  struct Info {
    Vec2 point = Vec2::Zero();
    nav::Cell cell;
    bool hidden = false;
    std::vector<std::size_t> exempt;  ///< indices of objects whose footprint cells do not block
  };
  bool los_exempting(nav::Cell from, nav::Cell to, const std::vector<std::size_t>& exempt) const;
  const Scene* scene_ = nullptr;
  const nav::OccupancyGrid* grid_ = nullptr;
  std::vector<Info> info_;
};

/// A small seeded generator (SplitMix64) whose output is the same on every platform, unlike the
/// standard distributions.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) noexcept : state_(seed) {}
  std::uint64_t next() noexcept;
  /// Uniform in [0, 1).
  double uniform() noexcept;
  /// Uniform integer in [0, n); n > 0.
  std::uint64_t below(std::uint64_t n) noexcept;

 private:
  std::uint64_t state_;
};

/// Mixes values into a seed (order-sensitive; used for per-episode seeds).
std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b) noexcept;
/// FNV-1a of a string, for seeds derived from scene ids.
std::uint64_t hash_string(std::string_view s) noexcept;

/// The simulator: the ground-truth scene, a pose, and the two interfaces.
class Simulator final : public Perception, public Motion {
 public:
  /// `truth` (indexed) and `grid` (its occupancy grid) must outlive the simulator.
  Simulator(const Scene& truth, const nav::OccupancyGrid& grid, const GridPose& start, SensorOptions sensor = {},
      MotionModel motion = {}, std::uint64_t seed = 0);

  std::vector<Detection> look() override;
  bool execute(Action a) override;
  RobotPose pose() const override { return to_robot_pose(*grid_, pose_); }

  const GridPose& grid_pose() const noexcept { return pose_; }
  void set_pose(const GridPose& p) noexcept { pose_ = p; }
  const Visibility& visibility() const noexcept { return vis_; }

 private:
  const Scene* truth_;
  const nav::OccupancyGrid* grid_;
  Visibility vis_;
  GridPose pose_;
  SensorOptions sensor_;
  MotionModel motion_;
  Rng rng_;
};

}  // namespace csg::search
