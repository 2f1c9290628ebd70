#pragma once
/// @file viz/svg.hpp
/// The one SVG canvas of libcsg: a world rectangle in metres (y up) drawn at a fixed scale into
/// an SVG document (y down), with the escaping and number formatting every picture shares —
/// localization figures (viz/localization.hpp), search trajectories (search/episodes.hpp) and
/// learning curves (viz/learning_curve.hpp).

#include <string>
#include <string_view>
#include <vector>

#include "csg/geometry.hpp"

namespace csg::viz {

/// `s` as XML character data or attribute value: & < > " escaped, tab / newline / carriage return
/// as spaces, other control characters (which XML 1.0 cannot carry) dropped.
std::string xml_escape(std::string_view s);

/// `v` with `decimals` digits after the point (printf "%.*f").
std::string svg_number(double v, int decimals = 1);

/// An SVG document built element by element. World coordinates go through x() / y(); pixel
/// coordinates (legends, titles) are used as they are.
class SvgCanvas {
 public:
  /// A canvas showing [min, max] at `pixels_per_metre`, shifted by `offset` pixels (room for a
  /// title above the drawing), numbers written with `decimals` digits.
  SvgCanvas(
      const Vec2& min, const Vec2& max, double pixels_per_metre, const Vec2& offset = Vec2::Zero(), int decimals = 1);

  double x(double wx) const noexcept { return offset_.x() + (wx - min_.x()) * ppm_; }
  double y(double wy) const noexcept { return offset_.y() + (max_.y() - wy) * ppm_; }  // SVG y grows downwards
  double length(double metres) const noexcept { return metres * ppm_; }
  double pixels_per_metre() const noexcept { return ppm_; }
  const Vec2& min() const noexcept { return min_; }
  const Vec2& max() const noexcept { return max_; }
  /// A number as this canvas writes it.
  std::string num(double v) const { return svg_number(v, decimals_); }

  /// Appends SVG markup (one or more whole elements).
  SvgCanvas& operator+=(std::string_view markup) {
    body_ += markup;
    return *this;
  }
  /// `points` (world) as "x,y x,y ... " in pixels.
  std::string points(const std::vector<Vec2>& world) const;

  /// The whole document of `width` x `height` pixels (0: the drawing's size plus the offset on
  /// both sides), white background, the elements in the order added.
  std::string finish(double width = 0, double height = 0) const;

 private:
  Vec2 min_, max_, offset_;
  double ppm_;
  int decimals_;
  std::string body_;
};

}  // namespace csg::viz
