#pragma once
/// @file common/graph_summary.hpp (csg-build only; not installed)
/// What csg-build reports per scene and in total: rooms, stationary items (graph nodes), movable
/// objects, Eq. 1 edges by reason, and the ProcTHOR assets the database lacked.

#include <cstddef>
#include <string>

#include "csg/graph.hpp"
#include "csg/io/json.hpp"
#include "csg/io/load.hpp"
#include "csg/scene.hpp"

namespace csg::io {

/// Counts of one scene or a sum of scenes.
struct GraphSummary {
  std::size_t scenes = 0, rooms = 0, stationary = 0, movable = 0, edges = 0;  ///< edges: undirected
  std::size_t distance = 0, receptacle = 0, nearest = 0;  ///< edges by the Eq. 1 clause that made them
  std::size_t unknown_imported = 0, unknown_skipped = 0;

  /// The counts of one scene, its graph and what loading it reported.
  static GraphSummary of(const Scene& scene, const SceneGraph& graph, const SceneInfo& info = {});
  GraphSummary& operator+=(const GraphSummary& other) noexcept;

  /// "rooms R, stationary S, movable M, edges E (distance d, receptacle r, nearest n)", and
  /// ", unknown assets I imported, K skipped" only when some asset was unknown.
  std::string text() const;
  /// {"scene", "input", "rooms", "stationary", "movable", "edges", "reasons", "line" (when > 0),
  /// "unknown_assets" (when some asset was unknown)}.
  ordered_json to_json(const std::string& scene, const std::string& input, std::size_t line = 0) const;
};

}  // namespace csg::io
