#pragma once
/// @file limits.hpp
/// Size limits applied while reading untrusted input. Exceeding one is a csg::Error with
/// ErrorCode::limit, never an out-of-memory kill. The defaults are far above any real home.

#include <cstddef>

namespace csg {

/// Limits on what a loader or builder accepts. Every loader takes one; the defaults are safe.
struct Limits {
  std::size_t max_file_bytes = std::size_t{1} << 30;  ///< largest input file read into memory (1 GiB)
  std::size_t max_objects = 200'000;                  ///< objects in one scene
  std::size_t max_rooms = 10'000;                     ///< rooms in one scene
  std::size_t max_polygon_vertices = 100'000;         ///< vertices of one room polygon
  std::size_t max_edges = 20'000'000;                 ///< directed edges of one graph
  std::size_t max_text_bytes = 64 * 1024;             ///< one string field (ids, names, texts)
  std::size_t max_ply_vertices = 50'000'000;          ///< vertices claimed by a PLY header
  std::size_t max_ply_faces = 100'000'000;            ///< faces claimed by a PLY header
  std::size_t max_map_cells = 100'000'000;            ///< cells of an occupancy grid / likelihood map
  /// A .gz input may inflate to at most this many times its own size (at least 64 MiB, at most
  /// max_file_bytes): real JSON inflates 5-20x; a gzip bomb is refused after a few MB, not at 1 GiB.
  std::size_t max_inflate_ratio = 100;
  std::size_t max_json_depth = 512;  ///< nesting of arrays / objects in one JSON document
  /// Memory a scene's work may need, estimated before it is allocated (graph edges times the
  /// per-edge width of the model's features and activations; 2 GiB).
  std::size_t max_work_bytes = std::size_t{2} << 30;
};

}  // namespace csg
