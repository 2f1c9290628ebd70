#pragma once
// Hand-made scenes and grids for the search tests.

#include <string>

#include "csg/nav/grid.hpp"
#include "csg/scene.hpp"

namespace csg::search::testing {

/// A movable object whose box centre (the floor point the detector measures to) is (x, y).
inline Object movable(const std::string& id, const std::string& category, double x, double y, double z = 0.8) {
  Object o;
  o.id = id;
  o.category = category;
  o.role = Role::movable;
  o.position = Vec3(x, y, z);
  o.box.center = Vec3(x, y, z);
  o.box.size = Vec3(0.1, 0.1, 0.1);
  return o;
}

/// A stationary item standing on the floor with footprint [x0, x1] × [y0, y1].
inline Object furniture(const std::string& id, const std::string& category, double x0, double y0, double x1, double y1,
    double height = 0.8) {
  Object o;
  o.id = id;
  o.category = category;
  o.role = Role::stationary;
  o.box.center = Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * height);
  o.box.size = Vec3(x1 - x0, y1 - y0, height);
  o.position = Vec3(o.box.center.x(), o.box.center.y(), 0.0);
  return o;
}

/// An all-free grid of w × h cells of 5 cm with the origin at (0, 0): cell (i, j) has its centre
/// at ((i + ½)·0.05, (j + ½)·0.05).
inline nav::OccupancyGrid open_grid(int w, int h) { return nav::OccupancyGrid(w, h, 0.05, Vec2(0.0, 0.0)); }

/// Marks the cells overlapped by a footprint as obstacle and not free (what from_scene does,
/// without inflation).
inline void block(nav::OccupancyGrid& g, double x0, double y0, double x1, double y1) {
  for (int iy = 0; iy < g.height(); ++iy)
    for (int ix = 0; ix < g.width(); ++ix) {
      const double cx0 = ix * 0.05, cy0 = iy * 0.05;
      if (cx0 + 0.05 > x0 && cx0 < x1 && cy0 + 0.05 > y0 && cy0 < y1) {
        g.set_obstacle({ix, iy}, true);
        g.set_free({ix, iy}, false);
      }
    }
}

/// A 6 m × 4 m single room (a kitchen) with its polygon, for from_scene-based tests.
inline Scene room_scene() {
  Scene s;
  s.id = "test_room";
  s.source = "csg-scene";
  Room r;
  r.id = "room0";
  r.type = "kitchen";
  r.polygon = {Vec2(0, 0), Vec2(6, 0), Vec2(6, 4), Vec2(0, 4)};
  s.rooms.push_back(r);
  return s;
}

}  // namespace csg::search::testing
