#pragma once
/// @file io/scannet.hpp
/// Importer for ScanNet v2 scan exports: one csg::Object per aggregated
/// instance, its centroid and axis-aligned box computed from the instance's mesh vertices after
/// the scan's axis alignment, its category through `scannetv2-labels.combined.tsv`, its role from
/// a documented class list (data/scannet/roles.json) and support relations inferred from the boxes.
///
/// Inputs per scan (the names ScanNet uses):
/// - `<scan>.aggregation.json`: `{"sceneId", "segGroups": [{"id", "objectId", "segments": [..], "label"}]}`
/// - `<scan>_vh_clean_2.0.010000.segs.json`: `{"sceneId", "params", "segIndices": [segment id per vertex]}`
/// - `<scan>_vh_clean_2.ply`: the mesh (binary little-endian; only the vertices are used)
/// - `<scan>.txt` (optional): `axisAlignment = <16 numbers, row-major 4x4>`, `sceneType = Kitchen`
/// - `scannetv2-labels.combined.tsv` (or v1 `scannet-labels.combined.tsv`): raw_category -> category, nyu40id,
/// nyu40class
///
/// ScanNet is already metric and z-up, so the only transform is the axis alignment.
/// See docs/importers.md, section "ScanNet", for every decision made here.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "csg/limits.hpp"
#include "csg/scene.hpp"
#include "csg/support.hpp"

namespace csg::io {

/// One row of `scannetv2-labels.combined.tsv`.
struct ScanNetLabel {
  int id = 0;                ///< the ScanNet label id (column `id`)
  std::string raw_category;  ///< the label annotators typed ("books", "kitchen cabinets")
  std::string category;      ///< its normalised form ("book", "kitchen cabinet")
  int nyu40id = 0;           ///< NYUv2 40-class id (1 = wall ... 40 = otherprop); 0 = none (an empty field)
  std::string nyu40class;    ///< NYUv2 40-class name ("books", "cabinet", "otherprop")
};

/// The ScanNet label map: raw annotation label -> normalised category and NYU40 class.
class ScanNetLabelMap {
 public:
  /// Reads the tab-separated label map, v2 or v1. A v2 header (it has a raw_category column) must
  /// name, in any order, at least id, raw_category, category, nyu40id and nyu40class. A v1 header
  /// (`[id] category count nyuId nyu40id ...`, no raw_category) must name category and nyu40id
  /// (without an id column a row's id is its line number): its category is the raw label and
  /// the category alike, and without a nyu40class column the structure classes come from nyu40id
  /// (1 wall, 2 floor, 22 ceiling). An empty nyu40id is a label without an NYU40 class (nyu40id
  /// 0): the real v1 map of 2017 has such rows, kept with their other columns; columns missing at
  /// the end of a row are empty. Other columns are ignored; fields are trimmed; CRLF line ends
  /// are accepted.
  /// Throws Error(io) if unreadable, Error(parse) naming `line N.<column>` for a missing column or
  /// an id or nyu40id that is no integer, Error(invalid) for a duplicate raw_category or a map of
  /// no rows, Error(limit) for a field longer than Limits::max_text_bytes or more rows than
  /// Limits::max_objects.
  static ScanNetLabelMap load(const std::string& tsv_path, const Limits& limits = {});
  /// Same, from text already in memory (`file` names it in errors).
  static ScanNetLabelMap parse(std::string_view text, const std::string& file, const Limits& limits = {});

  /// The row whose raw_category is `raw` (exact match after trimming), or nullptr if unknown.
  const ScanNetLabel* find(std::string_view raw) const;
  bool has(std::string_view raw) const { return find(raw) != nullptr; }
  std::size_t size() const noexcept { return rows_.size(); }
  /// 2 for a v2 map (a raw_category column), 1 for a v1 map.
  int version() const noexcept { return version_; }

 private:
  std::unordered_map<std::string, ScanNetLabel> rows_;
  int version_ = 2;
};

/// The files of one scan. `aggregation`, `segs`, `ply` and `label_map` are required.
struct ScanNetInputs {
  std::string aggregation;  ///< `<scan>.aggregation.json`
  std::string segs;         ///< `<scan>_vh_clean_2.0.010000.segs.json`
  std::string ply;          ///< `<scan>_vh_clean_2.ply`
  std::string label_map;    ///< `scannetv2-labels.combined.tsv`
  std::string info_txt;     ///< optional `<scan>.txt` (axisAlignment, sceneType); empty = none
  /// Overrides the alignment in `info_txt` (e.g. from referit3d's scans_axis_alignment_matrices.json).
  std::optional<Eigen::Matrix4d> axis_alignment;
};

/// Options of import_scannet().
struct ScanNetOptions {
  Limits limits;
  /// Scene id; empty = the aggregation's `sceneId` without its "scannet." prefix, else the scan
  /// name taken from the aggregation file name.
  std::string scene_id;
  /// Apply the axis alignment (p' = A p). Off: the raw scan frame is kept.
  bool align = true;
  /// A roles file in the format of data/scannet/roles.json; empty = the built-in list, which is
  /// the same list (a test keeps the two equal).
  std::string roles_path;
  /// Keep instances whose NYU40 class is wall, floor or ceiling as stationary objects. Off by
  /// default: they are room structure, not furniture, and their vertices still shape the room.
  bool keep_structure = false;
  /// Infer on/in relations from the boxes with csg::infer_support (support.hpp).
  bool infer_support = true;
  /// The options of that inference: the scan-noise rule, since scanned boxes overlap their supporters.
  SupportOptions support = [] {
    SupportOptions s;
    s.scan_noise = true;
    return s;
  }();
};

/// The files of a ScanNet scan folder `<...>/<scan>/`: `<scan>.aggregation.json`,
/// `<scan>_vh_clean_2.0.010000.segs.json`, `<scan>_vh_clean_2.ply` and, if present, `<scan>.txt`.
/// Throws Error(io) naming the first required file that does not exist.
ScanNetInputs scannet_inputs_from_folder(const std::string& folder, const std::string& label_map);

/// Reads the axis alignment of `scene_id` from a JSON object `{scan: [16 numbers, row-major]}`
/// (referit3d's scans_axis_alignment_matrices.json). Throws Error(invalid) if the scan is absent,
/// Error(parse) for anything but 16 numbers, Error(invalid) for a last row other than 0 0 0 1.
Eigen::Matrix4d load_scannet_axis_alignment(
    const std::string& json_path, const std::string& scene_id, const Limits& limits = {});

/// The `movable` categories of the built-in role list (lower case, ScanNet `category` column
/// spelling); every other category is stationary.
const std::vector<std::string>& scannet_default_movable_categories();

/// Imports one scan (see the file comment). Each aggregated instance with at least one vertex
/// becomes an Object: id = objectId as a decimal string, category = the label map's `category`
/// column for the instance's raw label (the raw label itself if the map does not know it),
/// position = mean of its aligned vertices, box = their AABB, room = "room". One Room "room"
/// whose type is the canonicalised sceneType ("unknown" if none) and whose polygon is the 2-D
/// convex hull of all aligned vertices of the scan.
///
/// Errors name the file and the field: a segment id in `segGroups[i].segments` that no vertex
/// has (invalid), `segIndices` whose length differs from the PLY's vertex count (invalid), a
/// duplicate objectId (invalid), wrong JSON types (parse), a malformed axisAlignment (parse).
Scene import_scannet(const ScanNetInputs& in, const ScanNetOptions& opts = {});

}  // namespace csg::io
