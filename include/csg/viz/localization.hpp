#pragma once
/// @file pipeline/svg.hpp
/// Pictures of a localization, as in the paper's localization figure: rooms, stationary items,
/// the likelihood map (Eq. 5) as a heat map, the top-1 / top-2 / top-3 candidate points
/// (magenta, orange, yellow), the robot, and the target's true position when the scene has it.

#include <string>
#include <vector>

#include "csg/geometry.hpp"
#include "csg/pipeline/localize.hpp"

namespace csg {

/// Drawing options.
struct SvgOptions {
  double pixels_per_metre = 60.0;
  double heat_block = 0.1;   ///< heat-map block side (m): cells are averaged into blocks
  bool labels = true;        ///< item category labels
  std::size_t candidates = 3;
};

/// Builds an SVG document incrementally (used by localization and search pictures).
class SvgCanvas {
 public:
  /// A canvas covering the scene's rooms and objects plus a margin.
  SvgCanvas(const Scene& scene, const SvgOptions& opts);
  void scene(const Scene& scene);                  ///< rooms, then stationary items
  void heat_map(const nav::LikelihoodMap& map);    ///< the map's values, max-normalised
  void candidates(const std::vector<nav::Region>& regions, std::size_t n);
  void robot(const Vec2& p, double yaw);
  void target(const Vec3& p);                      ///< a true target position (green ring)
  void polyline(const std::vector<Vec2>& points, const std::string& colour, double width_m);
  void legend(const std::vector<std::pair<std::string, std::string>>& entries);  ///< (colour, text)
  std::string finish() const;

 private:
  double sx(double x) const { return (x - min_.x()) * ppm_; }
  double sy(double y) const { return (max_.y() - y) * ppm_; }  // SVG y grows downwards
  SvgOptions opts_;
  double ppm_;
  Vec2 min_, max_;
  std::string body_;
  int legend_rows_ = 0;
};

/// The localization figure for `r` (a whole SVG document).
std::string localization_svg(const LocalizeResult& r, const PreparedScene& scene, const SvgOptions& opts = {});

}  // namespace csg
