#pragma once
/// @file io/load.hpp
/// One entry point for every scene input libcsg reads: format detection, folder expansion, and
/// the importers behind it (csg-scene, AI2-THOR metadata, ProcTHOR houses — also as JSON Lines,
/// one house per line —, rearrangement episodes, ScanNet scan folders, Spark-DSG graphs,
/// Housekeep episode files; the table of them is io/importers.hpp).
/// csg-build, csg-localize, csg-search and csg-knowledge all read through it.

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "csg/error.hpp"
#include "csg/io/importers.hpp"
#include "csg/io/ithor.hpp"
#include "csg/io/json.hpp"
#include "csg/io/roles.hpp"
#include "csg/limits.hpp"
#include "csg/scene.hpp"

namespace csg::io {

/// What the loaders need beyond the input path.
struct LoadOptions {
  /// An importer's name (io/importers.hpp: "csg-scene", "ithor", "procthor", ...) forces that
  /// format; "auto" detects it from the content (and, for folders, their files).
  std::string format = "auto";
  Limits limits;
  std::string asset_db;          ///< ProcTHOR asset database; default: asset-database.json next to or above the house
  std::string ithor_rooms;       ///< folder of FloorPlan*_physics.json, the rearrangement episodes' base rooms
  std::string scannet_labels;    ///< scannetv2-labels.combined.tsv for ScanNet scans
  std::string room_type;         ///< override the room type (single-room inputs)
  bool keep_structural = false;  ///< keep AI2-THOR Floor entries as objects
  int episode_first = 0;         ///< rearrangement: first episode index per scene (inclusive); Housekeep: per file
  int episode_last = -1;     ///< rearrangement: last episode index per scene (inclusive; -1 = all); Housekeep: per file
  bool poses_start = true;   ///< rearrangement: emit the starting-pose scene of each episode
  bool poses_target = true;  ///< rearrangement: emit the target-pose scene of each episode
  UnknownAssets unknown_assets = UnknownAssets::keep;  ///< ProcTHOR: assets missing from the database
  /// The usual role of a category (ProcTHOR Static pickup-sized assets and unknown assets,
  /// Spark-DSG labels); unset = default_category_role(). The tools fill it from the knowledge base.
  CategoryRole category_role;
  std::string labels;  ///< Spark-DSG: label file (Hydra label-space YAML or label,name CSV); empty = the file's own
  /// A program's own formats: rows tried before the built-in ones, in detection and by name.
  std::vector<Importer> extra_importers;
};

/// The importer of a file or folder, from its content (for a JSON Lines file, from its first
/// line); `extra` rows are tried first. Throws csg::Error(unsupported) naming the path when it is
/// none of the known formats, Error(io) when it cannot be read.
const Importer& detect_format(const std::string& path, const Limits& limits = {}, std::span<const Importer> extra = {});

/// The importer of a parsed JSON document (a file's or a JSON Lines line's), from its content;
/// null when it is none of the known scene formats.
const Importer* detect_document(const json& doc, std::span<const Importer> extra = {});

/// True if `path` is a JSON Lines file (`*.jsonl`, `*.jsonl.gz`) whose first non-blank line is a
/// scene of a known format, i.e. a scene list the loader reads (one scene per line).
bool is_scene_lines(const std::string& path, const Limits& limits = {});

/// The inputs inside a folder, sorted by name: scene files (*.json, *.json.gz, *.jsonl,
/// *.jsonl.gz) and folders a built-in importer reads (ScanNet scan folders). A path that is a file or a scan folder
/// expands to itself. Entries of a folder that are not regular files (a FIFO or device named *.json, which would block
/// or never end) are left out and, when `skipped` is given, appended to it.
std::vector<std::string> expand_inputs(const std::string& path, std::vector<std::string>* skipped = nullptr);

/// What the loader reports about one scene beyond the scene itself.
struct SceneInfo {
  std::size_t line = 0;   ///< 1-based line of a JSON Lines input; 0 for other inputs
  std::size_t count = 0;  ///< scenes of the input, when known before the first is delivered (0 when streamed)
  std::size_t unknown_assets_imported = 0;  ///< ProcTHOR objects whose asset the database lacks, imported
  std::size_t unknown_assets_skipped = 0;   ///< the same, left out (UnknownAssets::skip)
  std::size_t static_made_movable = 0;      ///< ProcTHOR Static assets of pickup-sized types made movable
};

/// Loads scenes, caching what several inputs share (the ProcTHOR asset database, the iTHOR base
/// rooms of rearrangement episodes, a label file). One input may give several scenes (a
/// rearrangement file, a JSON Lines file). Not thread-safe; use one loader per thread.
class SceneLoader {
 public:
  explicit SceneLoader(LoadOptions opts = {});
  ~SceneLoader();
  SceneLoader(SceneLoader&&) noexcept;
  SceneLoader& operator=(SceneLoader&&) noexcept;

  /// All scenes of one input (file or scan folder; a Housekeep file gives one per episode). Throws csg::Error naming
  /// the file and field; for a JSON Lines input, the first bad line throws (its Error names `<path>:<line>`).
  std::vector<Scene> load(const std::string& path);

  /// Streams the scenes of one input to `on_scene`, in order. A JSON Lines input (one scene per
  /// line: ProcTHOR-10K's `*.jsonl.gz`) is read line by line, one inflated line in memory at a
  /// time; a bad line is passed to `on_line_error` — its Error names `<path>:<line>` as the file
  /// and the field — and reading goes on with the next line. Without `on_line_error` a bad line
  /// throws. Errors about the input as a whole (it cannot be opened, a corrupt gzip stream) always
  /// throw, also after some scenes were delivered.
  void for_each(const std::string& path, const std::function<void(Scene&&, const SceneInfo&)>& on_scene,
      const std::function<void(const Error&)>& on_line_error = {});
  const LoadOptions& options() const noexcept { return opts_; }

 private:
  LoadOptions opts_;
  std::unique_ptr<ImportCache> cache_;
};

/// Convenience: SceneLoader(opts).load(path).
std::vector<Scene> load_scenes(const std::string& path, const LoadOptions& opts = {});

}  // namespace csg::io
