#include "csg/nav/localize.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "csg/error.hpp"

namespace csg::nav {

namespace {

void check_params(const LocalizeParams& p) {
  auto bad = [](const char* field, const char* what) { throw Error(ErrorCode::invalid, "", field, what); };
  if (!std::isfinite(p.radius) || p.radius <= 0.0) bad("params.radius", "must be a finite number > 0");
  if (!std::isfinite(p.threshold)) bad("params.threshold", "must be finite");
  if (!std::isfinite(p.hyper.w) || p.hyper.w < 0.0) bad("params.hyper.w", "must be a finite number >= 0");
  if (!std::isfinite(p.hyper.alpha) || p.hyper.alpha < 0.0) bad("params.hyper.alpha", "must be a finite number >= 0");
  if (!std::isfinite(p.hyper.beta) || p.hyper.beta < 0.0) bad("params.hyper.beta", "must be a finite number >= 0");
  if (!std::isfinite(p.max_snap)) bad("params.max_snap", "must be finite (negative: 2r)");
}

}  // namespace

std::optional<Hyperparameters> preset_by_name(std::string_view name) {
  if (name == "ai2thor") return Ai2thorPreset{};
  if (name == "procthor_multi_room" || name == "procthor") return ProcthorMultiRoomPreset{};
  if (name == "real_world") return RealWorldPreset{};
  return std::nullopt;
}

LikelihoodMap likelihood_map(
    const std::vector<ItemLikelihood>& items, const OccupancyGrid& grid, const LocalizeParams& params) {
  check_params(params);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const double h = items[i].likelihood;
    if (!std::isfinite(h) || h < 0.0 || h > 1.0)
      throw Error(ErrorCode::invalid, "", "items[" + std::to_string(i) + "].likelihood",
          "must be a number in [0, 1], got " + std::to_string(h));
    if (!items[i].position.allFinite())
      throw Error(ErrorCode::invalid, "", "items[" + std::to_string(i) + "].position", "must be finite");
  }
  LikelihoodMap m;
  m.width = grid.width();
  m.height = grid.height();
  m.cell_size = grid.cell_size();
  m.origin = grid.origin();
  m.values.assign(grid.size(), 0.0);

  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].likelihood >= params.threshold) m.used_items.push_back(i);
  if (m.used_items.empty() && !items.empty()) {
    std::vector<std::size_t> order(items.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
        [&](std::size_t a, std::size_t b) { return items[a].likelihood > items[b].likelihood; });
    order.resize(std::min(order.size(), params.fallback_k));
    m.used_items = order;
    m.fallback = true;
  }
  const std::size_t K = m.used_items.size();
  if (K == 0 || grid.size() == 0) return m;

  const double r = params.radius;
  std::vector<std::uint8_t> reached(grid.size(), 0);
  for (std::size_t i : m.used_items) {
    const ItemLikelihood& it = items[i];
    if (it.likelihood <= 0.0) continue;  // M_i = 0 everywhere
    const Cell lo = grid.world_to_cell(it.position - Vec2::Constant(r));
    const Cell hi = grid.world_to_cell(it.position + Vec2::Constant(r));
    const int x0 = std::max(lo.x, 0), x1 = std::min(hi.x, grid.width() - 1);
    const int y0 = std::max(lo.y, 0), y1 = std::min(hi.y, grid.height() - 1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Cell cell{x, y};
        const double d = (grid.cell_center(cell) - it.position).norm();
        if (d >= r) continue;
        const std::size_t k = grid.index(cell);
        m.values[k] += it.likelihood * (r - d);
        reached[k] = 1;
      }
  }
  const double bonus = params.hyper.w * static_cast<double>(K);
  for (std::size_t k = 0; k < m.values.size(); ++k)
    if (reached[k]) m.values[k] = std::min(1.0, m.values[k] / static_cast<double>(K) + bonus);
  return m;
}

