#pragma once
/// @file io/ply.hpp
/// A small, defensive reader for the vertices of Stanford PLY meshes (the ScanNet
/// `<scan>_vh_clean_2.ply` files are `binary_little_endian 1.0`).
///
/// Only what the importers need is kept (vertex positions and the face count), but every element
/// of the file is walked, so a file whose header promises more data than it holds is rejected
/// instead of silently read short. Nothing is allocated from a header count before the count has
/// been checked against the limits and against the bytes that are actually there.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "csg/limits.hpp"

namespace csg::io {

/// What read_ply() keeps of a mesh.
struct PlyMesh {
  std::vector<Eigen::Vector3f> vertices;  ///< `x y z` of every vertex, in file order
  std::size_t face_count = 0;             ///< number of `face` elements (0 if the file has none)
};

/// Reads the vertices of a PLY file: `ascii 1.0`, `binary_little_endian 1.0` or
/// `binary_big_endian 1.0`; scalar types char/uchar/short/ushort/int/uint/float/double (and
/// their int8 ... float64 aliases); any other elements and properties are skipped.
///
/// Errors (all name the file and a field such as `header.element vertex` or `vertex[12].x`):
/// - Error(parse): no `ply` magic, unknown format, missing `end_header`, unknown property type,
///   no `vertex` element or no `x`/`y`/`z` property in it, a number that does not parse, or data
///   shorter than the header says ("truncated").
/// - Error(limit): more vertices than Limits::max_ply_vertices, more faces (or other elements)
///   than Limits::max_ply_faces; checked before anything is allocated.
/// - Error(invalid): a non-finite coordinate, a face index outside [0, vertex count).
/// - Error(unsupported): a format version other than 1.0.
/// - Error(io) / Error(limit): as csg::io::read_file for a missing or too large file.
PlyMesh read_ply(const std::string& path, const Limits& limits = {});

/// read_ply() on bytes already in memory; `file` is only used in error messages.
PlyMesh read_ply_buffer(std::string_view bytes, const std::string& file, const Limits& limits = {});

}  // namespace csg::io
