#include "csg/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace csg {

namespace {
double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}
}  // namespace

bool polygon_contains(const Polygon& poly, const Vec2& p, double tol) {
  const std::size_t n = poly.size();
  if (n < 3) return false;
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if (segment_distance(a, b, p) <= tol) return true;
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x();
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

double polygon_area(const Polygon& poly) {
  double s = 0;
  for (std::size_t i = 0, n = poly.size(), j = n ? n - 1 : 0; i < n; j = i++)
    s += poly[j].x() * poly[i].y() - poly[i].x() * poly[j].y();
  return 0.5 * s;
}

double polygon_boundary_distance(const Polygon& poly, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, n = poly.size(), j = n ? n - 1 : 0; i < n; j = i++)
    best = std::min(best, segment_distance(poly[j], poly[i], p));
  return best;
}

Polygon convex_hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(),
      [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return {};
  // A turn counts only if it is more than 1e-6 rad: mesh vertices are float32, and the rounding
  // of a straight wall must not add hull vertices.
  const auto left_turn = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    const Vec2 u = a - o;
    const Vec2 w = b - o;
    return u.x() * w.y() - u.y() * w.x() > 1e-6 * u.norm() * w.norm();
  };
  Polygon h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && !left_turn(h[k - 2], h[k - 1], pts[i])) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && !left_turn(h[k - 2], h[k - 1], pts[i - 1])) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  if (h.size() < 3) return {};
  return h;
}

}  // namespace csg
