#include "csg/pipeline/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "csg/text/tokenize.hpp"

namespace csg {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

std::string escape(std::string_view s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\t': case '\n': case '\r': o += ' '; break;
      default:
        // XML 1.0 has no way to write other control characters (NUL, U+0001, ESC): drop them.
        if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) o += c;
    }
  }
  return o;
}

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

SvgCanvas::SvgCanvas(const Scene& scene, const SvgOptions& opts) : opts_(opts), ppm_(opts.pixels_per_metre) {
  min_ = Vec2(1e300, 1e300);
  max_ = Vec2(-1e300, -1e300);
  auto grow = [&](const Vec2& p) {
    min_ = min_.cwiseMin(p);
    max_ = max_.cwiseMax(p);
  };
  for (const auto& r : scene.rooms)
    for (const auto& p : r.polygon) grow(p);
  for (const auto& o : scene.objects) {
    grow(Vec2(o.box.min().x(), o.box.min().y()));
    grow(Vec2(o.box.max().x(), o.box.max().y()));
  }
  if (scene.robot) grow(scene.robot->position);
  if (min_.x() > max_.x()) {
    min_ = Vec2(0, 0);
    max_ = Vec2(1, 1);
  }
  min_ -= Vec2(0.5, 0.5);
  max_ += Vec2(0.5, 0.5);
}

void SvgCanvas::scene(const Scene& scene) {
  for (const auto& r : scene.rooms) {
    std::string pts;
    for (const auto& p : r.polygon) pts += num(sx(p.x())) + "," + num(sy(p.y())) + " ";
    body_ += "<polygon points=\"" + pts + "\" fill=\"#f4f1ea\" stroke=\"#555\" stroke-width=\"2\"/>\n";
    if (!r.polygon.empty()) {
      Vec2 c = Vec2::Zero();
      for (const auto& p : r.polygon) c += p;
      c /= static_cast<double>(r.polygon.size());
      body_ += "<text x=\"" + num(sx(c.x())) + "\" y=\"" + num(sy(c.y())) +
               "\" font-size=\"14\" fill=\"#999\" text-anchor=\"middle\">" + escape(r.type) + "</text>\n";
    }
  }
  for (const auto& o : scene.objects) {
    if (o.role != Role::stationary) continue;
    const Vec3 lo = o.box.min(), hi = o.box.max();
    body_ += "<rect x=\"" + num(sx(lo.x())) + "\" y=\"" + num(sy(hi.y())) + "\" width=\"" + num((hi.x() - lo.x()) * ppm_) +
             "\" height=\"" + num((hi.y() - lo.y()) * ppm_) +
             "\" fill=\"#c9d6e3\" fill-opacity=\"0.5\" stroke=\"#34495e\" stroke-width=\"1\"/>\n";
    if (opts_.labels)
      body_ += "<text x=\"" + num(sx(o.box.center.x())) + "\" y=\"" + num(sy(o.box.center.y()) + 3) +
               "\" font-size=\"9\" fill=\"#223\" text-anchor=\"middle\">" + escape(text::normalize_name(o.category)) +
               "</text>\n";
  }
}

void SvgCanvas::heat_map(const nav::LikelihoodMap& map) {
  if (map.values.empty() || map.cell_size <= 0) return;
  const int k = std::max(1, static_cast<int>(std::lround(opts_.heat_block / map.cell_size)));
  double vmax = 0;
  for (double v : map.values) vmax = std::max(vmax, v);
  if (vmax <= 0) return;
  body_ += "<g>\n";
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
      body_ += "<rect x=\"" + num(sx(x0)) + "\" y=\"" + num(sy(y1)) + "\" width=\"" + num(k * map.cell_size * ppm_ + 0.5) +
               "\" height=\"" + num(k * map.cell_size * ppm_ + 0.5) + "\" fill=\"" + heat_colour(t) +
               "\" fill-opacity=\"" + num(0.25 + 0.5 * t) + "\"/>\n";
    }
  body_ += "</g>\n";
}

