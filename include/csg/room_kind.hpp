#pragma once
/// @file room_kind.hpp
/// The room kinds of a home: one vocabulary for the knowledge base's `rooms` lists, the map
/// attributes of an item and the knowledge-match features (docs/method.md §1, §2.4). Scenes name
/// their rooms in many ways ("LivingRoom", "Living room / Lounge", "laundry", "hallway_0");
/// room_kind() maps each to one kind, or to nothing.

#include <span>
#include <string>
#include <string_view>

namespace csg {

/// The kinds, in a fixed order (the order of the room one-hot of the map attributes):
/// kitchen, pantry_room, dining_room, living_room, television_room, bedroom, childs_room,
/// playroom, bathroom, closet, home_office, utility_room (laundry), storage_room, garage,
/// corridor (hallway), lobby (entryway), exercise_room, balcony (porch, patio), garden (yard).
std::span<const std::string_view> room_kinds() noexcept;

/// Index of `kind` in room_kinds(), or -1.
int room_kind_index(std::string_view kind) noexcept;

/// The kind of a room type as a scene or a request names it: canonical_room_type() first
/// ("LivingRoom" → "living_room"), a trailing instance number dropped ("bedroom_2" → "bedroom"),
/// then the kind itself or one of its other names ("laundry", "hallway", "foyer", "nursery",
/// "study", "den", ...). A type of several names ("Living room / Lounge") takes the first that is
/// known. Empty when nothing matches ("unknown", "room", "misc").
std::string room_kind(std::string_view type);

}  // namespace csg
