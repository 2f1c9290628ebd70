#pragma once
/// @file io/procthor.hpp
/// Importer for ProcTHOR / AI2-THOR "house JSON" files joined with the ProcTHOR asset database.
///
/// Mapping: rooms[i] → Room {id, canonical_room_type(roomType), floorPolygon (x, z)}; objects and
/// their `children` (any depth) → objects with id, position (ProcTHOR positions are box centres),
/// yaw from rotation.y (90° − θ, radians) and, from the asset database, category (objectType) and
/// role (primaryProperty CanPickup → movable; Static / Moveable / missing → stationary); openable
/// if the asset has secondary property CanOpen, is_open if `openness` > 0. The box is the asset's
/// size turned by the object's yaw: extents swap at 90°/270° and, at other angles, the box is the
/// AABB of the rotated footprint (angles within 0.01° of a multiple of 90° are snapped).
/// A child's parent is the object it is listed under; the relation is box_relation() ("in" when its
/// centre lies inside the parent's box, else "on"). Each object is in the smallest room whose
/// polygon contains its floor position; failing that, the room whose boundary is nearest if within
/// kRoomSnapTolerance (objects touching a wall), else Error(invalid). Walls, doors and windows are
/// not objects. The robot pose comes from metadata.agent when present.
///
/// A `Static` asset whose objectType is pickup-sized by opts.category_role (a Mug, Pen or Book in
/// RoboTHOR's asset set) is movable. An assetId the database lacks follows opts.unknown_assets:
/// by default the object is imported with category = its `objectType` without an "Obja" prefix, in
/// words ("ObjaHeadboard" → "headboard"); role = stationary when `kinematic` is true or it has
/// children, else the category's role when opts.category_role knows it, else movable for a child
/// and stationary for a top-level object; a default box (kUnknownMovableBox / kUnknownStationaryBox
/// metres, a cube centred on its position: house files give no size); and asset_unknown = true.
///
/// Errors name the file and field: an unknown assetId with UnknownAssets::error, or without an
/// objectType to import it by, is Error(invalid) at `objects[3].children[1].assetId`; duplicate
/// ids, non-finite numbers, Error(parse) for wrong types.

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "csg/io/ithor.hpp"

namespace csg::io {

/// Largest distance (m) from a room's boundary at which an object outside every polygon is still
/// assigned to that room.
inline constexpr double kRoomSnapTolerance = 0.25;

/// Side (m) of the cube given to an unknown asset that is movable / stationary.
inline constexpr double kUnknownMovableBox = 0.2;
inline constexpr double kUnknownStationaryBox = 0.5;

/// What an import did beyond the scene itself.
struct ProcthorImportStats {
  std::size_t unknown_imported = 0;     ///< objects whose asset the database lacks, imported
  std::size_t unknown_skipped = 0;      ///< the same, left out (UnknownAssets::skip)
  std::size_t static_made_movable = 0;  ///< Static assets of a pickup-sized type, made movable
};

/// The category of an asset the database lacks, from the house's `objectType`: an "Obja" prefix
/// (Objaverse) dropped, the rest in words ("ObjaMouseComputerEquipment" → "mouse computer equipment").
std::string unknown_asset_category(std::string_view object_type);

/// One asset of the ProcTHOR asset database.
struct AssetInfo {
  std::string asset_id, object_type, primary_property;
  Vec3 size = Vec3::Zero();  ///< bounding-box size in the library frame (x, y floor; z up), unrotated
  bool openable = false;     ///< secondaryProperties contains "CanOpen"
};

/// The ProcTHOR asset database (`asset-database.json`: objectType → list of assets).
class AssetDatabase {
 public:
  /// Loads the database. Error(io/parse/invalid/limit) naming the file and field; duplicate
  /// assetIds are Error(invalid).
  static AssetDatabase load(const std::string& path, const Limits& limits = {});
  /// Builds a database from parsed JSON (`file` names it in errors).
  static AssetDatabase from_json(const json& j, const std::string& file, const Limits& limits = {});

  const AssetInfo* find(std::string_view asset_id) const;  ///< nullptr if unknown
  bool has(std::string_view asset_id) const { return find(asset_id) != nullptr; }
  std::size_t size() const { return assets_.size(); }
  const std::vector<AssetInfo>& assets() const { return assets_; }

 private:
  std::vector<AssetInfo> assets_;
  std::unordered_map<std::string, std::size_t> index_;
};

/// Footprint AABB extents (x, y) of a box of extents `size_xy` turned by `yaw_deg` degrees.
Vec2 rotated_extents(const Vec2& size_xy, double yaw_deg);

/// ProcTHOR / AI2-THOR house JSON joined with the asset database.
Scene import_procthor(const std::string& house_path, const AssetDatabase& db, const ThorImportOptions& opts = {},
    ProcthorImportStats* stats = nullptr);
/// The same from parsed JSON; `file` names the source in errors and gives the default scene id.
Scene import_procthor_json(const json& house, const std::string& file, const AssetDatabase& db,
    const ThorImportOptions& opts = {}, ProcthorImportStats* stats = nullptr);

}  // namespace csg::io
