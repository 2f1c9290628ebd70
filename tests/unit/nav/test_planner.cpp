// A* and the Dijkstra sweep against an independent brute-force shortest path (Bellman-Ford
// style relaxation until nothing changes), and line of sight against an exact segment /
// closed-square intersection test.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "csg/nav/planner.hpp"

using csg::Vec2;
using namespace csg::nav;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

OccupancyGrid random_grid(int w, int h, double density, unsigned seed, double cell = 0.1) {
  OccupancyGrid g(w, h, cell, Vec2(-1.0, 2.0));
  std::mt19937 rng(seed);
  std::bernoulli_distribution block(density);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) g.set_free(Cell{x, y}, !block(rng));
  return g;
}

// Brute force: repeat full relaxation sweeps over all cells and all 8 moves until stable.
// A diagonal needs both side cells free (the documented no-corner-cutting rule).
std::vector<double> brute_distances(const OccupancyGrid& g, Cell s) {
  const int W = g.width(), H = g.height();
  std::vector<double> d(static_cast<std::size_t>(W) * H, kInf);
  auto at = [&](int x, int y) -> double& { return d[static_cast<std::size_t>(y) * W + x]; };
  if (!g.free(s)) return d;
  at(s.x, s.y) = 0.0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        if (!g.free(Cell{x, y})) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0) continue;
            const int px = x + dx, py = y + dy;  // predecessor
            if (!g.free(Cell{px, py})) continue;
            if (dx != 0 && dy != 0 && (!g.free(Cell{px, y}) || !g.free(Cell{x, py}))) continue;
            const double step = (dx != 0 && dy != 0) ? std::sqrt(2.0) * g.cell_size() : g.cell_size();
            if (at(px, py) + step < at(x, y) - 1e-12) {
              at(x, y) = at(px, py) + step;
              changed = true;
            }
          }
      }
  }
  return d;
}

// Checks that a path is a legal chain of moves whose length is its reported length.
void expect_valid_path(const OccupancyGrid& g, const Path& p, Cell s, Cell t) {
  ASSERT_FALSE(p.cells.empty());
  EXPECT_EQ(p.cells.front(), s);
  EXPECT_EQ(p.cells.back(), t);
  double len = 0.0;
  for (std::size_t i = 0; i < p.cells.size(); ++i) {
    EXPECT_TRUE(g.free(p.cells[i]));
    if (i == 0) continue;
    const int dx = p.cells[i].x - p.cells[i - 1].x, dy = p.cells[i].y - p.cells[i - 1].y;
    ASSERT_LE(std::abs(dx), 1);
    ASSERT_LE(std::abs(dy), 1);
    ASSERT_FALSE(dx == 0 && dy == 0);
    if (dx != 0 && dy != 0) {
      EXPECT_TRUE(g.free(Cell{p.cells[i - 1].x + dx, p.cells[i - 1].y}));
      EXPECT_TRUE(g.free(Cell{p.cells[i - 1].x, p.cells[i - 1].y + dy}));
      len += std::sqrt(2.0) * g.cell_size();
    } else {
      len += g.cell_size();
    }
  }
  EXPECT_NEAR(len, p.length, 1e-9);
}

}  // namespace

