#include "csg/viz/svg.hpp"

#include <cstdio>

namespace csg::viz {

std::string xml_escape(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\t':
      case '\n':
      case '\r': o += ' '; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) o += c;
    }
  }
  return o;
}

std::string svg_number(double v, int decimals) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

SvgCanvas::SvgCanvas(const Vec2& min, const Vec2& max, double pixels_per_metre, const Vec2& offset, int decimals)
    : min_(min), max_(max), offset_(offset), ppm_(pixels_per_metre), decimals_(decimals) {}

std::string SvgCanvas::points(const std::vector<Vec2>& world) const {
  std::string pts;
  for (const Vec2& p : world) pts += num(x(p.x())) + "," + num(y(p.y())) + " ";
  return pts;
}

std::string SvgCanvas::finish(double width, double height) const {
  const double w = width > 0 ? width : (max_.x() - min_.x()) * ppm_ + 2 * offset_.x();
  const double h = height > 0 ? height : (max_.y() - min_.y()) * ppm_ + 2 * offset_.y();
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(w) +
         "\" height=\"" + num(h) + "\" viewBox=\"0 0 " + num(w) + " " + num(h) +
         "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n" + body_ +
         "</svg>\n";
}

}  // namespace csg::viz
