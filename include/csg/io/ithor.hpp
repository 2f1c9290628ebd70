#pragma once
/// @file io/ithor.hpp
/// Importer for AI2-THOR object metadata (`controller.last_event.metadata["objects"]`), e.g. the
/// 120 iTHOR rooms `FloorPlan*_physics.json`. Coordinates are converted from Unity (y up) to the
/// library frame: map (x, y) = Unity (x, z), up z = Unity y; yaw = 90° − rotation.y (radians).
///
/// Mapping: objectId → id, objectType → category, name → name, assetId → asset, position →
/// position, axisAlignedBoundingBox (center, size) → box, rotation.y → yaw, pickupable → movable
/// (everything else stationary), openable / isOpen → openable / is_open. One room "room" whose
/// type comes from the FloorPlan number (ithor_room_type) and whose polygon is the footprint of
/// the Floor's box (of all boxes if there is no Floor); every object is in it.
///
/// **Structural entries** (objectType Floor, Wall, Ceiling) are not objects by default; with
/// keep_structural they are kept as stationary objects. Either way they are never a parent: an
/// object resting on the floor has no parent receptacle.
///
/// **Several parentReceptacles**: self and structural parents are dropped, and so is a movable
/// (pickupable) parent of a stationary object (a mug cannot hold up a cabinet); a parent whose box top
/// lies above the object's box centre while not containing that centre cannot be holding it up
/// and is dropped too. Each survivor fits "in" (object centre inside its box) or "on"; the primary
/// parent is then chosen by csg::choose_support (support.hpp): the smallest containing box, unless
/// a surface nested inside that box is closer; else the "on" parent whose top is closest to the
/// object's bottom. If every parent is dropped the object has none. The relation is box_relation().
///
/// Errors: Error(parse) for wrong types / missing fields, Error(invalid) for non-finite numbers,
/// negative sizes, duplicate objectIds, a parentReceptacles entry that is no object of the file,
/// or a parent cycle left after the rule above; each names the file and the field
/// (`[3].parentReceptacles[1]`, `["Mug|+00.1|..."].objectId`, `objects[2].axisAlignedBoundingBox`).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "csg/io/json.hpp"
#include "csg/io/roles.hpp"
#include "csg/limits.hpp"
#include "csg/scene.hpp"

namespace csg::io {

/// What the ProcTHOR importer does with an object whose assetId the asset database lacks
/// (Objaverse assets; docs/importers.md, "Assets missing from the database").
enum class UnknownAssets {
  keep,   ///< import it (command line: "import") with the documented fallbacks; Object::asset_unknown is set
  skip,   ///< leave it out; its children are kept, listed under its own parent
  error,  ///< Error(invalid) naming the field
};

/// "import", "skip", "error".
const char* to_string(UnknownAssets u) noexcept;
/// Parses "import", "skip", "error"; false on anything else.
bool parse_unknown_assets(std::string_view s, UnknownAssets& out) noexcept;

/// Options shared by the AI2-THOR family of importers (iTHOR, ProcTHOR).
struct ThorImportOptions {
  Limits limits;
  std::string scene_id;          ///< overrides the id derived from the file name ("FloorPlan1", "house_100")
  std::string room_type;         ///< overrides the room type (of every room)
  bool keep_structural = false;  ///< keep Floor (and any Wall / Ceiling entries) as stationary objects
  UnknownAssets unknown_assets = UnknownAssets::keep;  ///< ProcTHOR: assets missing from the database
  /// ProcTHOR: the usual role of a category, for Static assets of pickup-sized types and for
  /// unknown assets; unset = default_category_role() (roles.hpp).
  CategoryRole category_role;
};

/// Unity (x, y up, z) → library (x, y, z up): (x, z, y). Also converts sizes.
inline Vec3 unity_to_library(const Vec3& u) { return Vec3(u.x(), u.z(), u.y()); }
/// Unity yaw θ (degrees about +y, clockwise seen from above, 0 = facing +z) → library yaw
/// (radians, counter-clockwise from +x, wrapped to (-π, π]).
double unity_yaw_to_library(double theta_deg);

// --- iTHOR's rooms and their standard split: the one home of these rules -------------------

/// The FloorPlan number of an iTHOR scene id: "FloorPlan226" -> 226. With `derived`, also of the
/// ids of scenes made from a room ("FloorPlan226_physics", "FloorPlan226/ep3/start",
/// "FloorPlan226-layout"). nullopt for any other id and for numbers iTHOR does not have
/// (x01-x30 of the kitchens 1-30, living rooms 201-230, bedrooms 301-330, bathrooms 401-430).
std::optional<int> ithor_floorplan(std::string_view scene_id, bool derived = true);

/// Room type of an iTHOR FloorPlan number (1-30 kitchen, 201-230 living_room, 301-330 bedroom,
/// 401-430 bathroom); empty if none.
std::string ithor_room_type(int floorplan);
/// Room type of an iTHOR scene id or of a scene made from one (ithor_floorplan); empty if none.
std::string ithor_room_type(std::string_view scene_id);

/// iTHOR's standard split by the room's number within its type: x01-x20 train, x21-x25
/// validation, x26-x30 test.
enum class IthorSplit : std::uint8_t { train, val, test };
const char* to_string(IthorSplit s) noexcept;
/// The split of an iTHOR scene id or of a scene made from one; nullopt for other scenes.
std::optional<IthorSplit> ithor_split(std::string_view scene_id);

/// An inclusive range of room numbers within their type (FloorPlan 226 -> 26), or all rooms:
/// which iTHOR rooms a data set keeps (csg-eval --train-rooms / --test-rooms).
struct IthorRoomRange {
  int first = 1, last = 30;
  bool all = false;
  /// "FIRST-LAST" with 1 <= FIRST <= LAST <= 99, or "all"; Error(usage) naming `option` otherwise.
  static IthorRoomRange parse(const std::string& text, const char* option);
  /// True for a scene that is not an iTHOR room itself (ProcTHOR houses, rearrangement
  /// placements, csg-scene files: always kept) and for a room within the range.
  bool keeps(std::string_view scene_id) const;
};

/// True for the objectTypes treated as structure, not furniture: Floor, Wall, Ceiling.
bool is_structural_type(std::string_view object_type);

/// Scene id of an AI2-THOR file name: folders, ".json"/".gz" and a trailing "_physics" are removed
/// ("rooms/FloorPlan1_physics.json" → "FloorPlan1").
std::string thor_scene_id_from_path(const std::string& path);

/// Reads `path` (.json or .json.gz) and imports it with import_ithor_json().
Scene import_ithor(const std::string& path, const ThorImportOptions& opts = {});

/// Imports AI2-THOR object metadata: a JSON list of objects, a dict keyed by objectId, or a whole
/// metadata dict with an "objects" list. `file` names the source in errors and gives the scene id.
Scene import_ithor_json(const json& objects, const std::string& file, const ThorImportOptions& opts = {});

}  // namespace csg::io
