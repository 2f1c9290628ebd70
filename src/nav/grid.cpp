#include "csg/nav/grid.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <string>

#include "csg/error.hpp"

namespace csg::nav {

namespace {

// Large but finite, so the envelope arithmetic of the distance transform never sees inf - inf.
constexpr double kFar = 1e30;
// Points this close (metres) to a room's boundary count as inside it.
constexpr double kEdgeTol = 1e-9;

bool is_floor_category(const std::string& category) {
  std::string s;
  for (char ch : category) s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
  return s == "floor";
}

// Exact 1-D squared Euclidean distance transform of a sampled function (lower envelope of
// parabolas rooted at every sample). `f` is read, `d` written; `v`, `z` are scratch.
void edt_1d(const double* f, double* d, int n, std::vector<int>& v, std::vector<double>& z) {
  if (n <= 0) return;
  v.assign(static_cast<std::size_t>(n), 0);
  z.assign(static_cast<std::size_t>(n) + 1, 0.0);
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  auto meet = [&](int q, int p) { return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p)); };
  for (int q = 1; q < n; ++q) {
    double s = meet(q, v[static_cast<std::size_t>(k)]);
    // z[0] = -inf stops the loop at k = 0.
    while (s <= z[static_cast<std::size_t>(k)]) {
      --k;
      s = meet(q, v[static_cast<std::size_t>(k)]);
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = s;
    z[static_cast<std::size_t>(k) + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(k) + 1] < q) ++k;
    const int p = v[static_cast<std::size_t>(k)];
    d[q] = double(q - p) * (q - p) + f[p];
  }
}

void check_finite_option(double value, const char* field, const std::string& file, bool allow_zero) {
  if (!std::isfinite(value) || value < 0.0 || (!allow_zero && value == 0.0))
    throw Error(
        ErrorCode::invalid, file, field, std::string("must be a finite number ") + (allow_zero ? ">= 0" : "> 0"));
}

}  // namespace

OccupancyGrid::OccupancyGrid(int width, int height, double cell_size, const Vec2& origin, const Limits& limits)
    : width_(width), height_(height), cell_(cell_size), origin_(origin) {
  if (!std::isfinite(cell_size) || cell_size <= 0.0)
    throw Error(ErrorCode::invalid, "", "cell_size", "must be a finite number > 0");
  if (width < 0 || height < 0) throw Error(ErrorCode::invalid, "", "width", "grid sizes must be >= 0");
  if (!origin.allFinite()) throw Error(ErrorCode::invalid, "", "origin", "must be finite");
  const double cells = double(width) * double(height);
  // The planners index cells with 32-bit predecessors, whatever the configured limit.
  if (cells > double(limits.max_map_cells) || cells > 2147483647.0)
    throw Error(ErrorCode::limit, "", "cells",
        "grid of " + std::to_string(width) + " x " + std::to_string(height) + " cells exceeds max_map_cells (" +
            std::to_string(limits.max_map_cells) + ")");
  free_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 1);
  obstacle_.assign(free_.size(), 0);
}

void OccupancyGrid::set_free(Cell c, bool is_free) noexcept {
  if (in_bounds(c)) free_[index(c)] = is_free ? 1 : 0;
}

void OccupancyGrid::set_obstacle(Cell c, bool is_obstacle) noexcept {
  if (in_bounds(c)) obstacle_[index(c)] = is_obstacle ? 1 : 0;
}

std::size_t OccupancyGrid::free_count() const noexcept {
  return static_cast<std::size_t>(std::count(free_.begin(), free_.end(), std::uint8_t{1}));
}

Vec2 OccupancyGrid::cell_center(Cell c) const noexcept {
  return origin_ + Vec2((c.x + 0.5) * cell_, (c.y + 0.5) * cell_);
}

Cell OccupancyGrid::world_to_cell(const Vec2& p) const noexcept {
  // Saturate far away so the int conversion is always defined.
  constexpr double kMax = 1 << 30;
  auto conv = [&](double v, double o) {
    double q = std::floor((v - o) / cell_);
    if (!(q > -kMax)) q = -kMax;  // also catches NaN
    if (q > kMax) q = kMax;
    return static_cast<int>(q);
  };
  return Cell{conv(p.x(), origin_.x()), conv(p.y(), origin_.y())};
}

