#include "csg/search/loop.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <set>
#include <tuple>

#include "csg/nav/planner.hpp"

namespace csg::search {

namespace {

double wrap_angle(double a) noexcept {
  constexpr double kPi = std::numbers::pi;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

std::string normalize_category(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (std::isalnum(u)) out.push_back(static_cast<char>(std::tolower(u)));
  }
  return out;
}

}  // namespace

const char* to_string(EndReason end) noexcept {
  switch (end) {
    case EndReason::none: return "none";
    case EndReason::success: return "success";
    case EndReason::step_limit: return "step_limit";
    case EndReason::policy_stop: return "policy_stop";
    case EndReason::stuck: return "stuck";
  }
  return "?";
}

bool same_category(std::string_view a, std::string_view b) {
  const std::string na = normalize_category(a);
  return !na.empty() && na == normalize_category(b);
}

// --- ExplorationMap ---------------------------------------------------------------------------

std::size_t ExplorationMap::mark_view(const GridPose& pose, const SensorOptions& sensor) {
  if (!grid_) return 0;
  const nav::OccupancyGrid& g = *grid_;
  const double c = g.cell_size();
  const int reach = static_cast<int>(std::ceil(sensor.visibility / c));
  const Vec2 o = g.cell_center(pose.cell);
  const double yaw = heading_yaw(pose.heading);
  std::size_t added = 0;
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) {
      const nav::Cell t{pose.cell.x + dx, pose.cell.y + dy};
      if (!g.in_bounds(t) || seen_[g.index(t)]) continue;
      const Vec2 d = g.cell_center(t) - o;
      const double dist = d.norm();
      if (dist > sensor.visibility) continue;
      if (dist > 1e-9 && std::abs(wrap_angle(std::atan2(d.y(), d.x()) - yaw)) > 0.5 * sensor.fov + 1e-9) continue;
      const std::vector<nav::Cell> ray = nav::sight_cells(pose.cell, t);
      bool clear = true;
      for (std::size_t k = 0; k + 1 < ray.size(); ++k)
        if (g.obstacle(ray[k])) {
          clear = false;
          break;
        }
      if (!clear) continue;
      seen_[g.index(t)] = 1;
      ++added;
    }
  return added;
}

std::size_t ExplorationMap::seen_count() const noexcept {
  return static_cast<std::size_t>(std::count(seen_.begin(), seen_.end(), std::uint8_t{1}));
}

// --- known map --------------------------------------------------------------------------------

Scene known_map(const Scene& truth) {
  Scene s;
  s.id = truth.id;
  s.source = truth.source;
  s.rooms = truth.rooms;
  s.robot = truth.robot;
  for (const Object& o : truth.objects)
    if (o.role == Role::stationary) s.objects.push_back(o);
  s.reindex();
  for (Object& o : s.objects)
    if (!o.parent.empty() && !s.has_object(o.parent)) {
      o.parent.clear();
      o.relation = Relation::none;
    }
  return s;
}

// --- A* over the action lattice ---------------------------------------------------------------