TEST(NavPlanner, HandCases) {
  OccupancyGrid g(3, 3, 0.5, Vec2::Zero());
  auto p = astar(g, Cell{0, 0}, Cell{2, 2});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->length, 2 * std::sqrt(2.0) * 0.5, 1e-12);
  EXPECT_EQ(p->cells.size(), 3u);
  p = astar(g, Cell{1, 1}, Cell{1, 1});
  ASSERT_TRUE(p);
  EXPECT_EQ(p->length, 0.0);
  EXPECT_EQ(p->cells.size(), 1u);

  // No corner cutting: with (1,0) blocked, (0,0) -> (1,1) must go round via (0,1).
  OccupancyGrid c(2, 2, 1.0, Vec2::Zero());
  c.set_free(Cell{1, 0}, false);
  p = astar(c, Cell{0, 0}, Cell{1, 1});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->length, 2.0, 1e-12);
  // Both side cells blocked: the diagonal squeeze is forbidden, so unreachable.
  c.set_free(Cell{0, 1}, false);
  EXPECT_FALSE(astar(c, Cell{0, 0}, Cell{1, 1}));
  EXPECT_FALSE(dijkstra(c, Cell{0, 0}).reachable(Cell{1, 1}));

  // A wall with a gap: 5 x 3 grid, column 2 blocked except at the top.
  OccupancyGrid w(5, 3, 1.0, Vec2::Zero());
  w.set_free(Cell{2, 0}, false);
  w.set_free(Cell{2, 1}, false);
  p = astar(w, Cell{0, 0}, Cell{4, 0});
  ASSERT_TRUE(p);
  // The diagonals (1,1)->(2,2) and (2,2)->(3,1) would cut the blocked (2,1), so the path is
  // (0,0) -> (1,2) [√2 + 1], -> (2,2) [1], -> (3,2) [1], -> (4,0) [√2 + 1]: 4 + 2√2.
  EXPECT_NEAR(p->length, 4.0 + 2.0 * std::sqrt(2.0), 1e-12);
  w.set_free(Cell{2, 2}, false);
  EXPECT_FALSE(astar(w, Cell{0, 0}, Cell{4, 0}));

  // Occupied or out-of-grid endpoints.
  EXPECT_FALSE(astar(w, Cell{2, 0}, Cell{0, 0}));
  EXPECT_FALSE(astar(w, Cell{0, 0}, Cell{9, 9}));
  EXPECT_FALSE(dijkstra(w, Cell{2, 0}).reachable(Cell{2, 0}));
}

TEST(NavPlanner, AStarAndDijkstraMatchBruteForceOnRandomGrids) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const double density = 0.1 + 0.06 * seed;  // 16 % .. 46 % blocked: some pairs unreachable
    const OccupancyGrid g = random_grid(23, 17, density, seed);
    std::mt19937 rng(seed * 101);
    std::uniform_int_distribution<int> ux(0, g.width() - 1), uy(0, g.height() - 1);
    for (int src = 0; src < 3; ++src) {
      const Cell s{ux(rng), uy(rng)};
      const std::vector<double> brute = brute_distances(g, s);
      const DistanceField field = dijkstra(g, s);
      for (int y = 0; y < g.height(); ++y)
        for (int x = 0; x < g.width(); ++x) {
          const double b = brute[static_cast<std::size_t>(y) * g.width() + x];
          const double d = field.distance(Cell{x, y});
          if (std::isinf(b)) {
            EXPECT_TRUE(std::isinf(d));
          } else {
            EXPECT_NEAR(d, b, 1e-9);
          }
        }
      int reachable = 0, unreachable = 0;
      for (int t = 0; t < 40; ++t) {
        const Cell goal{ux(rng), uy(rng)};
        const double b = brute[static_cast<std::size_t>(goal.y) * g.width() + goal.x];
        const auto p = astar(g, s, goal);
        if (std::isinf(b)) {
          EXPECT_FALSE(p.has_value());
          EXPECT_FALSE(field.path_to(goal).has_value());
          ++unreachable;
          continue;
        }
        ++reachable;
        ASSERT_TRUE(p.has_value());
        EXPECT_NEAR(p->length, b, 1e-9);
        expect_valid_path(g, *p, s, goal);
        const auto q = field.path_to(goal);
        ASSERT_TRUE(q.has_value());
        EXPECT_NEAR(q->length, b, 1e-9);
        expect_valid_path(g, *q, s, goal);
      }
      (void)reachable;
      (void)unreachable;
    }
  }
}

namespace {

// Exact test: does the segment between the centres of a and b meet the closed square of cell c?
// Work in doubled integer coordinates: centres are odd, cell c spans [2c, 2c + 2].
bool segment_touches_cell(Cell a, Cell b, Cell c) {
  const long long ax = 2LL * a.x + 1, ay = 2LL * a.y + 1, bx = 2LL * b.x + 1, by = 2LL * b.y + 1;
  const long long x0 = 2LL * c.x, x1 = x0 + 2, y0 = 2LL * c.y, y1 = y0 + 2;
  if (std::max(ax, bx) < x0 || std::min(ax, bx) > x1 || std::max(ay, by) < y0 || std::min(ay, by) > y1) return false;
  auto side = [&](long long px, long long py) {
    const long long v = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
    return (v > 0) - (v < 0);
  };
  const int s1 = side(x0, y0), s2 = side(x1, y0), s3 = side(x0, y1), s4 = side(x1, y1);
  // The line misses the square only if all four corners lie strictly on one side.
  return !((s1 > 0 && s2 > 0 && s3 > 0 && s4 > 0) || (s1 < 0 && s2 < 0 && s3 < 0 && s4 < 0));
}

}  // namespace

