#pragma once
/// @file io/scene_json.hpp
/// The csg-scene file format (docs/scene-format.md, docs/csg-scene.schema.json).
///
/// A csg-scene file is a JSON object whose "header" names the format and its version; loading
/// checks both and refuses other formats or newer versions with a message that says what to do.
/// load -> save -> load is lossless (numbers are written with round-trip precision).

#include <string>
#include <string_view>

#include "csg/io/json.hpp"
#include "csg/limits.hpp"
#include "csg/scene.hpp"

namespace csg::io {

/// The format identifier written to and required in `header.format`.
inline constexpr std::string_view kSceneFormat = "csg-scene";
/// The version this build writes; it reads every version up to this one.
inline constexpr int kSceneFormatVersion = 1;

/// Parses a csg-scene document. `file` names the source in errors. Validates the result
/// (csg::validate). Throws csg::Error: version for another format / a newer version, parse for a
/// wrong type or missing field, invalid for bad content, limit for oversize input.
Scene scene_from_json(const json& doc, const std::string& file, const Limits& limits = {});

/// Serialises a scene (header included).
ordered_json scene_to_json(const Scene& scene);

/// Reads and parses a csg-scene file (also `.json.gz`).
Scene load_scene(const std::string& path, const Limits& limits = {});

/// Writes a csg-scene file atomically (2-space indented JSON).
void save_scene(const Scene& scene, const std::string& path);

/// True if the JSON document looks like a csg-scene file (has header.format == "csg-scene").
bool is_scene_document(const json& doc) noexcept;

}  // namespace csg::io