std::optional<std::vector<Action>> plan_actions(const nav::OccupancyGrid& grid, const MotionModel& motion,
    const GridPose& start, const std::function<bool(nav::Cell)>& goal, const Vec2& toward, double radius,
    std::size_t max_expansions) {
  if (!grid.in_bounds(start.cell)) return std::nullopt;
  if (goal(start.cell)) return std::vector<Action>{};
  if (!grid.free(start.cell)) return std::nullopt;
  const double c = grid.cell_size();
  double longest = 0.0;
  for (int h = 0; h < kHeadings; ++h) {
    const nav::Cell d = motion.offset(c, h);
    longest = std::max(longest, c * std::hypot(double(d.x), double(d.y)));
  }
  // Turning costs steps too, so distance / longest move is a lower bound on the steps left.
  auto heuristic = [&](nav::Cell cell) {
    return std::max(0.0, (grid.cell_center(cell) - toward).norm() - radius) / longest;
  };

  // Dense per-thread scratch: reset only what a search touched.
  struct Scratch {
    std::vector<std::int32_t> g;
    std::vector<std::int32_t> parent;
    std::vector<std::uint8_t> action;
    std::vector<std::size_t> touched;
  };
  thread_local Scratch s;
  const std::size_t n = grid.size() * kHeadings;
  if (s.g.size() != n) {
    s.g.assign(n, -1);
    s.parent.assign(n, -1);
    s.action.assign(n, 0);
    s.touched.clear();
  } else {
    for (std::size_t i : s.touched) {
      s.g[i] = -1;
      s.parent[i] = -1;
    }
    s.touched.clear();
  }
  auto state_of = [&](const GridPose& p) {
    return grid.index(p.cell) * kHeadings + static_cast<std::size_t>(p.heading);
  };
  auto pose_of = [&](std::size_t st) {
    return GridPose{grid.cell_of_index(st / kHeadings), static_cast<int>(st % kHeadings)};
  };

  using Entry = std::tuple<double, std::int32_t, std::size_t>;  // f, -g, state: deterministic order
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const std::size_t s0 = state_of(start);
  s.g[s0] = 0;
  s.touched.push_back(s0);
  open.emplace(heuristic(start.cell), 0, s0);
  std::size_t expansions = 0;
  constexpr Action kActions[3] = {Action::move_ahead, Action::rotate_left, Action::rotate_right};
  while (!open.empty()) {
    const auto [f, ng, st] = open.top();
    open.pop();
    const std::int32_t gs = -ng;
    if (gs != s.g[st]) continue;  // stale entry
    const GridPose p = pose_of(st);
    if (goal(p.cell)) {
      std::vector<Action> plan;
      for (std::size_t cur = st; cur != s0; cur = static_cast<std::size_t>(s.parent[cur]))
        plan.push_back(static_cast<Action>(s.action[cur]));
      std::reverse(plan.begin(), plan.end());
      return plan;
    }
    if (++expansions > max_expansions) return std::nullopt;
    for (const Action a : kActions) {
      bool moved = false;
      const GridPose q = motion.apply(grid, p, a, &moved);
      if (a == Action::move_ahead && !moved) continue;
      const std::size_t sq = state_of(q);
      if (s.g[sq] >= 0 && s.g[sq] <= gs + 1) continue;
      if (s.g[sq] < 0) s.touched.push_back(sq);
      s.g[sq] = gs + 1;
      s.parent[sq] = static_cast<std::int32_t>(st);
      s.action[sq] = static_cast<std::uint8_t>(a);
      open.emplace(double(gs + 1) + heuristic(q.cell), -(gs + 1), sq);
    }
  }
  return std::nullopt;
}

// --- the loop ---------------------------------------------------------------------------------

SearchLoop::SearchLoop(Scene known, const nav::OccupancyGrid& grid, SearchOptions options)
    : known_(std::move(known)), grid_(&grid), opt_(options) {
  known_.reindex();
}

