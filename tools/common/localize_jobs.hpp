#pragma once
/// @file common/localize_jobs.hpp (csg-localize only; not installed)
/// csg-localize's job lists: a `.jsonl` file with one `{"scene": path, "targets": [...],
/// "robot": [x, y]}` per line (docs/localize-format.md).

#include <optional>
#include <string>
#include <vector>

#include "csg/geometry.hpp"
#include "csg/limits.hpp"

namespace csg::io {

/// One scene and the targets to localize in it.
struct LocalizeJob {
  std::string scene;                 ///< scene file (or folder); relative paths are relative to the list's folder
  std::vector<std::string> targets;  ///< categories or free-form requests
  std::optional<Vec2> robot;         ///< the robot position (m); nullopt: the scene's own
};

/// True when the JSON Lines file `path` is a job list rather than scene lines: its first line that
/// parses (of the first 16 non-blank ones) is an object with a "scene" key that is no scene
/// document. A file whose first line is `{}` or a broken scene is scene lines, so that its other
/// lines are still read (0 of 3 houses ran when `{}` made it a job list). Error(io) when it cannot
/// be read.
bool is_localize_job_list(const std::string& path, const Limits& limits = {});

/// Reads a job list. Lines without "targets" get `default_targets`, without "robot"
/// `default_robot`; blank lines are skipped. Error(io) when the file cannot be read; Error(parse)
/// naming "line N.<field>" for a line that is not such an object; Error(usage) for a line with
/// no target at all, or for a list of no job (an empty or blank file).
std::vector<LocalizeJob> read_localize_jobs(const std::string& path,
    const std::vector<std::string>& default_targets = {}, const std::optional<Vec2>& default_robot = std::nullopt);

}  // namespace csg::io
