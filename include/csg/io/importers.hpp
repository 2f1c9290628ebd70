#pragma once
/// @file io/importers.hpp
/// The importer table: one row per input format, from which format detection, the loader's
/// dispatch, the tools' `--format` help and Python's `format=` all follow. A new format is its own
/// `io/` files plus one row; a program with a format of its own passes rows in
/// LoadOptions::extra_importers (docs/architecture.md, "Adding an input format").

#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <typeindex>
#include <utility>

#include "csg/io/json.hpp"
#include "csg/scene.hpp"

namespace csg::io {

struct LoadOptions;
struct SceneInfo;

/// Values several inputs of one SceneLoader share (an asset database, base rooms, a label file),
/// made once per key and type. Keys start with the importer's name by convention.
class ImportCache {
 public:
  /// The value cached under `key`, made by `make()` (returning a T) the first time.
  template <class T, class Make>
  const T& get(const std::string& key, Make&& make) {
    const auto k = std::make_pair(std::type_index(typeid(T)), key);
    auto it = items_.find(k);
    if (it == items_.end()) it = items_.emplace(k, std::make_shared<const T>(std::forward<Make>(make)())).first;
    return *static_cast<const T*>(it->second.get());
  }

 private:
  std::map<std::pair<std::type_index, std::string>, std::shared_ptr<const void>> items_;
};

/// What an importer is given besides the document.
struct ImportContext {
  const LoadOptions& options;
  const std::string& path;  ///< the input file or folder
  const std::string& name;  ///< what errors name: the path, or `<path>:<line>` for a JSON Lines line
  ImportCache& cache;
};

/// Receives each scene of an input, in order.
using SceneSink = std::function<void(Scene&&, const SceneInfo&)>;

/// One input format.
struct Importer {
  const char* name;         ///< the `--format` value ("procthor")
  const char* description;  ///< what the format is, for help and for the unknown-format error
  /// Whether a parsed document (a file's, or a JSON Lines line's) is of this format; null: never
  /// detected from a document. Rows are tried in table order, so a row's test may assume the
  /// earlier rows' failed.
  bool (*detect)(const json& doc) = nullptr;
  /// Whether a folder is one input of this format (a ScanNet scan); null for file formats.
  bool (*detect_folder)(const std::string& path) = nullptr;
  /// One document may be a line of a JSON Lines file; such an importer delivers one scene per
  /// document.
  bool in_lines = false;
  /// When the format is forced, the importer reads the file itself (`doc` is null): the input
  /// may be too large to parse whole first.
  bool reads_file = false;
  /// Delivers the scenes of `doc` (null for a folder, or a forced `reads_file` input) to `emit`,
  /// with SceneInfo::count set when known. Throws csg::Error naming ctx.name and the field.
  void (*import)(const ImportContext& ctx, const json* doc, const SceneSink& emit) = nullptr;
  /// A JSON Lines line's own scene id ("" if it has none; the loader then names it
  /// `<file stem>:<line>`); null: lines have no id of their own.
  std::string (*own_id)(const json& doc) = nullptr;
};

/// The built-in rows, in detection order: csg-scene, spark-dsg, housekeep, procthor, ithor,
/// rearrangement, scannet.
std::span<const Importer> importers() noexcept;

/// The row named `name` among `extra` then the built-in rows; null if none ("auto" is no row).
const Importer* find_importer(std::string_view name, std::span<const Importer> extra = {}) noexcept;

/// "auto" and every built-in row's name, comma-separated: the `--format` help.
std::string format_names();

/// The file name without folders and without ".jsonl.gz" / ".jsonl" / ".json.gz" / ".json": the
/// scene id of a file without one of its own.
std::string json_file_stem(const std::string& path);

/// Throws Error(usage) naming `field` unless `name` is "auto" or a row of `extra` or the table.
void check_format(std::string_view name, const char* field, std::span<const Importer> extra = {});

}  // namespace csg::io
