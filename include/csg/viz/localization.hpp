#pragma once
/// @file viz/localization.hpp
/// Pictures of a localization, as in the paper's localization figure: rooms, stationary items,
/// the likelihood map (Eq. 5) as a heat map, the top-1 / top-2 / top-3 candidate points
/// (magenta, orange, yellow), the robot, and the target's true position when the scene has it.

#include <string>
#include <vector>

#include "csg/pipeline/localize.hpp"
#include "csg/viz/svg.hpp"

namespace csg::viz {

/// Drawing options.
struct SvgOptions {
  double pixels_per_metre = 60.0;
  double heat_block = 0.1;  ///< heat-map block side (m): cells are averaged into blocks
  bool labels = true;       ///< item category labels
  std::size_t candidates = 3;
};

/// A canvas over the scene's rooms and objects (and robot) plus a 0.5 m margin.
SvgCanvas scene_canvas(const Scene& scene, double pixels_per_metre);

/// The localization figure for `r` (a whole SVG document).
std::string localization_svg(const LocalizeResult& r, const PreparedScene& scene, const SvgOptions& opts = {});

}  // namespace csg::viz
