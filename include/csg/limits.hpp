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
};

}  // namespace csg
