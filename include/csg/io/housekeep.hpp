#pragma once
/// @file io/housekeep.hpp
/// Importer for Housekeep episodes (Kant et al., ECCV 2022; yashkant/housekeep, the cos-eor
/// `{"episodes": [...]}` files, e.g. `val_Ihlen_1_int.json.gz`): one Scene per episode, id
/// `<house>/ep<episode_id>`, source "housekeep" (docs/importers.md, "Housekeep episodes").
///
/// Frame: Habitat is metric and **y up**; library (x, y, z) = Habitat (x, −z, y)
/// (habitat_to_library).
///
/// Mapping, per episode:
///  - **receptacles** (`recs_keys[i]`, `recs_cats[i]`, `recs_pos[i]`) → stationary items. The key
///    is `ROOM-NAME` ("bathroom_0-bathtub_46_0.urdf"): id = the key without a final ".urdf",
///    room = the text before the first '-' ("None" = no room). Box footprint =
///    `recs_packers[key]`: `bottom_left` [x_h, z_h] and `size` [w, d] over Habitat (x, z). Box
///    height from the Habitat up coordinate y of `recs_pos` (the item's origin, usually its box
///    centre): an item with 2·y ≤ kHousekeepMaxStandingTop stands on the floor, z ∈ [0, 2·y]
///    (at least kHousekeepMinItemHeight tall: carpets); a higher one is wall-mounted (pictures,
///    windows, top cabinets), z ∈ [y − h/2, y + h/2] with h = kHousekeepWallItemHeight.
///    Position = `recs_pos`. Closed storage (housekeep_closed_storage(): fridges, cabinets,
///    dishwashers, washers, dryers, ovens, chests, ...) is openable and closed.
///  - **rooms**: one per room id of the keys, sorted by id, type = the id without its trailing
///    `_N` (housekeep_room_type: "childs_room_0" → "childs_room"). Housekeep gives no room
///    outlines: the polygon is the axis-aligned rectangle around the footprints of the room's
///    receptacles, grown by kHousekeepRoomMargin on every side (rooms may overlap).
///  - **objects** (`objs_keys[j]`, `objs_cats[j]`, `objs_pos[j]`) → movable objects, id = the key,
///    a cube of side kHousekeepObjectSize centred on the position (Housekeep gives no object
///    sizes), on their start receptacle (the one row of column j of `start_matrix` that is 1):
///    relation "in" for closed storage, "on" otherwise; room = that receptacle's room.
///    `Object::acceptable` = the receptacles of the 1s of column j of `end_matrix` (where the
///    object is correctly placed), in row order.
///  - **robot** = `start_position` (x, −z) with the heading of `start_rotation` (a quaternion
///    [x, y, z, w]; Habitat's agent looks along −z): habitat_agent_yaw().
/// `recs_rot`, `objs_rot`, `nav_recs_pos` and the rest are not used.
///
/// Errors name the file and the field (`episodes[3].start_matrix[2][5]`): Error(parse) for a
/// missing key or a wrong type, Error(invalid) for lists of different lengths, a matrix whose
/// shape is not receptacles × objects, an entry other than 0 / 1, an object with no or several
/// start receptacles, a key without `ROOM-NAME`, duplicate keys or episode ids, non-finite numbers
/// and negative sizes; Error(limit) beyond Limits.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "csg/geometry.hpp"
#include "csg/io/json.hpp"
#include "csg/limits.hpp"
#include "csg/scene.hpp"

namespace csg::io {

/// Margin (m) added on every side of the rectangle around a room's receptacle footprints.
inline constexpr double kHousekeepRoomMargin = 0.5;
/// Side (m) of the cube given to every movable object (Housekeep has no object sizes).
inline constexpr double kHousekeepObjectSize = 0.2;
/// Highest top (m) of a receptacle standing on the floor: an origin higher than half of it is a
/// wall-mounted item.
inline constexpr double kHousekeepMaxStandingTop = 2.4;
/// Height (m) of the box of a wall-mounted receptacle, centred on its origin.
inline constexpr double kHousekeepWallItemHeight = 0.5;
/// Least height (m) of a receptacle's box (flat carpets).
inline constexpr double kHousekeepMinItemHeight = 0.02;

/// Habitat (x, y up, z) → library (x, y, z up): (x, −z, y).
inline Vec3 habitat_to_library(const Vec3& h) { return Vec3(h.x(), -h.z(), h.y()); }

/// The library yaw (radians, counter-clockwise from +x, in (−π, π]) of a Habitat agent whose
/// rotation is the quaternion (x, y, z, w): the direction its forward axis (Habitat −z) points
/// to on the floor. A quaternion of zero norm or one that points the axis straight up or down
/// gives nullopt.
std::optional<double> habitat_agent_yaw(double qx, double qy, double qz, double qw);

/// The room type of a Housekeep room id: the id without a trailing `_<digits>`, canonicalised
/// ("childs_room_0" → "childs_room", "living_room_1" → "living_room").
std::string housekeep_room_type(std::string_view room_id);

/// True for the receptacle categories objects are put *in* and that close: any name with the
/// word "cabinet" (bottom_cabinet, top_cabinet, bottom_cabinet_no_top), fridge, refrigerator,
/// freezer, dishwasher, washer, dryer, oven, microwave, chest, wardrobe, drawer.
bool housekeep_closed_storage(std::string_view category);

/// The house of an episode file or of an episode's `scene_id`: the file name without folders,
/// extensions (.json.gz, .json, .glb), a leading `train_` / `val_` / `test_` (the renamed files
/// of the public data) and a trailing `_int` ("val_Ihlen_1_int.json.gz" → "Ihlen_1",
/// "data/scene_datasets/igibson/scenes/Ihlen_1_int.glb" → "Ihlen_1").
std::string housekeep_house_name(std::string_view path);

/// What import_housekeep reads.
struct HousekeepOptions {
  Limits limits;
  int episode_first = 0;  ///< first episode (position in the file, 0-based) to import
  int episode_last = -1;  ///< last episode (inclusive); -1 = all
};

/// True if the document looks like a Housekeep episode file: an object whose "episodes" list
/// starts with an object that has "recs_keys".
bool is_housekeep_document(const json& doc) noexcept;

/// One episode (`episodes[index]` of `file`, for error fields and the default house name) as a
/// scene. `house` names the scene ("<house>/ep<episode_id>"); empty = from the episode's
/// `scene_id`, else from `file`.
Scene import_housekeep_episode(const json& episode, const std::string& file, std::size_t index,
    const std::string& house = {}, const Limits& limits = {});

/// Every episode of a parsed file (within opts' episode range), in file order. Error(invalid)
/// for two episodes with the same scene id.
std::vector<Scene> import_housekeep_json(const json& doc, const std::string& file, const HousekeepOptions& opts = {});

/// Reads a Housekeep episode file (`.json` or `.json.gz`) and imports it.
std::vector<Scene> import_housekeep(const std::string& path, const HousekeepOptions& opts = {});

}  // namespace csg::io
