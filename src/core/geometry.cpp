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

}  // namespace csg
