#include "csg/nav/planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <queue>

namespace csg::nav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt2 = 1.4142135623730951;

struct Step {
  int dx, dy;
  bool diagonal;
};
constexpr Step kSteps[8] = {{1, 0, false}, {-1, 0, false}, {0, 1, false}, {0, -1, false}, {1, 1, true}, {1, -1, true},
    {-1, 1, true}, {-1, -1, true}};

// A move is legal when the target is free and, for a diagonal, both cells it squeezes
// between are free too (no corner cutting).
bool can_move(const OccupancyGrid& g, Cell from, const Step& s) {
  const Cell to{from.x + s.dx, from.y + s.dy};
  if (!g.free(to)) return false;
  if (s.diagonal && (!g.free(Cell{from.x + s.dx, from.y}) || !g.free(Cell{from.x, from.y + s.dy}))) return false;
  return true;
}

struct QItem {
  double key;
  double g;
  std::size_t idx;
  bool operator>(const QItem& o) const { return key > o.key; }
};
using MinQueue = std::priority_queue<QItem, std::vector<QItem>, std::greater<QItem>>;

Path trace(const OccupancyGrid& g, const std::vector<std::int32_t>& parent, std::size_t goal, double length) {
  Path path;
  path.length = length;
  for (std::int64_t i = static_cast<std::int64_t>(goal); i >= 0; i = parent[static_cast<std::size_t>(i)])
    path.cells.push_back(g.cell_of_index(static_cast<std::size_t>(i)));
  std::reverse(path.cells.begin(), path.cells.end());
  return path;
}

}  // namespace

std::optional<Path> astar(const OccupancyGrid& grid, Cell start, Cell goal) {
  if (!grid.free(start) || !grid.free(goal)) return std::nullopt;
  const double c = grid.cell_size();
  auto h = [&](Cell a) {
    const double dx = std::abs(a.x - goal.x), dy = std::abs(a.y - goal.y);
    return c * (std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy));
  };
  std::vector<double> gcost(grid.size(), kInf);
  std::vector<std::int32_t> parent(grid.size(), -1);
  std::vector<std::uint8_t> closed(grid.size(), 0);
  const std::size_t s = grid.index(start), t = grid.index(goal);
  gcost[s] = 0.0;
  MinQueue open;
  open.push({h(start), 0.0, s});
  while (!open.empty()) {
    const QItem cur = open.top();
    open.pop();
    if (closed[cur.idx]) continue;
    closed[cur.idx] = 1;
    if (cur.idx == t) return trace(grid, parent, t, cur.g);
    const Cell u = grid.cell_of_index(cur.idx);
    for (const Step& st : kSteps) {
      if (!can_move(grid, u, st)) continue;
      const Cell nb{u.x + st.dx, u.y + st.dy};
      const std::size_t ni = grid.index(nb);
      if (closed[ni]) continue;
      const double ng = cur.g + (st.diagonal ? kSqrt2 * c : c);
      if (ng < gcost[ni]) {
        gcost[ni] = ng;
        parent[ni] = static_cast<std::int32_t>(cur.idx);
        open.push({ng + h(nb), ng, ni});
      }
    }
  }
  return std::nullopt;
}

DistanceField dijkstra(const OccupancyGrid& grid, Cell source) {
  DistanceField f;
  f.width_ = grid.width();
  f.height_ = grid.height();
  f.source_ = source;
  f.dist_.assign(grid.size(), kInf);
  f.parent_.assign(grid.size(), -1);
  if (!grid.free(source)) return f;
  const double c = grid.cell_size();
  const std::size_t s = grid.index(source);
  f.dist_[s] = 0.0;
  MinQueue q;
  q.push({0.0, 0.0, s});
  while (!q.empty()) {
    const QItem cur = q.top();
    q.pop();
    if (cur.g > f.dist_[cur.idx]) continue;
    const Cell u = grid.cell_of_index(cur.idx);
    for (const Step& st : kSteps) {
      if (!can_move(grid, u, st)) continue;
      const std::size_t ni = grid.index(Cell{u.x + st.dx, u.y + st.dy});
      const double nd = cur.g + (st.diagonal ? kSqrt2 * c : c);
      if (nd < f.dist_[ni]) {
        f.dist_[ni] = nd;
        f.parent_[ni] = static_cast<std::int32_t>(cur.idx);
        q.push({nd, nd, ni});
      }
    }
  }
  return f;
}

double DistanceField::distance(Cell c) const noexcept {
  if (c.x < 0 || c.y < 0 || c.x >= width_ || c.y >= height_) return kInf;
  return dist_[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(c.x)];
}

bool DistanceField::reachable(Cell c) const noexcept { return std::isfinite(distance(c)); }

std::optional<Path> DistanceField::path_to(Cell c) const {
  if (!reachable(c)) return std::nullopt;
  Path path;
  path.length = distance(c);
  const auto W = static_cast<std::size_t>(width_);
  for (std::int64_t i = static_cast<std::int64_t>(static_cast<std::size_t>(c.y) * W + static_cast<std::size_t>(c.x));
       i >= 0; i = parent_[static_cast<std::size_t>(i)]) {
    const auto u = static_cast<std::size_t>(i);
    path.cells.push_back(Cell{static_cast<int>(u % W), static_cast<int>(u / W)});
  }
  std::reverse(path.cells.begin(), path.cells.end());
  return path;
}

std::vector<Cell> sight_cells(Cell a, Cell b) {
  // Walk the cells crossed by the segment between the two centres. With the centres at
  // half-integer coordinates the next crossing is decided exactly in integers: the segment
  // meets the next vertical grid line at t = (ix + ½)/nx and the next horizontal one at
  // t = (iy + ½)/ny.
  std::vector<Cell> out;
  const std::int64_t dx = std::int64_t{b.x} - a.x, dy = std::int64_t{b.y} - a.y;
  const std::int64_t nx = dx < 0 ? -dx : dx, ny = dy < 0 ? -dy : dy;
  const int sx = dx < 0 ? -1 : 1, sy = dy < 0 ? -1 : 1;
  Cell p = a;
  out.push_back(p);
  for (std::int64_t ix = 0, iy = 0; ix < nx || iy < ny;) {
    const std::int64_t decision = (1 + 2 * ix) * ny - (1 + 2 * iy) * nx;
    if (decision == 0) {
      // Exactly through a corner: the two cells beside it are touched too.
      out.push_back(Cell{p.x + sx, p.y});
      out.push_back(Cell{p.x, p.y + sy});
      p.x += sx;
      p.y += sy;
      ++ix;
      ++iy;
    } else if (decision < 0) {
      p.x += sx;
      ++ix;
    } else {
      p.y += sy;
      ++iy;
    }
    out.push_back(p);
  }
  return out;
}

bool line_of_sight(const OccupancyGrid& grid, Cell a, Cell b, SightLayer layer) {
  auto clear = [&](Cell c) { return layer == SightLayer::navigable ? grid.free(c) : !grid.obstacle(c); };
  if (!grid.in_bounds(a) || !grid.in_bounds(b)) return false;
  for (const Cell& c : sight_cells(a, b))
    if (!clear(c)) return false;
  return true;
}

}  // namespace csg::nav