double navigation_cost(
    double weight, double distance, double max_weight, double max_distance, double alpha, double beta) noexcept {
  const double wt = max_weight > 0.0 ? 1.0 - weight / max_weight : 1.0;
  const double dt = max_distance > 0.0 ? distance / max_distance : 0.0;
  return alpha * wt + beta * dt;
}

Localization localize_regions(const std::vector<ItemLikelihood>& items, const OccupancyGrid& grid, const Vec2& robot,
    const LocalizeParams& params) {
  Localization out;
  out.map = likelihood_map(items, grid, params);
  if (!robot.allFinite()) throw Error(ErrorCode::invalid, "", "robot", "robot position must be finite");
  if (grid.size() == 0) return out;

  out.robot_cell = grid.nearest_free(robot);
  if (out.robot_cell) out.distances = dijkstra(grid, *out.robot_cell);

  const double c = grid.cell_size();
  const int side = std::max(1, static_cast<int>(std::lround(2.0 * params.radius / c)));
  const double max_snap = params.max_snap < 0.0 ? 2.0 * params.radius : params.max_snap;

  struct Square {
    Cell first, last;
    double weight;
  };
  std::vector<Square> squares;
  for (int y0 = 0; y0 < grid.height(); y0 += side)
    for (int x0 = 0; x0 < grid.width(); x0 += side) {
      const Cell first{x0, y0};
      const Cell last{std::min(x0 + side, grid.width()) - 1, std::min(y0 + side, grid.height()) - 1};
      double w = 0.0;
      for (int y = first.y; y <= last.y; ++y)
        for (int x = first.x; x <= last.x; ++x) w += out.map.at(Cell{x, y});
      squares.push_back({first, last, w});
    }
  const bool any_weight = std::any_of(squares.begin(), squares.end(), [](const Square& s) { return s.weight > 0.0; });

  std::vector<std::size_t> square_of;  // square index of each kept region, for tie-breaking
  for (std::size_t si = 0; si < squares.size(); ++si) {
    const Square& sq = squares[si];
    if (any_weight && !(sq.weight > 0.0)) continue;
    Region reg;
    reg.first = sq.first;
    reg.last = sq.last;
    reg.center = grid.origin() + Vec2(0.5 * (sq.first.x + sq.last.x + 1) * c, 0.5 * (sq.first.y + sq.last.y + 1) * c);
    reg.weight = sq.weight;
    std::optional<Cell> snapped;
    if (out.robot_cell)
      snapped = grid.nearest_cell(
          reg.center, [&](Cell cell) { return out.distances.reachable(cell); }, max_snap);
    if (!snapped) {
      ++out.dropped_unreachable;
      continue;
    }
    reg.point = *snapped;
    reg.point_world = grid.cell_center(*snapped);
    reg.distance = out.distances.distance(*snapped);
    out.regions.push_back(reg);
    square_of.push_back(si);
  }

  double max_w = 0.0, max_d = 0.0;
  for (const Region& r : out.regions) {
    max_w = std::max(max_w, r.weight);
    max_d = std::max(max_d, r.distance);
  }
  for (Region& r : out.regions)
    r.cost = navigation_cost(r.weight, r.distance, max_w, max_d, params.hyper.alpha, params.hyper.beta);

  std::vector<std::size_t> order(out.regions.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (out.regions[a].weight != out.regions[b].weight) return out.regions[a].weight > out.regions[b].weight;
    return square_of[a] < square_of[b];
  });
  for (std::size_t rank = 0; rank < order.size(); ++rank) out.regions[order[rank]].weight_rank = rank + 1;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Region &ra = out.regions[a], &rb = out.regions[b];
    if (ra.cost != rb.cost) return ra.cost < rb.cost;
    if (ra.weight != rb.weight) return ra.weight > rb.weight;
    return square_of[a] < square_of[b];
  });
  std::vector<Region> sorted;
  sorted.reserve(order.size());
  for (std::size_t i : order) sorted.push_back(out.regions[i]);
  out.regions = std::move(sorted);
  return out;
}

}  // namespace csg::nav