TEST(NavPlanner, SightCellsAreExactlyTheTouchedCells) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> u(-12, 12);
  for (int t = 0; t < 300; ++t) {
    const Cell a{u(rng), u(rng)};
    Cell b{u(rng), u(rng)};
    if (t % 5 == 0) b = Cell{a.x + (t % 7) - 3, a.y + (t % 7) - 3};  // exact diagonals (corner passes)
    const std::vector<Cell> walk = sight_cells(a, b);
    std::set<std::pair<int, int>> got, want;
    for (const Cell& c : walk) got.insert({c.x, c.y});
    for (int y = std::min(a.y, b.y) - 1; y <= std::max(a.y, b.y) + 1; ++y)
      for (int x = std::min(a.x, b.x) - 1; x <= std::max(a.x, b.x) + 1; ++x)
        if (segment_touches_cell(a, b, Cell{x, y})) want.insert({x, y});
    EXPECT_EQ(got, want) << "a=(" << a.x << "," << a.y << ") b=(" << b.x << "," << b.y << ")";
    EXPECT_EQ(walk.front(), a);
    EXPECT_EQ(walk.back(), b);
  }
}

TEST(NavPlanner, LineOfSightCases) {
  OccupancyGrid g(10, 10, 0.1, Vec2::Zero());
  EXPECT_TRUE(line_of_sight(g, Cell{0, 0}, Cell{9, 9}));
  EXPECT_TRUE(line_of_sight(g, Cell{0, 5}, Cell{9, 5}));
  EXPECT_TRUE(line_of_sight(g, Cell{3, 3}, Cell{3, 3}));
  g.set_free(Cell{5, 5}, false);
  EXPECT_FALSE(line_of_sight(g, Cell{0, 5}, Cell{9, 5}));  // straight through the blocked cell
  EXPECT_TRUE(line_of_sight(g, Cell{0, 4}, Cell{9, 4}));   // the row below is clear
  EXPECT_FALSE(line_of_sight(g, Cell{0, 0}, Cell{9, 9}));  // the diagonal crosses (5,5)
  EXPECT_FALSE(line_of_sight(g, Cell{5, 5}, Cell{0, 0}));  // endpoint blocked
  // Passing exactly through the corner between (5,5) and (6,6): side cells (6,5), (5,6).
  OccupancyGrid h(10, 10, 0.1, Vec2::Zero());
  h.set_free(Cell{6, 5}, false);
  EXPECT_FALSE(line_of_sight(h, Cell{4, 4}, Cell{7, 7}));
  // (0,0) -> (2,1): in cell units the segment runs from (0.5,0.5) to (2.5,1.5); it crosses
  // x = 1 at y = 0.75 (enters (1,0)), y = 1 at x = 1.5 (enters (1,1)), x = 2 at y = 1.25
  // (enters (2,1)). Cells (2,0) and (0,1) are not touched.
  OccupancyGrid m(4, 3, 0.1, Vec2::Zero());
  m.set_free(Cell{2, 0}, false);
  m.set_free(Cell{0, 1}, false);
  EXPECT_TRUE(line_of_sight(m, Cell{0, 0}, Cell{2, 1}));
  m.set_free(Cell{1, 1}, false);
  EXPECT_FALSE(line_of_sight(m, Cell{0, 0}, Cell{2, 1}));
  // Out of the grid: no sight.
  EXPECT_FALSE(line_of_sight(h, Cell{-1, 0}, Cell{4, 2}));
  EXPECT_TRUE(line_of_sight(h, Cell{0, 0}, Cell{4, 2}));
  // Layers: obstacle layer ignores inflation.
  OccupancyGrid k(5, 1, 0.1, Vec2::Zero());
  k.set_free(Cell{2, 0}, false);  // inflated only
  EXPECT_FALSE(line_of_sight(k, Cell{0, 0}, Cell{4, 0}, SightLayer::navigable));
  EXPECT_TRUE(line_of_sight(k, Cell{0, 0}, Cell{4, 0}, SightLayer::obstacle));
  k.set_obstacle(Cell{2, 0}, true);
  EXPECT_FALSE(line_of_sight(k, Cell{0, 0}, Cell{4, 0}, SightLayer::obstacle));
}
