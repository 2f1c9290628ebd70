#pragma once
/// @file scene.hpp
/// The scene model: rooms, objects and an optional robot pose, in the library frame
/// (metres, z up, floor plane (x, y); see geometry.hpp).
///
/// Thread-safety: a Scene is a value; concurrent reads are safe, writes need exclusive access.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "csg/geometry.hpp"
#include "csg/role.hpp"

namespace csg {

/// A room: an id, a type ("kitchen", "living_room", "bedroom", "bathroom", or any other
/// lower-case snake_case word) and its floor polygon.
struct Room {
  std::string id;
  std::string type;
  Polygon polygon;
};

/// One object of a scene.
struct Object {
  std::string id;                ///< unique within the scene
  std::string category;          ///< category name as the source spells it ("CounterTop", "kitchen counter")
  Vec3 position = Vec3::Zero();  ///< reference point (AI2-THOR pivot, ScanNet centroid)
  Box box;                       ///< axis-aligned bounding box; the edge rule uses its centre
  std::optional<double> yaw;     ///< heading about +z in radians, counter-clockwise from +x
  Role role = Role::stationary;
  std::string parent;                  ///< id of the receptacle it rests on / in; empty if none
  Relation relation = Relation::none;  ///< relation to `parent` (none iff parent is empty)
  std::string room;                    ///< id of the room it is in; empty if unknown
  bool openable = false;               ///< a receptacle that can be closed (fridge, drawer, cabinet)
  bool is_open = false;                ///< current state of an openable receptacle
  std::string asset;                   ///< source asset id, informational
  std::string name;                    ///< source instance name (AI2-THOR "Bowl_21eb5c01"), informational; may be empty
  /// The source's asset database did not know `asset`: category, role and box were derived by the
  /// importer's documented fallback (docs/importers.md, "Assets missing from the database").
  bool asset_unknown = false;
  /// Ids of the stationary items where this (movable) object is correctly placed — where a tidy
  /// home keeps it (Housekeep's end_matrix); empty when the source does not say. Each id names a
  /// stationary item of the scene, at most once (validate()). The placement evaluation ranks the
  /// items against it (eval/placements.hpp).
  std::vector<std::string> acceptable;
  /// A movable object that is already known — seen during the search, or given in the map
  ///: it enters the CSG as a node of type known_movable (build_graph_with_known,
  /// edge_rule.hpp), yet is never an answer. Only a movable object can be known (validate()).
  bool known = false;
};

/// A robot pose on the floor plane.
struct RobotPose {
  Vec2 position = Vec2::Zero();
  double yaw = 0.0;  ///< radians, counter-clockwise from +x
};

/// A scene. Objects are kept in a vector (stable order = file order); lookups by id go
/// through an index that `reindex()` rebuilds (the loaders call it).
class Scene {
 public:
  std::string id;      ///< scene name ("FloorPlan1", "house_100", "scene0000_00")
  std::string source;  ///< where it came from ("csg-scene", "ithor", "procthor", "rearrangement", "scannet")
  std::vector<Room> rooms;
  std::vector<Object> objects;
  std::optional<RobotPose> robot;

  /// Rebuilds the id → index maps. Call after changing `objects` or `rooms`.
  /// Throws csg::Error (invalid) on a duplicate id.
  void reindex();

  bool has_object(std::string_view id) const;
  /// Pointer to the object, or nullptr.
  const Object* find_object(std::string_view id) const;
  Object* find_object(std::string_view id);
  /// Reference to the object; throws csg::Error (invalid) if there is none.
  const Object& get_object(std::string_view id) const;
  /// Index into `objects`, or -1.
  std::ptrdiff_t object_index(std::string_view id) const;

  const Room* find_room(std::string_view id) const;
  const Room& get_room(std::string_view id) const;

  /// The room whose polygon contains `p` (the smallest such room), or nullptr.
  const Room* room_at(const Vec2& p) const;

  std::size_t count(Role r) const;

 private:
  std::unordered_map<std::string, std::size_t> object_index_;
  std::unordered_map<std::string, std::size_t> room_index_;
};

/// Checks everything the format requires beyond syntax: finite numbers, box sizes >= 0,
/// unique ids, parents that exist and are not the object itself, no parent cycle, relation
/// set iff parent set, rooms that exist, acceptable items only on movable objects, each an
/// existing stationary item listed once, `known` only on movable objects. Throws csg::Error (invalid) naming `file` and
/// the field.
void validate(const Scene& scene, const std::string& file = {});

/// Marks movable objects of `scene` known (Object::known): every object named in `ids`,
/// or, with `all`, every movable object. Error(usage) naming `file` (default: the scene id) and
/// `field` (csg-localize: "--known") for an id the scene lacks or a stationary item (stationary
/// items are always graph nodes); nothing is changed then. `scene` must be indexed.
void mark_known(Scene& scene, const std::vector<std::string>& ids, bool all = false, const std::string& file = {},
    const std::string& field = "known");

/// Canonical room type: "LivingRoom" / "living room" / "Living_Room" -> "living_room".
std::string canonical_room_type(std::string_view s);

/// `s` (a room type, a data set's name) as a cell of a Markdown table printed on a terminal:
/// control characters (ESC, newline, ...) as \xNN and '|' as \|, the rest as it is.
std::string table_cell(std::string_view s);

}  // namespace csg
