#include "csg/viz/localization.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "csg/text/tokenize.hpp"

namespace csg::viz {
namespace {

// A perceptual-ish ramp from transparent blue through red to yellow, for the heat map.
std::string heat_colour(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const int r = static_cast<int>(std::lround(255 * std::min(1.0, 2 * t)));
  const int g = static_cast<int>(std::lround(255 * std::max(0.0, 2 * t - 1)));
  const int b = static_cast<int>(std::lround(255 * std::max(0.0, 1 - 2 * t)));
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", r, g, b);
  return buf;
}

}  // namespace

SvgCanvas scene_canvas(const Scene& scene, double ppm) {
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  auto grow = [&](const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& r : scene.rooms)
    for (const auto& p : r.polygon) grow(p);
  for (const auto& o : scene.objects) {
    grow(Vec2(o.box.min().x(), o.box.min().y()));
    grow(Vec2(o.box.max().x(), o.box.max().y()));
  }
  if (scene.robot) grow(scene.robot->position);
  if (lo.x() > hi.x()) {
    lo = Vec2(0, 0);
    hi = Vec2(1, 1);
  }
  lo -= Vec2(0.5, 0.5);
  hi += Vec2(0.5, 0.5);
  return SvgCanvas(lo, hi, ppm);
}

namespace {

void draw_scene(SvgCanvas& cv, const Scene& scene, const SvgOptions& opts) {
  for (const auto& r : scene.rooms) {
    cv += "<polygon points=\"" + cv.points(r.polygon) + "\" fill=\"#f4f1ea\" stroke=\"#555\" stroke-width=\"2\"/>\n";
    if (!r.polygon.empty()) {
      Vec2 c = Vec2::Zero();
      for (const auto& p : r.polygon) c += p;
      c /= static_cast<double>(r.polygon.size());
      cv += "<text x=\"" + cv.num(cv.x(c.x())) + "\" y=\"" + cv.num(cv.y(c.y())) +
            "\" font-size=\"14\" fill=\"#999\" text-anchor=\"middle\">" + xml_escape(r.type) + "</text>\n";
    }
  }
  for (const auto& o : scene.objects) {
    if (o.role != Role::stationary) continue;
    const Vec3 lo = o.box.min(), hi = o.box.max();
    cv += "<rect x=\"" + cv.num(cv.x(lo.x())) + "\" y=\"" + cv.num(cv.y(hi.y())) + "\" width=\"" +
          cv.num((hi.x() - lo.x()) * cv.pixels_per_metre()) + "\" height=\"" +
          cv.num((hi.y() - lo.y()) * cv.pixels_per_metre()) +
          "\" fill=\"#c9d6e3\" fill-opacity=\"0.5\" stroke=\"#34495e\" stroke-width=\"1\"/>\n";
    if (opts.labels)
      cv += "<text x=\"" + cv.num(cv.x(o.box.center.x())) + "\" y=\"" + cv.num(cv.y(o.box.center.y()) + 3) +
            "\" font-size=\"9\" fill=\"#223\" text-anchor=\"middle\">" + xml_escape(text::normalize_name(o.category)) +
            "</text>\n";
  }
}

void draw_heat_map(SvgCanvas& cv, const nav::LikelihoodMap& map, const SvgOptions& opts) {
  if (map.values.empty() || map.cell_size <= 0) return;
  const int k = std::max(1, static_cast<int>(std::lround(opts.heat_block / map.cell_size)));
  double vmax = 0;
  for (double v : map.values) vmax = std::max(vmax, v);
  if (vmax <= 0) return;
  cv += "<g>\n";
  for (int by = 0; by < map.height; by += k)
    for (int bx = 0; bx < map.width; bx += k) {
      double sum = 0;
      int n = 0;
      for (int y = by; y < std::min(by + k, map.height); ++y)
        for (int x = bx; x < std::min(bx + k, map.width); ++x) {
          sum += map.at({x, y});
          ++n;
        }
      const double t = sum / n / vmax;
      if (t < 0.02) continue;
      const double x0 = map.origin.x() + bx * map.cell_size, y1 = map.origin.y() + (by + k) * map.cell_size;
      cv += "<rect x=\"" + cv.num(cv.x(x0)) + "\" y=\"" + cv.num(cv.y(y1)) + "\" width=\"" +
            cv.num(k * map.cell_size * cv.pixels_per_metre() + 0.5) + "\" height=\"" +
            cv.num(k * map.cell_size * cv.pixels_per_metre() + 0.5) + "\" fill=\"" + heat_colour(t) +
            "\" fill-opacity=\"" + cv.num(0.25 + 0.5 * t) + "\"/>\n";
    }
  cv += "</g>\n";
}

void draw_candidates(SvgCanvas& cv, const std::vector<nav::Region>& regions, std::size_t n) {
  static const char* colours[] = {"#ff00ff", "#ff8c00", "#ffd700"};
  for (std::size_t i = std::min(n, regions.size()); i-- > 0;) {
    const auto& g = regions[i];
    const char* c = colours[std::min<std::size_t>(i, 2)];
    cv += "<circle cx=\"" + cv.num(cv.x(g.point_world.x())) + "\" cy=\"" + cv.num(cv.y(g.point_world.y())) +
          "\" r=\"9\" fill=\"" + c + "\" stroke=\"#000\" stroke-width=\"1.5\"/>\n";
    cv += "<text x=\"" + cv.num(cv.x(g.point_world.x())) + "\" y=\"" + cv.num(cv.y(g.point_world.y()) + 4) +
          "\" font-size=\"11\" font-weight=\"bold\" text-anchor=\"middle\">" + std::to_string(i + 1) + "</text>\n";
  }
}

void draw_robot(SvgCanvas& cv, const Vec2& p, double yaw) {
  const double s = 0.25;
  const Vec2 f(std::cos(yaw), std::sin(yaw)), l(-f.y(), f.x());
  const Vec2 a = p + s * f, b = p - 0.6 * s * f + 0.6 * s * l, c = p - 0.6 * s * f - 0.6 * s * l;
  cv += "<polygon points=\"" + cv.num(cv.x(a.x())) + "," + cv.num(cv.y(a.y())) + " " + cv.num(cv.x(b.x())) + "," +
        cv.num(cv.y(b.y())) + " " + cv.num(cv.x(c.x())) + "," + cv.num(cv.y(c.y())) +
        "\" fill=\"#1f6feb\" stroke=\"#000\"/>\n";
}

void draw_target(SvgCanvas& cv, const Vec3& p) {
  cv += "<circle cx=\"" + cv.num(cv.x(p.x())) + "\" cy=\"" + cv.num(cv.y(p.y())) +
        "\" r=\"7\" fill=\"none\" stroke=\"#00a000\" stroke-width=\"3\"/>\n";
}

void draw_legend(SvgCanvas& cv, const std::vector<std::pair<std::string, std::string>>& entries) {
  int rows = 0;
  for (const auto& [colour, label] : entries) {
    const double y = 16 + 16.0 * rows++;
    cv += "<rect x=\"8\" y=\"" + cv.num(y - 10) + "\" width=\"12\" height=\"12\" fill=\"" + xml_escape(colour) +
          "\" stroke=\"#000\"/><text x=\"26\" y=\"" + cv.num(y) + "\" font-size=\"12\">" + xml_escape(label) +
          "</text>\n";
  }
}

}  // namespace

std::string localization_svg(const LocalizeResult& r, const PreparedScene& ps, const SvgOptions& opts) {
  SvgCanvas c = scene_canvas(*ps.scene, opts.pixels_per_metre);
  draw_scene(c, *ps.scene, opts);
  draw_heat_map(c, r.localization.map, opts);
  for (const auto& o : ps.scene->objects)
    if (o.role == Role::movable && text::normalize_name(o.category) == r.target.category) draw_target(c, o.box.center);
  draw_candidates(c, r.localization.regions, opts.candidates);
  draw_robot(c, r.robot, ps.scene->robot ? ps.scene->robot->yaw : 0.0);
  draw_legend(c, {{"#ff00ff", "top-1"}, {"#ff8c00", "top-2"}, {"#ffd700", "top-3"}, {"#1f6feb", "robot"},
                     {"#00a000", "true " + r.target.category}});
  return c.finish();
}

}  // namespace csg::viz
