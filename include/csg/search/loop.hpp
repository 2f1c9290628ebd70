#pragma once
/// @file search/loop.hpp
/// The object-search loop (CSG-OS, method.md §6) as a library API a real robot can drive: the
/// robot supplies a Perception and a Motion (search/simulator.hpp), a Policy picks where to go,
/// and the loop plans, moves, looks and stops.
///
/// One episode:
///  1. look (free) at the start pose;
///  2. ask the policy for a decision: navigate to a cell (then, by default, look around),
///     look around here, take one primitive action, or stop;
///  3. a navigation is planned by A* over the robot's action lattice (state = cell × heading,
///     every MoveAhead / RotateLeft / RotateRight costs one step, moves obey the simulator's
///     blocking rule), so every planned action is executable; it arrives when the robot's cell
///     is within `goal_tolerance` of the goal. A blocked move (a real robot's map may be wrong)
///     triggers a re-plan;
///  4. the robot looks after every action; newly seen movable objects are added to the known
///     scene (the policy re-localizes on the next decision);
///  5. the episode **succeeds** when an object of the target category is detected within
///     `success_distance` (1.0 m, floor-plane Euclidean). When the target is detected farther
///     away, the loop itself (for every policy alike) plans to a cell within that distance with
///     line of sight, turns to face it and looks;
///  6. it ends at success, at the step limit, when the policy stops, or after
///     `max_idle_decisions` consecutive decisions that cost no step (nothing left to try).
///
/// **Look around** = six RotateLeft (three quarter turns; with the 90° field of view and a look
/// after each turn the robot has then seen all around it): six steps. It stops early on success.
///
/// Visited places are recorded in SearchState::visited with the policy's tag, so a policy can
/// suppress them (the ranking policy drops visited Eq. 6 squares; policies.hpp).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "csg/model/features.hpp"
#include "csg/nav/grid.hpp"
#include "csg/scene.hpp"
#include "csg/search/simulator.hpp"

namespace csg::search {

/// What the robot has seen so far: one flag per grid cell.
class ExplorationMap {
 public:
  ExplorationMap() = default;
  explicit ExplorationMap(const nav::OccupancyGrid& grid) : grid_(&grid), seen_(grid.size(), 0) {}
  /// Marks the cells in view from `pose`: within `sensor.visibility` of the cell centre, within
  /// the field of view, and in line of sight on the raw obstacle layer (the first obstacle cell
  /// on a ray is seen, cells behind it are not). Returns how many cells became seen.
  std::size_t mark_view(const GridPose& pose, const SensorOptions& sensor);
  bool seen(nav::Cell c) const noexcept { return grid_ && grid_->in_bounds(c) && seen_[grid_->index(c)] != 0; }
  std::size_t seen_count() const noexcept;
  const std::vector<std::uint8_t>& cells() const noexcept { return seen_; }

 private:
  const nav::OccupancyGrid* grid_ = nullptr;
  std::vector<std::uint8_t> seen_;
};

/// A place the policy sent the robot to.
struct VisitedGoal {
  nav::Cell cell;
  std::string tag;       ///< the policy's tag of the decision (e.g. the Eq. 6 square)
  bool reached = false;  ///< false: no plan / given up
};

/// What a policy sees when it decides.
struct SearchState {
  const Scene* known = nullptr;     ///< the robot's scene: the map + movable objects seen so far
  std::uint64_t known_version = 0;  ///< incremented whenever `known` changes
  const nav::OccupancyGrid* grid = nullptr;
  const TargetQuery* target = nullptr;
  GridPose pose;
  Vec2 position = Vec2::Zero();
  int steps = 0;
  int max_steps = 0;
  int look_arounds = 0;  ///< look-arounds done so far
  const ExplorationMap* explored = nullptr;
  std::vector<VisitedGoal> visited;
  Rng* rng = nullptr;  ///< the episode's generator (seeded)
};

/// A policy's decision.
struct Decision {
  enum class Kind : std::uint8_t { navigate, look_around, act, stop };
  Kind kind = Kind::stop;
  nav::Cell goal;                      ///< navigate: the goal cell
  bool look_around = true;             ///< navigate: look around on arrival
  Action action = Action::move_ahead;  ///< act
  std::string tag;                     ///< recorded in SearchState::visited
  static Decision navigate(nav::Cell goal, std::string tag, bool look = true) {
    Decision d;
    d.kind = Kind::navigate;
    d.goal = goal;
    d.tag = std::move(tag);
    d.look_around = look;
    return d;
  }
  static Decision act(Action a) {
    Decision d;
    d.kind = Kind::act;
    d.action = a;
    return d;
  }
  static Decision look() {
    Decision d;
    d.kind = Kind::look_around;
    return d;
  }
  static Decision stop() { return Decision{}; }
};

/// A search policy. One object serves one episode (it may keep per-episode caches).
class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  virtual Decision decide(const SearchState& state) = 0;
};