std::optional<Cell> OccupancyGrid::nearest_cell(
    const Vec2& p, const std::function<bool(Cell)>& pred, double max_dist) const {
  if (width_ == 0 || height_ == 0 || !p.allFinite()) return std::nullopt;
  // Ring search around the cell of p projected onto the grid: for a point q inside the grid
  // box, a cell at Chebyshev ring k has its centre at least (k - 0.5) cells from q, and the
  // distance from p is at least the distance from its projection q.
  const Vec2 lo = cell_center(Cell{0, 0});
  const Vec2 hi = cell_center(Cell{width_ - 1, height_ - 1});
  const Vec2 q = p.cwiseMax(lo).cwiseMin(hi);
  Cell c0 = world_to_cell(q);
  c0.x = std::clamp(c0.x, 0, width_ - 1);
  c0.y = std::clamp(c0.y, 0, height_ - 1);
  std::optional<Cell> best;
  double best_d = std::numeric_limits<double>::infinity();
  const int kmax = std::max(width_, height_);
  auto consider = [&](Cell c) {
    if (!in_bounds(c) || !pred(c)) return;
    const double d = (cell_center(c) - p).norm();
    if (d > max_dist) return;
    if (d < best_d || (d == best_d && best && (c.y < best->y || (c.y == best->y && c.x < best->x)))) {
      best_d = d;
      best = c;
    }
  };
  for (int k = 0; k <= kmax; ++k) {
    const double bound = (k - 0.5) * cell_;
    if (bound > best_d || bound > max_dist) break;
    if (k == 0) {
      consider(c0);
      continue;
    }
    for (int dx = -k; dx <= k; ++dx) {
      consider(Cell{c0.x + dx, c0.y - k});
      consider(Cell{c0.x + dx, c0.y + k});
    }
    for (int dy = -k + 1; dy <= k - 1; ++dy) {
      consider(Cell{c0.x - k, c0.y + dy});
      consider(Cell{c0.x + k, c0.y + dy});
    }
  }
  return best;
}

std::optional<Cell> OccupancyGrid::nearest_free(const Vec2& p, double max_dist) const {
  return nearest_cell(
      p, [this](Cell c) { return free(c); }, max_dist);
}

bool is_floor_obstacle(const Scene& scene, const Object& o, double floor_tolerance) {
  if (o.role != Role::stationary || is_floor_category(o.category)) return false;
  if (!(o.box.size.x() > 0.0 || o.box.size.y() > 0.0)) return false;
  if (!(o.box.min().z() <= floor_tolerance)) return false;
  if (!o.parent.empty()) {
    const Object* parent = scene.find_object(o.parent);
    if (parent && parent->role == Role::stationary && !is_floor_category(parent->category)) return false;
  }
  return true;
}

