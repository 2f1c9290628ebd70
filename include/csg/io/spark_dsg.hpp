#pragma once
/// @file io/spark_dsg.hpp
/// Spark-DSG 3D scene graphs (what Hydra writes) in their JSON form, current (`SPARK_DSG_header`,
/// `layer_keys`, `metadata.labelspaces`) and legacy (no header, `layer_ids`), read into a
/// csg::Scene and written back.
///
/// Mapping (docs/importers.md, "Spark-DSG", has every rule):
///  - objects layer (2, partition 0; agents, which share layer 2, are skipped) → objects: id = the
///    node names when they are all set and distinct, else the node symbols ("O(12)"); box = the
///    bounding box (AABB as it is; OBB / RAABB → the axis-aligned box of its rotated corners;
///    `dimensions`, or `max − min` in legacy files); category = the name of `semantic_label` in
///    the label space (the file's `_l2p0`, or the one given); role = the injectable CategoryRole
///    of that name (default stationary); support inferred from the boxes (scan-noise rule);
///  - rooms layer (4, partition 0) → rooms: type = the room label's name in `_l4p0`
///    (canonical_room_type), else "unknown"; floor polygon = the convex hull of its places' (x, y)
///    and of its objects' box footprints;
///  - an object's room: the room of the nearest place (3-D) among those it is linked to; if none
///    of them has a room, of the nearest room-holding places reached through place–place edges;
///    if none is reachable, no room;
///  - Spark-DSG is metric and z-up like libcsg: coordinates are taken as they are.
///
/// Errors name the file and the field (`nodes[12].attributes.bounding_box.dimensions`):
/// Error(parse) for a missing or wrongly typed field, Error(invalid) for negative box sizes, non-
/// finite numbers, duplicate node ids, a node in a layer the file does not declare, or a file
/// without the objects layer; Error(version) for a header of a newer major version.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "csg/io/json.hpp"
#include "csg/io/roles.hpp"
#include "csg/limits.hpp"
#include "csg/scene.hpp"

namespace csg::io {

/// Semantic label → category name.
using LabelNames = std::map<std::int64_t, std::string>;

/// Reads a label file: Hydra's label-space YAML (a top-level `label_names:` list of
/// `{label: N, name: S}` entries, flow or block style; the rest of the file is ignored) or a
/// two-column CSV `label,name` (an optional header row; `#` comments). Chosen by the extension
/// (.yaml / .yml, .csv), else by whether the text has a `label_names:` line.
/// Error(io) if unreadable; Error(parse) naming `line N` and the column for a line that is not
/// an entry or a label that is not an integer; Error(invalid) for an empty name or a label named
/// twice differently.
LabelNames load_label_names(const std::string& path, const Limits& limits = {});
/// The same from text in memory; `file` names it in errors and its extension picks the syntax.
LabelNames parse_label_names(std::string_view text, const std::string& file, const Limits& limits = {});

/// Options of import_spark_dsg().
struct SparkDsgOptions {
  Limits limits;
  std::string scene_id;        ///< default: the file name without .json / .gz
  LabelNames object_labels;    ///< when not empty, names the object labels instead of the file's label space
  CategoryRole category_role;  ///< role of a category; unset = default_category_role()
  std::string room_type;       ///< overrides every room's type
};

/// True for a document that looks like a Spark-DSG graph (a `SPARK_DSG_header`, or `nodes` and
/// `edges` arrays with `layer_ids` or `layer_keys`).
bool is_spark_dsg_document(const json& doc) noexcept;

/// Reads and imports a Spark-DSG JSON file (.json or .json.gz).
Scene import_spark_dsg(const std::string& path, const SparkDsgOptions& opts = {});
/// Imports a parsed Spark-DSG document; `file` names it in errors and gives the default scene id.
Scene import_spark_dsg_json(const json& doc, const std::string& file, const SparkDsgOptions& opts = {});

/// The scene as a current-format Spark-DSG graph (header 1.1.3): objects → object nodes (AABB
/// boxes, `name` = object id, label space `_l2p0` of the categories), rooms → room nodes (label
/// space `_l4p0` of the room types) with one place per polygon vertex, each object linked to the
/// place of its room nearest to it. What the format cannot hold is not written (roles, parents,
/// yaw, openable, asset, robot): importing the file infers them again. A file made by
/// import_spark_dsg() is written so that importing it gives the same scene.
ordered_json spark_dsg_to_json(const Scene& scene);
/// spark_dsg_to_json() written atomically to `path`.
void save_spark_dsg(const Scene& scene, const std::string& path);

}  // namespace csg::io
