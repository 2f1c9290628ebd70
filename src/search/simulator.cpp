#include "csg/search/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "csg/edge_rule.hpp"
#include "csg/nav/planner.hpp"

namespace csg::search {

namespace {

constexpr double kPi = std::numbers::pi;

// Cell offsets of the eight headings, counter-clockwise from +x.
constexpr int kDirX[kHeadings] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDirY[kHeadings] = {0, 1, 1, 1, 0, -1, -1, -1};

double wrap_angle(double a) noexcept {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace

const char* to_string(Action a) noexcept {
  switch (a) {
    case Action::move_ahead: return "MoveAhead";
    case Action::rotate_left: return "RotateLeft";
    case Action::rotate_right: return "RotateRight";
  }
  return "?";
}

double heading_yaw(int heading) noexcept { return (((heading % kHeadings) + kHeadings) % kHeadings) * (kPi / 4.0); }

int yaw_heading(double yaw) noexcept {
  if (!std::isfinite(yaw)) return 0;
  const double k = std::round(wrap_angle(yaw) / (kPi / 4.0));
  return ((static_cast<int>(k) % kHeadings) + kHeadings) % kHeadings;
}

RobotPose to_robot_pose(const nav::OccupancyGrid& grid, const GridPose& p) {
  return RobotPose{grid.cell_center(p.cell), heading_yaw(p.heading)};
}

GridPose to_grid_pose(const nav::OccupancyGrid& grid, const RobotPose& p) {
  return GridPose{grid.world_to_cell(p.position), yaw_heading(p.yaw)};
}

nav::Cell MotionModel::offset(double cell_size, int heading) const noexcept {
  const int h = ((heading % kHeadings) + kHeadings) % kHeadings;
  const bool diagonal = (h % 2) != 0;
  const double n = diagonal ? step / (cell_size * std::numbers::sqrt2) : step / cell_size;
  const int k = std::max(1, static_cast<int>(std::lround(n)));
  return nav::Cell{kDirX[h] * k, kDirY[h] * k};
}

GridPose MotionModel::apply(const nav::OccupancyGrid& grid, const GridPose& p, Action a, bool* moved) const {
  if (moved) *moved = false;
  GridPose q = p;
  switch (a) {
    case Action::rotate_left: q.heading = (p.heading + 1) % kHeadings; return q;
    case Action::rotate_right: q.heading = (p.heading + kHeadings - 1) % kHeadings; return q;
    case Action::move_ahead: break;
  }
  const nav::Cell d = offset(grid.cell_size(), p.heading);
  const nav::Cell to{p.cell.x + d.x, p.cell.y + d.y};
  if (!grid.free(to) || !grid.free(p.cell) || !nav::line_of_sight(grid, p.cell, to, nav::SightLayer::navigable))
    return q;
  q.cell = to;
  if (moved) *moved = true;
  return q;
}

// --- Visibility -------------------------------------------------------------------------------

Visibility::Visibility(const Scene& scene, const nav::OccupancyGrid& grid) : scene_(&scene), grid_(&grid) {
  const std::size_t n = scene.objects.size();
  info_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Object& o = scene.objects[i];
    Info& in = info_[i];
    const bool has_box = o.box.size.x() > 0.0 || o.box.size.y() > 0.0;
    in.point = has_box ? Vec2(o.box.center.head<2>()) : Vec2(o.position.head<2>());
    in.cell = grid.world_to_cell(in.point);
    // Parent chain: closed receptacles hide, every ancestor's footprint is exempt from blocking.
    const Object* cur = &o;
    for (std::size_t guard = 0; guard <= n && !cur->parent.empty(); ++guard) {
      const std::ptrdiff_t pi = scene.object_index(cur->parent);
      if (pi < 0) break;
      const Object& parent = scene.objects[static_cast<std::size_t>(pi)];
      if (cur->relation == Relation::in && parent.openable && !parent.is_open) in.hidden = true;
      in.exempt.push_back(static_cast<std::size_t>(pi));
      cur = &parent;
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const Object& s = scene.objects[j];
      if (s.role != Role::stationary) continue;
      const Vec3 lo = s.box.min(), hi = s.box.max();
      if (in.point.x() >= lo.x() && in.point.x() <= hi.x() && in.point.y() >= lo.y() && in.point.y() <= hi.y())
        in.exempt.push_back(j);
    }
    std::sort(in.exempt.begin(), in.exempt.end());
    in.exempt.erase(std::unique(in.exempt.begin(), in.exempt.end()), in.exempt.end());
  }
}

bool Visibility::los_exempting(nav::Cell from, nav::Cell to, const std::vector<std::size_t>& exempt) const {
  const nav::OccupancyGrid& g = *grid_;
  // Footprint rasterisation marks every cell a box overlaps, so a cell centre can lie up to half
  // a cell (diagonally ~0.71 cells) outside the box of the item that blocks it.
  const double tol = 0.75 * g.cell_size();
  for (const nav::Cell& c : nav::sight_cells(from, to)) {
    if (!g.obstacle(c)) continue;
    if (!g.in_bounds(c)) return false;
    const Vec2 p = g.cell_center(c);
    bool ok = false;
    for (std::size_t j : exempt) {
      const Object& s = scene_->objects[j];
      const Vec3 lo = s.box.min(), hi = s.box.max();
      if (p.x() >= lo.x() - tol && p.x() <= hi.x() + tol && p.y() >= lo.y() - tol && p.y() <= hi.y() + tol) {
        ok = true;
        break;
      }
    }
    if (!ok) return false;
  }
  return true;
}

bool Visibility::line_of_sight(nav::Cell from, std::size_t i) const {
  const Info& in = info_.at(i);
  return los_exempting(from, in.cell, in.exempt);
}

bool Visibility::line_of_sight_to_point(nav::Cell from, const Vec2& point) const {
  std::vector<std::size_t> exempt;
  for (std::size_t j = 0; j < scene_->objects.size(); ++j) {
    const Object& s = scene_->objects[j];
    if (s.role != Role::stationary) continue;
    const Vec3 lo = s.box.min(), hi = s.box.max();
    if (point.x() >= lo.x() && point.x() <= hi.x() && point.y() >= lo.y() && point.y() <= hi.y()) exempt.push_back(j);
  }
  return los_exempting(from, grid_->world_to_cell(point), exempt);
}

bool Visibility::detectable_from(nav::Cell cell, std::size_t i, double max_distance) const {
  const Info& in = info_.at(i);
  if (in.hidden) return false;
  if ((grid_->cell_center(cell) - in.point).norm() > max_distance) return false;
  return line_of_sight(cell, i);
}

bool Visibility::visible(const GridPose& pose, std::size_t i, const SensorOptions& sensor, bool check_fov) const {
  const Info& in = info_.at(i);
  if (in.hidden) return false;
  const Vec2 d = in.point - grid_->cell_center(pose.cell);
  const double dist = d.norm();
  if (dist > sensor.visibility) return false;
  if (check_fov && dist > 1e-9) {
    const double off = std::abs(wrap_angle(std::atan2(d.y(), d.x()) - heading_yaw(pose.heading)));
    if (off > 0.5 * sensor.fov + 1e-9) return false;
  }
  return line_of_sight(pose.cell, i);
}

// --- Rng --------------------------------------------------------------------------------------

std::uint64_t Rng::next() noexcept {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Rng::uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

std::uint64_t Rng::below(std::uint64_t n) noexcept {
  if (n <= 1) return 0;
  // Rejection keeps the draw exactly uniform.
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
  std::uint64_t x = next();
  while (x >= limit) x = next();
  return x % n;
}

std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b) noexcept {
  Rng r(a ^ (b * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull));
  return r.next();
}

std::uint64_t hash_string(std::string_view s) noexcept {
  std::uint64_t h = 1469598103934665603ull;
  for (const char ch : s) {
    h ^= static_cast<unsigned char>(ch);
    h *= 1099511628211ull;
  }
  return h;
}

// --- Simulator --------------------------------------------------------------------------------

Simulator::Simulator(const Scene& truth, const nav::OccupancyGrid& grid, const GridPose& start, SensorOptions sensor,
    MotionModel motion, std::uint64_t seed)
    : truth_(&truth), grid_(&grid), vis_(truth, grid), pose_(start), sensor_(sensor), motion_(motion), rng_(seed) {}

std::vector<Detection> Simulator::look() {
  std::vector<Detection> out;
  for (std::size_t i = 0; i < truth_->objects.size(); ++i) {
    const Object& o = truth_->objects[i];
    if (o.role != Role::movable) continue;
    if (!vis_.visible(pose_, i, sensor_)) continue;
    // One draw per visible object and look, so the miss sequence depends only on what is seen.
    if (sensor_.miss_probability > 0.0 && rng_.uniform() < sensor_.miss_probability) continue;
    const Vec2 p = vis_.floor_point(i);
    out.push_back(Detection{o.id, o.category, Vec3(p.x(), p.y(), o.box.center.z()), o.role});
  }
  return out;
}

bool Simulator::execute(Action a) {
  bool moved = false;
  pose_ = motion_.apply(*grid_, pose_, a, &moved);
  return a != Action::move_ahead || moved;
}

}  // namespace csg::search