SearchResult SearchLoop::run(
    Perception& perception, Motion& motion, Policy& policy, const TargetQuery& target, std::uint64_t rng_seed) {
  const nav::OccupancyGrid& grid = *grid_;
  SearchResult res;
  Rng rng(rng_seed);
  ExplorationMap explored(grid);
  SearchState st;
  st.known = &known_;
  st.grid = &grid;
  st.target = &target;
  st.max_steps = opt_.max_steps;
  st.explored = &explored;
  st.rng = &rng;

  std::optional<Detection> far_target;  // target seen beyond the success distance
  std::set<std::string> approach_failed;

  auto is_target = [&](const Detection& d) {
    return same_category(d.category, target.category) || same_category(d.category, target.request);
  };
  auto sync_pose = [&] {
    const RobotPose rp = motion.pose();
    st.pose = to_grid_pose(grid, rp);
    st.position = rp.position;
  };
  // Looks at the current view; true on success.
  auto observe = [&]() -> bool {
    explored.mark_view(st.pose, opt_.sensor);
    for (const Detection& d : perception.look()) {
      if (d.role == Role::movable && !d.id.empty() && !known_.has_object(d.id)) {
        Object o;
        o.id = d.id;
        o.category = d.category;
        o.position = d.position;
        o.box.center = d.position;
        o.role = Role::movable;
        known_.objects.push_back(std::move(o));
        known_.reindex();
        ++st.known_version;
        ++res.objects_added;
      }
      if (!is_target(d)) continue;
      const double dist = (d.position.head<2>() - st.position).norm();
      if (dist <= opt_.success_distance + 1e-9) {
        res.success = true;
        res.found_id = d.id;
        return true;
      }
      if (!approach_failed.count(d.id) && (!far_target || dist < (far_target->position.head<2>() - st.position).norm()))
        far_target = d;
    }
    return false;
  };
  auto step = [&](Action a) -> bool {
    const Vec2 before = st.position;
    motion.execute(a);
    sync_pose();
    res.path_length += (st.position - before).norm();
    st.steps = ++res.steps;
    if (opt_.record_trajectory) res.trajectory.push_back(st.pose);
    return observe();
  };
  auto out_of_steps = [&] { return res.steps >= opt_.max_steps; };

  enum class Nav { arrived, no_plan, success, interrupted, limit };
  auto navigate = [&](const std::function<bool(nav::Cell)>& goal, const Vec2& toward, double radius,
                      bool stop_on_far_target) -> Nav {
    for (int replans = 0; replans <= 5; ++replans) {
      const auto plan = plan_actions(grid, opt_.motion, st.pose, goal, toward, radius, opt_.max_expansions);
      if (!plan) return Nav::no_plan;
      bool deviated = false;
      for (const Action a : *plan) {
        if (out_of_steps()) return Nav::limit;
        const GridPose expected = opt_.motion.apply(grid, st.pose, a);
        if (step(a)) return Nav::success;
        if (stop_on_far_target && far_target) return Nav::interrupted;
        if (!(st.pose == expected)) {
          deviated = true;
          break;
        }
      }
      if (!deviated) return Nav::arrived;
    }
    return Nav::no_plan;
  };
  // True on success.
  auto look_around = [&]() -> bool {
    ++st.look_arounds;
    for (int k = 0; k < opt_.look_around_turns; ++k) {
      if (out_of_steps()) return false;
      if (step(Action::rotate_left)) return true;
      if (far_target) return false;
    }
    return false;
  };
  auto approach = [&](const Detection& d) {
    const Vec2 p = d.position.head<2>();
    const Visibility vis(known_, grid);
    const double reach = opt_.success_distance - 0.5 * grid.cell_size();
    auto goal = [&](nav::Cell c) {
      return (grid.cell_center(c) - p).norm() <= reach && vis.line_of_sight_to_point(c, p);
    };
    const Nav r = navigate(goal, p, reach, false);
    if (r == Nav::success) return;
    if (r == Nav::arrived) {
      const Vec2 v = p - st.position;
      const int want = v.norm() > 1e-9 ? yaw_heading(std::atan2(v.y(), v.x())) : st.pose.heading;
      while (st.pose.heading != want && !out_of_steps()) {
        const int left = (want - st.pose.heading + kHeadings) % kHeadings;
        if (step(left <= kHeadings / 2 ? Action::rotate_left : Action::rotate_right)) return;
      }
    }
    approach_failed.insert(d.id);
  };

  sync_pose();
  if (opt_.record_trajectory) res.trajectory.push_back(st.pose);
  if (observe()) {
    res.end = EndReason::success;
    return res;
  }
  int idle = 0;
  while (!res.success && !out_of_steps()) {
    const int before = res.steps;
    if (far_target) {
      const Detection d = *far_target;
      far_target.reset();
      approach(d);
    } else {
      const Decision dec = policy.decide(st);
      ++res.decisions;
      if (dec.kind == Decision::Kind::stop) {
        res.end = EndReason::policy_stop;
        break;
      }
      switch (dec.kind) {
        case Decision::Kind::act: step(dec.action); break;
        case Decision::Kind::look_around: look_around(); break;
        case Decision::Kind::navigate: {
          res.goals.push_back(dec.goal);
          const Vec2 gp = grid.cell_center(dec.goal);
          const double tol = opt_.goal_tolerance;
          const Nav r = navigate([&](nav::Cell c) { return (grid.cell_center(c) - gp).norm() <= tol; }, gp, tol, true);
          if (r == Nav::interrupted) break;  // the target came into view: approach it first
          const bool arrived = r == Nav::arrived;
          if (arrived && dec.look_around) look_around();
          st.visited.push_back(VisitedGoal{dec.goal, dec.tag, arrived});
          break;
        }
        case Decision::Kind::stop: break;
      }
    }
    if (res.steps == before) {
      if (++idle > opt_.max_idle_decisions) {
        res.end = EndReason::stuck;
        break;
      }
    } else {
      idle = 0;
    }
  }
  if (res.success)
    res.end = EndReason::success;
  else if (res.end == EndReason::none)
    res.end = EndReason::step_limit;
  return res;
}

}  // namespace csg::search