void SvgCanvas::candidates(const std::vector<nav::Region>& regions, std::size_t n) {
  static const char* colours[] = {"#ff00ff", "#ff8c00", "#ffd700"};
  for (std::size_t i = std::min(n, regions.size()); i-- > 0;) {
    const auto& g = regions[i];
    const char* c = colours[std::min<std::size_t>(i, 2)];
    body_ += "<circle cx=\"" + num(sx(g.point_world.x())) + "\" cy=\"" + num(sy(g.point_world.y())) +
             "\" r=\"9\" fill=\"" + c + "\" stroke=\"#000\" stroke-width=\"1.5\"/>\n";
    body_ += "<text x=\"" + num(sx(g.point_world.x())) + "\" y=\"" + num(sy(g.point_world.y()) + 4) +
             "\" font-size=\"11\" font-weight=\"bold\" text-anchor=\"middle\">" + std::to_string(i + 1) + "</text>\n";
  }
}

void SvgCanvas::robot(const Vec2& p, double yaw) {
  const double s = 0.25;
  const Vec2 f(std::cos(yaw), std::sin(yaw)), l(-f.y(), f.x());
  const Vec2 a = p + s * f, b = p - 0.6 * s * f + 0.6 * s * l, c = p - 0.6 * s * f - 0.6 * s * l;
  body_ += "<polygon points=\"" + num(sx(a.x())) + "," + num(sy(a.y())) + " " + num(sx(b.x())) + "," + num(sy(b.y())) +
           " " + num(sx(c.x())) + "," + num(sy(c.y())) + "\" fill=\"#1f6feb\" stroke=\"#000\"/>\n";
}

void SvgCanvas::target(const Vec3& p) {
  body_ += "<circle cx=\"" + num(sx(p.x())) + "\" cy=\"" + num(sy(p.y())) +
           "\" r=\"7\" fill=\"none\" stroke=\"#00a000\" stroke-width=\"3\"/>\n";
}

void SvgCanvas::polyline(const std::vector<Vec2>& points, const std::string& colour, double width_m) {
  if (points.empty()) return;
  std::string pts;
  for (const auto& p : points) pts += num(sx(p.x())) + "," + num(sy(p.y())) + " ";
  body_ += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"" + escape(colour) + "\" stroke-width=\"" +
           num(std::max(1.0, width_m * ppm_)) + "\" stroke-linejoin=\"round\"/>\n";
}

void SvgCanvas::legend(const std::vector<std::pair<std::string, std::string>>& entries) {
  for (const auto& [colour, label] : entries) {
    const double y = 16 + 16.0 * legend_rows_++;
    body_ += "<rect x=\"8\" y=\"" + num(y - 10) + "\" width=\"12\" height=\"12\" fill=\"" + escape(colour) +
             "\" stroke=\"#000\"/><text x=\"26\" y=\"" + num(y) + "\" font-size=\"12\">" + escape(label) + "</text>\n";
  }
}

std::string SvgCanvas::finish() const {
  const double w = (max_.x() - min_.x()) * ppm_, h = (max_.y() - min_.y()) * ppm_;
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(w) +
         "\" height=\"" + num(h) + "\" viewBox=\"0 0 " + num(w) + " " + num(h) +
         "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n" + body_ + "</svg>\n";
}

std::string localization_svg(const LocalizeResult& r, const PreparedScene& ps, const SvgOptions& opts) {
  SvgCanvas c(*ps.scene, opts);
  c.scene(*ps.scene);
  c.heat_map(r.localization.map);
  for (const auto& o : ps.scene->objects)
    if (o.role == Role::movable && text::normalize_name(o.category) == r.target.category) c.target(o.box.center);
  c.candidates(r.localization.regions, opts.candidates);
  c.robot(r.robot, ps.scene->robot ? ps.scene->robot->yaw : 0.0);
  c.legend({{"#ff00ff", "top-1"}, {"#ff8c00", "top-2"}, {"#ffd700", "top-3"}, {"#1f6feb", "robot"},
            {"#00a000", "true " + r.target.category}});
  return c.finish();
}

}  // namespace csg
