#pragma once
/// @file io/load.hpp
/// One entry point for every scene input libcsg reads: format detection, folder expansion, and
/// the importers behind it (csg-scene, AI2-THOR metadata, ProcTHOR houses, rearrangement
/// episodes, ScanNet scan folders). csg-build, csg-localize and csg-search all read through it.

#include <memory>
#include <string>
#include <vector>

#include "csg/limits.hpp"
#include "csg/scene.hpp"

namespace csg::io {

/// The input formats. `automatic` detects from the content (and, for folders, their files).
enum class InputFormat { automatic, csg_scene, ithor, procthor, rearrangement, scannet };

const char* to_string(InputFormat f) noexcept;
/// Parses "auto", "csg-scene", "ithor", "procthor", "rearrangement", "scannet".
bool parse_input_format(std::string_view s, InputFormat& out) noexcept;

/// What the loaders need beyond the input path.
struct LoadOptions {
  InputFormat format = InputFormat::automatic;
  Limits limits;
  std::string asset_db;        ///< ProcTHOR asset database; default: asset-database.json next to or above the house
  std::string ithor_rooms;     ///< folder of FloorPlan*_physics.json, the rearrangement episodes' base rooms
  std::string scannet_labels;  ///< scannetv2-labels.combined.tsv for ScanNet scans
  std::string room_type;       ///< override the room type (single-room inputs)
  bool keep_structural = false;  ///< keep AI2-THOR Floor entries as objects
  int episode_first = 0;       ///< rearrangement: first episode index per scene (inclusive)
  int episode_last = -1;       ///< rearrangement: last episode index per scene (inclusive; -1 = all)
  bool poses_start = true;     ///< rearrangement: emit the starting-pose scene of each episode
  bool poses_target = true;    ///< rearrangement: emit the target-pose scene of each episode
};

/// Detects the format of a file or folder from its content. Throws csg::Error(unsupported) naming
/// the path when it is none of the known formats, Error(io) when it cannot be read.
InputFormat detect_format(const std::string& path, const Limits& limits = {});

/// The inputs inside a folder, sorted by name: scene files (*.json, *.json.gz) and ScanNet scan
/// folders. A path that is a file or a scan folder expands to itself.
std::vector<std::string> expand_inputs(const std::string& path);

/// Loads scenes, caching what several inputs share (the ProcTHOR asset database, the iTHOR base
/// rooms of rearrangement episodes). One input may give several scenes (a rearrangement file).
/// Not thread-safe; use one loader per thread.
class SceneLoader {
 public:
  explicit SceneLoader(LoadOptions opts = {});
  ~SceneLoader();
  SceneLoader(SceneLoader&&) noexcept;
  SceneLoader& operator=(SceneLoader&&) noexcept;

  /// All scenes of one input (file or scan folder). Throws csg::Error naming the file and field.
  std::vector<Scene> load(const std::string& path);
  const LoadOptions& options() const noexcept { return opts_; }

 private:
  struct Cache;
  LoadOptions opts_;
  std::unique_ptr<Cache> cache_;
};

/// Convenience: SceneLoader(opts).load(path).
std::vector<Scene> load_scenes(const std::string& path, const LoadOptions& opts = {});

}  // namespace csg::io