/// Options of the loop.
struct SearchOptions {
  int max_steps = 100;                     ///< step limit (COS-POMDP's 100 for a room; 500 for a house in csg-search)
  double success_distance = 1.0;           ///< metres (method.md §6)
  double goal_tolerance = 0.2;             ///< arrival radius of a navigation (m); > half the 0.25 m lattice spacing
  int look_around_turns = 6;               ///< RotateLeft steps of a look-around
  int max_idle_decisions = 50;             ///< consecutive step-free decisions before giving up
  std::size_t max_expansions = 2'000'000;  ///< A* state expansions per plan
  SensorOptions sensor;                    ///< for the exploration map (the robot's own sensor model)
  MotionModel motion;
  bool record_trajectory = true;
};

/// Why an episode ended.
enum class EndReason : std::uint8_t {
  none,         ///< still running (never in a returned result)
  success,      ///< the target was detected within the success distance
  step_limit,   ///< SearchOptions::max_steps reached
  policy_stop,  ///< the policy stopped
  stuck,        ///< max_idle_decisions step-free decisions in a row
};
/// "success", "step_limit", "policy_stop", "stuck" (the spelling of episode_json()); "none".
const char* to_string(EndReason end) noexcept;

/// One episode's outcome.
struct SearchResult {
  bool success = false;
  int steps = 0;
  double path_length = 0.0;  ///< metres actually travelled
  EndReason end = EndReason::none;
  std::string found_id;              ///< the detected target instance
  std::vector<GridPose> trajectory;  ///< pose after every step (first: the start)
  std::vector<nav::Cell> goals;      ///< navigation goals in order
  std::size_t decisions = 0;
  std::size_t objects_added = 0;  ///< movable objects added to the known scene
};

/// Canonical category comparison ("AlarmClock" == "alarm clock" == "alarm_clock").
bool same_category(std::string_view a, std::string_view b);

/// The robot's initial knowledge of a scene: rooms and stationary items (a parent that is not
/// kept is cleared); no movable object. Indexed.
Scene known_map(const Scene& truth);

/// A* over the action lattice (see the file comment): the shortest action sequence from `start`
/// to any cell satisfying `goal`, guided by the distance to `toward` minus `radius` (an
/// admissible bound when every goal cell lies within `radius` of `toward`). nullopt when no plan
/// exists within `max_expansions`.
std::optional<std::vector<Action>> plan_actions(const nav::OccupancyGrid& grid, const MotionModel& motion,
    const GridPose& start, const std::function<bool(nav::Cell)>& goal, const Vec2& toward, double radius,
    std::size_t max_expansions);

/// The loop. `known` is the robot's scene (e.g. known_map(truth)), `grid` its occupancy grid.
class SearchLoop {
 public:
  SearchLoop(Scene known, const nav::OccupancyGrid& grid, SearchOptions options = {});
  /// Runs one episode for `target` with `policy`; `rng_seed` seeds SearchState::rng.
  SearchResult run(
      Perception& perception, Motion& motion, Policy& policy, const TargetQuery& target, std::uint64_t rng_seed = 0);
  const Scene& known() const noexcept { return known_; }
  const SearchOptions& options() const noexcept { return opt_; }

 private:
  Scene known_;
  const nav::OccupancyGrid* grid_;
  SearchOptions opt_;
};

}  // namespace csg::search
