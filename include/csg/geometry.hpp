#pragma once
/// @file geometry.hpp
/// Small geometric types shared by the scene model, the edge rule and the planner.
///
/// Frame convention of the whole library (and of the csg-scene format): metres, right-handed,
/// **z up**, the floor is the plane z = 0 and map coordinates are (x, y). Importers convert
/// from their source frames (AI2-THOR / Unity is y-up: map (x, y) = Unity (x, z), up = Unity y).

#include <Eigen/Core>
#include <vector>

namespace csg {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// Axis-aligned box: centre and full side lengths (all >= 0).
struct Box {
  Vec3 center = Vec3::Zero();
  Vec3 size = Vec3::Zero();

  Vec3 min() const { return center - 0.5 * size; }
  Vec3 max() const { return center + 0.5 * size; }
  /// True if `p` lies inside the box or on its boundary, grown by `tol` on every side.
  bool contains(const Vec3& p, double tol = 0.0) const {
    return ((p - center).cwiseAbs().array() <= 0.5 * size.array() + tol).all();
  }
  /// Euclidean gap between two boxes (0 if they touch or overlap).
  static double gap(const Box& a, const Box& b) {
    const Vec3 d = ((a.center - b.center).cwiseAbs() - 0.5 * (a.size + b.size)).cwiseMax(0.0);
    return d.norm();
  }
  /// Gap between the boxes' footprints on the floor plane (x, y).
  static double gap_xy(const Box& a, const Box& b) {
    const Vec2 d = ((a.center.head<2>() - b.center.head<2>()).cwiseAbs() - 0.5 * (a.size.head<2>() + b.size.head<2>()))
                       .cwiseMax(0.0);
    return d.norm();
  }
  /// Smallest box containing both.
  static Box merge(const Box& a, const Box& b) {
    const Vec3 lo = a.min().cwiseMin(b.min());
    const Vec3 hi = a.max().cwiseMax(b.max());
    return Box{0.5 * (lo + hi), hi - lo};
  }
};

/// A simple polygon on the floor plane, vertices in order (either orientation), not closed.
using Polygon = std::vector<Vec2>;

/// Even-odd point-in-polygon test; points on an edge count as inside.
bool polygon_contains(const Polygon& poly, const Vec2& p, double tol = 1e-9);

/// Signed area (positive when counter-clockwise).
double polygon_area(const Polygon& poly);

/// Distance from `p` to the polygon's boundary (0 on it).
double polygon_boundary_distance(const Polygon& poly, const Vec2& p);

/// Convex hull (Andrew's monotone chain), counter-clockwise from the lowest (x, then y) point,
/// without repeating it. A turn counts only when it exceeds 1e-6 rad, so float-rounded points
/// of a straight edge add no vertices; the hull of a hull's vertices is the same polygon. Fewer
/// than 3 distinct or only collinear points give an empty polygon.
Polygon convex_hull(std::vector<Vec2> points);

}  // namespace csg
