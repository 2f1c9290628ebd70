#pragma once
/// @file role.hpp
/// An object's role in the scene graph and its relation to its receptacle (scene.hpp), on their
/// own so that headers that only name them (text/knowledge.hpp, io/roles.hpp) stay free of Eigen.

#include <cstdint>
#include <string_view>

namespace csg {

/// Stationary items (furniture, fixtures) are the CSG's nodes; movable objects are targets.
enum class Role : std::uint8_t { stationary, movable };

/// How an object rests on its parent receptacle.
enum class Relation : std::uint8_t { none, on, in };

const char* to_string(Role r) noexcept;
const char* to_string(Relation r) noexcept;
/// Parses "stationary" / "movable"; returns false on anything else.
bool parse_role(std::string_view s, Role& out) noexcept;
/// Parses "none" / "on" / "in"; returns false on anything else.
bool parse_relation(std::string_view s, Relation& out) noexcept;

}  // namespace csg