OccupancyGrid OccupancyGrid::from_scene(const Scene& scene, const GridOptions& opt, const std::string& file) {
  check_finite_option(opt.cell_size, "options.cell_size", file, false);
  check_finite_option(opt.robot_radius, "options.robot_radius", file, true);
  if (!std::isfinite(opt.floor_tolerance))
    throw Error(ErrorCode::invalid, file, "options.floor_tolerance", "must be finite");
  const double c = opt.cell_size;

  // --- free-space polygons --------------------------------------------------------------
  auto footprint_bounds = [&](auto&& select, Vec2& lo, Vec2& hi) {
    bool any = false;
    lo = Vec2::Constant(std::numeric_limits<double>::infinity());
    hi = -lo;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const Object& o = scene.objects[i];
      if (!select(o)) continue;
      const Vec3 mn = o.box.min(), mx = o.box.max();
      if (!mn.allFinite() || !mx.allFinite())
        throw Error(ErrorCode::invalid, file, "objects[" + std::to_string(i) + "].box", "non-finite box");
      lo = lo.cwiseMin(mn.head<2>());
      hi = hi.cwiseMax(mx.head<2>());
      any = true;
    }
    return any;
  };
  auto rect = [](const Vec2& lo, const Vec2& hi) {
    return Polygon{lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())};
  };
  std::vector<Polygon> polys;
  for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
    const Room& room = scene.rooms[r];
    if (room.polygon.size() >= 3) {
      for (std::size_t v = 0; v < room.polygon.size(); ++v)
        if (!room.polygon[v].allFinite())
          throw Error(ErrorCode::invalid, file, "rooms[" + std::to_string(r) + "].polygon[" + std::to_string(v) + "]",
              "non-finite vertex");
      polys.push_back(room.polygon);
    } else {
      Vec2 lo, hi;
      if (footprint_bounds([&](const Object& o) { return o.room == room.id; }, lo, hi)) polys.push_back(rect(lo, hi));
    }
  }
  if (scene.rooms.empty()) {
    Vec2 lo, hi;
    if (footprint_bounds([](const Object&) { return true; }, lo, hi)) polys.push_back(rect(lo, hi));
  }
  if (polys.empty())
    throw Error(ErrorCode::invalid, file, "rooms",
        "the scene has no room polygon and no object footprint to bound its free space");

  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Polygon& poly : polys)
    for (const Vec2& v : poly) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  // Cell centres on multiples of c, one outside cell of margin on every side.
  const double ix0 = std::floor(lo.x() / c) - 1.0, iy0 = std::floor(lo.y() / c) - 1.0;
  const double ix1 = std::ceil(hi.x() / c) + 1.0, iy1 = std::ceil(hi.y() / c) + 1.0;
  const double wd = ix1 - ix0 + 1.0, hd = iy1 - iy0 + 1.0;
  if (!(wd * hd <= double(opt.limits.max_map_cells)) || wd > 1e9 || hd > 1e9)
    throw Error(ErrorCode::limit, file, "rooms",
        "the floor spans " + std::to_string(hi.x() - lo.x()) + " x " + std::to_string(hi.y() - lo.y()) +
            " m: " + std::to_string(wd) + " x " + std::to_string(hd) + " cells of " + std::to_string(c) +
            " m, more than max_map_cells (" + std::to_string(opt.limits.max_map_cells) +
            "); is a coordinate wrong (metres are expected)?");
  OccupancyGrid g(static_cast<int>(wd), static_cast<int>(hd), c, Vec2((ix0 - 0.5) * c, (iy0 - 0.5) * c), opt.limits);
  const int W = g.width_, H = g.height_;

  // --- rasterise the rooms (scanline through cell centres, even-odd per polygon) ---------
  std::vector<std::uint8_t> inside(g.size(), 0);
  std::vector<double> xs;
  for (const Polygon& poly : polys) {
    double pylo = std::numeric_limits<double>::infinity(), pyhi = -pylo;
    for (const Vec2& v : poly) {
      pylo = std::min(pylo, v.y());
      pyhi = std::max(pyhi, v.y());
    }
    const int r0 = std::max(0, static_cast<int>(std::floor((pylo - g.origin_.y()) / c - 0.5)));
    const int r1 = std::min(H - 1, static_cast<int>(std::ceil((pyhi - g.origin_.y()) / c - 0.5)));
    for (int iy = r0; iy <= r1; ++iy) {
      // Centres on the boundary count as inside (as polygon_contains): scan just below and
      // just above the row and widen each span by the same tolerance.
      for (const double dy : {-kEdgeTol, kEdgeTol}) {
        const double y = g.origin_.y() + (iy + 0.5) * c + dy;
        xs.clear();
        for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
          const Vec2& p = poly[i];
          const Vec2& q = poly[(i + 1) % n];
          if ((p.y() <= y) != (q.y() <= y)) xs.push_back(p.x() + (y - p.y()) * (q.x() - p.x()) / (q.y() - p.y()));
        }
        std::sort(xs.begin(), xs.end());
        for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
          const double fa = std::ceil((xs[k] - kEdgeTol - g.origin_.x()) / c - 0.5);
          const double fb = std::floor((xs[k + 1] + kEdgeTol - g.origin_.x()) / c - 0.5);
          const int a = static_cast<int>(std::max(0.0, fa));
          const int b = static_cast<int>(std::min(double(W - 1), fb));
          for (int ix = a; ix <= b; ++ix) inside[static_cast<std::size_t>(iy) * W + ix] = 1;
        }
      }
    }
  }
  for (std::size_t i = 0; i < g.size(); ++i) g.obstacle_[i] = inside[i] ? 0 : 1;

  // --- obstacle footprints, rasterised conservatively (every cell they overlap) ----------
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    if (!is_floor_obstacle(scene, o, opt.floor_tolerance)) continue;
    const Vec3 mn = o.box.min(), mx = o.box.max();
    if (!mn.allFinite() || !mx.allFinite())
      throw Error(ErrorCode::invalid, file, "objects[" + std::to_string(i) + "].box", "non-finite box");
    const double fx0 = std::floor((mn.x() - g.origin_.x()) / c), fx1 = std::floor((mx.x() - g.origin_.x()) / c);
    const double fy0 = std::floor((mn.y() - g.origin_.y()) / c), fy1 = std::floor((mx.y() - g.origin_.y()) / c);
    if (fx1 < 0 || fy1 < 0 || fx0 > W - 1 || fy0 > H - 1) continue;
    const int x0 = static_cast<int>(std::max(0.0, fx0)), x1 = static_cast<int>(std::min(double(W - 1), fx1));
    const int y0 = static_cast<int>(std::max(0.0, fy0)), y1 = static_cast<int>(std::min(double(H - 1), fy1));
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) g.obstacle_[static_cast<std::size_t>(iy) * W + ix] = 1;
  }

  // --- inflation: squared distance (in cells) to the nearest obstacle cell centre --------
  std::vector<double> f(g.size()), d(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) f[i] = g.obstacle_[i] ? 0.0 : kFar;
  std::vector<int> v;
  std::vector<double> z, col_in(static_cast<std::size_t>(H)), col_out(static_cast<std::size_t>(H));
  for (int ix = 0; ix < W; ++ix) {
    for (int iy = 0; iy < H; ++iy) col_in[iy] = f[static_cast<std::size_t>(iy) * W + ix];
    edt_1d(col_in.data(), col_out.data(), H, v, z);
    for (int iy = 0; iy < H; ++iy) f[static_cast<std::size_t>(iy) * W + ix] = col_out[iy];
  }
  for (int iy = 0; iy < H; ++iy)
    edt_1d(&f[static_cast<std::size_t>(iy) * W], &d[static_cast<std::size_t>(iy) * W], W, v, z);
  // Free iff the robot disk around the centre stays clear of every obstacle cell: the
  // obstacle's edge may be half a cell nearer than its cell centre.
  const double need = opt.robot_radius / c + 0.5;
  const double need2 = need * need;
  for (std::size_t i = 0; i < g.size(); ++i) g.free_[i] = (!g.obstacle_[i] && d[i] >= need2) ? 1 : 0;
  return g;
}

}  // namespace csg::nav
