#pragma once
/// @file io/roles.hpp
/// The role (stationary item or movable object) an importer gives a category its source does not
/// settle: ProcTHOR assets the database marks `Static` although they are small things a person
/// picks up (Mug, Pen, Book), assets missing from the database, and Spark-DSG labels.
///
/// The decision is injectable because the knowledge base that knows categories lives in the text
/// component, which io must not depend on: the tools pass a CategoryRole built from it
/// (text::category_role()), and a library user who passes none gets the built-in list below — the
/// movable categories (and their aliases) of the shipped data/knowledge/categories.json, which a
/// test keeps equal to the file.

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "csg/role.hpp"

namespace csg::io {

/// The usual role of a category: Role::movable for a small object a person picks up and leaves
/// elsewhere, Role::stationary for furniture and fixtures, nullopt when it does not know.
using CategoryRole = std::function<std::optional<Role>(std::string_view category)>;

/// The built-in pickup-sized category names, normalised (csg::words_of) and sorted.
const std::vector<std::string>& default_pickup_categories();

/// The built-in rule: Role::movable when words_of(category) — or, failing that, the same words
/// without a final plural "s" or "es" — is a default_pickup_categories() name; else nullopt (the
/// built-in list names no stationary category).
std::optional<Role> default_category_role(std::string_view category);

/// `rule(category)` if `rule` is set, else default_category_role(category).
std::optional<Role> category_role(const CategoryRole& rule, std::string_view category);

}  // namespace csg::io
