#include "csg/io/load.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>

#include "csg/io/files.hpp"
#include "csg/io/housekeep.hpp"
#include "csg/io/ithor.hpp"
#include "csg/io/json.hpp"
#include "csg/io/lines.hpp"
#include "csg/io/procthor.hpp"
#include "csg/io/rearrangement.hpp"
#include "csg/io/scannet.hpp"
#include "csg/io/scene_json.hpp"
#include "csg/io/spark_dsg.hpp"

namespace csg::io {

namespace fs = std::filesystem;

const char* to_string(InputFormat f) noexcept {
  switch (f) {
    case InputFormat::csg_scene: return "csg-scene";
    case InputFormat::ithor: return "ithor";
    case InputFormat::procthor: return "procthor";
    case InputFormat::rearrangement: return "rearrangement";
    case InputFormat::scannet: return "scannet";
    case InputFormat::spark_dsg: return "spark-dsg";
    case InputFormat::housekeep: return "housekeep";
    case InputFormat::automatic: break;
  }
  return "auto";
}

bool parse_input_format(std::string_view s, InputFormat& out) noexcept {
  for (InputFormat f : {InputFormat::automatic, InputFormat::csg_scene, InputFormat::ithor, InputFormat::procthor,
           InputFormat::rearrangement, InputFormat::scannet, InputFormat::spark_dsg, InputFormat::housekeep})
    if (s == to_string(f)) {
      out = f;
      return true;
    }
  return false;
}

namespace {

bool is_scan_folder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 17 && name.ends_with(".aggregation.json")) return true;
  }
  return false;
}

bool is_thor_object(const json& o) { return o.is_object() && o.contains("objectType") && o.contains("objectId"); }

/// Format of an already-parsed JSON document, or automatic if unknown.
InputFormat detect_json(const json& j) {
  if (is_scene_document(j)) return InputFormat::csg_scene;
  if (is_spark_dsg_document(j)) return InputFormat::spark_dsg;
  if (is_housekeep_document(j)) return InputFormat::housekeep;
  if (j.is_array()) return (!j.empty() && is_thor_object(j.front())) ? InputFormat::ithor : InputFormat::automatic;
  if (!j.is_object() || j.empty()) return InputFormat::automatic;
  if (j.contains("rooms") && j.contains("objects") && j["objects"].is_array()) return InputFormat::procthor;
  if (j.contains("objects") && j["objects"].is_array() && !j["objects"].empty() && is_thor_object(j["objects"].front()))
    return InputFormat::ithor;
  const json& first = j.begin().value();
  if (is_thor_object(first)) return InputFormat::ithor;
  if (first.is_array() && !first.empty() && first.front().is_object() && first.front().contains("starting_poses"))
    return InputFormat::rearrangement;
  return InputFormat::automatic;
}

}  // namespace

InputFormat detect_document(const json& doc) { return detect_json(doc); }

namespace {

[[noreturn]] void unknown_format(const std::string& path) {
  throw Error(ErrorCode::unsupported, path, "",
      "not a known scene format (csg-scene, AI2-THOR object metadata, ProcTHOR house or JSON Lines of them, "
      "rearrangement episodes, ScanNet scan folder, Spark-DSG graph, Housekeep episodes); give --format to force "
      "one");
}

/// `name` in `start` or a folder above it; with `procthor_sibling`, also in a `procthor/` folder
/// beside one of those (the layout of the public data, where procthor_more/<set>/*.jsonl.gz use
/// procthor/asset-database.json).
std::string find_upwards(const fs::path& start, const std::string& name, bool procthor_sibling = false) {
  for (fs::path p = start; !p.empty(); p = p.parent_path()) {
    if (fs::exists(p / name)) return (p / name).string();
    if (procthor_sibling && fs::exists(p / "procthor" / name)) return (p / "procthor" / name).string();
    if (p == p.parent_path()) break;
  }
  return {};
}

}  // namespace

namespace {

/// The first non-blank line of a JSON Lines file, parsed; nullopt if the file has none.
std::optional<json> first_line(const std::string& path, const Limits& limits) {
  LineReader in(path, limits);
  std::string line;
  while (in.next(line))
    if (line.find_first_not_of(" \t") != std::string::npos)
      return parse_json(line, path + ":" + std::to_string(in.line_number()), limits);
  return std::nullopt;
}

}  // namespace

InputFormat detect_format(const std::string& path, const Limits& limits) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (is_scan_folder(path)) return InputFormat::scannet;
    unknown_format(path);
  }
  InputFormat f = InputFormat::automatic;
  if (is_json_lines_path(path)) {
    if (const auto j = first_line(path, limits)) f = detect_json(*j);
  } else {
    f = detect_json(read_json_file(path, limits));
  }
  if (f == InputFormat::automatic) unknown_format(path);
  return f;
}

bool is_scene_lines(const std::string& path, const Limits& limits) {
  if (!is_json_lines_path(path)) return false;
  try {
    const auto j = first_line(path, limits);
    return j && detect_json(*j) != InputFormat::automatic;
  } catch (const Error&) {
    return false;  // unreadable or not JSON: not a scene list
  }
}

std::vector<std::string> expand_inputs(const std::string& path, std::vector<std::string>* skipped) {
  std::error_code ec;
  require_exists(path);  // "no such file or folder", a link loop, ... by name
  if (!fs::is_directory(path, ec) || is_scan_folder(path)) return {path};
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(path, ec)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(".")) continue;  // hidden files and our own temporary outputs
    std::error_code type_ec;
    const bool dir = e.is_directory(type_ec);
    const bool scene_name = name.ends_with(".json") || name.ends_with(".json.gz") || is_json_lines_path(name);
    if (!dir && scene_name && !e.is_regular_file(type_ec)) {
      if (skipped) skipped->push_back(e.path().string());
      continue;
    }
    if (dir ? is_scan_folder(e.path()) : scene_name) out.push_back(e.path().string());
  }
  if (ec) throw Error(ErrorCode::io, path, "", "cannot list the folder: " + ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

struct SceneLoader::Cache {
  std::map<std::string, AssetDatabase> asset_dbs;
  std::map<std::string, Scene> ithor_rooms;
  std::unique_ptr<ScanNetLabelMap> labels;
  std::optional<LabelNames> spark_labels;
};

SceneLoader::SceneLoader(LoadOptions opts) : opts_(std::move(opts)), cache_(std::make_unique<Cache>()) {}
SceneLoader::~SceneLoader() = default;
SceneLoader::SceneLoader(SceneLoader&&) noexcept = default;
SceneLoader& SceneLoader::operator=(SceneLoader&&) noexcept = default;

namespace {

/// The file name without folders and without ".jsonl.gz" / ".jsonl" / ".json.gz" / ".json".
std::string file_stem(const std::string& path) {
  std::string stem = fs::path(path).filename().string();
  for (const char* ext : {".gz", ".jsonl", ".json"})
    if (stem.ends_with(ext)) stem.resize(stem.size() - std::char_traits<char>::length(ext));
  return stem;
}

/// What the AI2-THOR importers (iTHOR rooms, ProcTHOR houses, the rearrangement episodes' base
/// rooms) take from the load options: one conversion, so that no importer misses an option.
ThorImportOptions thor_options(const LoadOptions& o) {
  ThorImportOptions thor;
  thor.limits = o.limits;
  thor.room_type = o.room_type;
  thor.keep_structural = o.keep_structural;
  thor.unknown_assets = o.unknown_assets;
  thor.category_role = o.category_role;
  return thor;
}

/// A house's own id (a non-empty top-level "id" string), if it has one.
std::string own_id(const json& doc, InputFormat fmt) {
  if (fmt == InputFormat::csg_scene) {
    const auto sc = doc.find("scene");
    if (sc != doc.end() && sc->is_object()) {
      const auto id = sc->find("id");
      if (id != sc->end() && id->is_string()) return id->get<std::string>();
    }
    return {};
  }
  if (fmt != InputFormat::procthor || !doc.is_object()) return {};
  const auto id = doc.find("id");
  return id != doc.end() && id->is_string() ? id->get<std::string>() : std::string();
}

}  // namespace

Scene SceneLoader::load_document(
    const json& doc, InputFormat fmt, const std::string& path, const std::string& name, SceneInfo& info) {
  ThorImportOptions thor = thor_options(opts_);
  switch (fmt) {
    case InputFormat::csg_scene: return scene_from_json(doc, name, opts_.limits);
    case InputFormat::ithor: {
      thor.scene_id = thor_scene_id_from_path(path);
      return import_ithor_json(doc, name, thor);
    }
    case InputFormat::procthor: {
      std::string db_path = opts_.asset_db;
      // Only ProcTHOR-10K's JSON Lines files are looked up in the public data's layout: a single
      // JSON file may be a house only by the look of it (a csg-scene without its header).
      if (db_path.empty())
        db_path = find_upwards(fs::absolute(path).parent_path(), "asset-database.json", is_json_lines_path(path));
      if (db_path.empty())
        throw Error(ErrorCode::usage, path, "",
            "a ProcTHOR house needs the asset database: give --asset-db <asset-database.json>");
      auto it = cache_->asset_dbs.find(db_path);
      if (it == cache_->asset_dbs.end())
        it = cache_->asset_dbs.emplace(db_path, AssetDatabase::load(db_path, opts_.limits)).first;
      thor.scene_id = thor_scene_id_from_path(path);
      ProcthorImportStats stats;
      Scene s = import_procthor_json(doc, name, it->second, thor, &stats);
      info.unknown_assets_imported = stats.unknown_imported;
      info.unknown_assets_skipped = stats.unknown_skipped;
      info.static_made_movable = stats.static_made_movable;
      return s;
    }
    case InputFormat::spark_dsg: {
      SparkDsgOptions so;
      so.limits = opts_.limits;
      so.category_role = opts_.category_role;
      so.room_type = opts_.room_type;
      if (!opts_.labels.empty()) {
        if (!cache_->spark_labels) cache_->spark_labels = load_label_names(opts_.labels, opts_.limits);
        so.object_labels = *cache_->spark_labels;
      }
      so.scene_id = file_stem(path);
      return import_spark_dsg_json(doc, name, so);
    }
    case InputFormat::rearrangement:
      throw Error(
          ErrorCode::usage, name, "", "rearrangement episodes are one JSON document, not a line of a JSON Lines file");
    case InputFormat::scannet: throw Error(ErrorCode::usage, name, "", "a ScanNet input is a scan folder, not a file");
    case InputFormat::housekeep:
      throw Error(
          ErrorCode::usage, name, "", "Housekeep episodes are one JSON document, not a line of a JSON Lines file");
    case InputFormat::automatic: break;
  }
  unknown_format(name);
}

void SceneLoader::for_each_episode(
    const std::string& path, const std::function<void(Scene&&, const SceneInfo&)>& on_scene, const json* doc) {
  std::error_code ec;
  std::string rooms = opts_.ithor_rooms;
  if (rooms.empty()) {
    const fs::path guess = fs::absolute(path).parent_path().parent_path() / "ithor" / "rooms";
    if (fs::is_directory(guess, ec)) rooms = guess.string();
  }
  if (rooms.empty())
    throw Error(ErrorCode::usage, path, "",
        "rearrangement episodes need their base iTHOR rooms: give --ithor-rooms <folder of FloorPlan*_physics.json>");
  std::vector<Scene> out;
  const ThorImportOptions thor = thor_options(opts_);  // the base rooms read as an iTHOR room would be
  const std::vector<RearrangementEpisode> episodes =
      doc ? rearrangement_from_json(*doc, path, opts_.limits) : load_rearrangement(path, opts_.limits);
  for (const RearrangementEpisode& ep : episodes) {
    if (ep.index < opts_.episode_first || (opts_.episode_last >= 0 && ep.index > opts_.episode_last)) continue;
    auto it = cache_->ithor_rooms.find(ep.scene);
    if (it == cache_->ithor_rooms.end()) {
      const std::string room_file = (fs::path(rooms) / (ep.scene + "_physics.json")).string();
      ThorImportOptions base = thor;
      base.scene_id = ep.scene;
      it = cache_->ithor_rooms.emplace(ep.scene, import_ithor(room_file, base)).first;
    }
    if (opts_.poses_start) out.push_back(apply_rearrangement(it->second, ep, PoseSet::start));
    if (opts_.poses_target) out.push_back(apply_rearrangement(it->second, ep, PoseSet::target));
  }
  SceneInfo info;
  info.count = out.size();
  for (Scene& s : out) on_scene(std::move(s), info);
}

std::vector<Scene> SceneLoader::load(const std::string& path) {
  std::vector<Scene> out;
  for_each(path, [&](Scene&& s, const SceneInfo&) { out.push_back(std::move(s)); });
  return out;
}

void SceneLoader::for_each(const std::string& path, const std::function<void(Scene&&, const SceneInfo&)>& deliver,
    const std::function<void(const Error&)>& on_line_error) {
  // Ids made from file names (a non-UTF-8 name on disk) must still be UTF-8: they end up in JSON.
  const std::function<void(Scene&&, const SceneInfo&)> on_scene = [&](Scene&& s, const SceneInfo& info) {
    if (!is_valid_utf8(s.id)) s.id = to_valid_utf8(s.id);
    deliver(std::move(s), info);
  };
  std::error_code ec;
  InputFormat fmt = opts_.format;
  if (fs::is_directory(path, ec)) {
    if (fmt == InputFormat::automatic && is_scan_folder(path)) fmt = InputFormat::scannet;
    if (fmt != InputFormat::scannet)
      throw Error(ErrorCode::io, path, "",
          "is a folder, not a scene file or a ScanNet scan folder (a folder of scenes is read file by file)");
    if (opts_.scannet_labels.empty())
      throw Error(ErrorCode::usage, path, "",
          "a ScanNet scan needs the label map: give --scannet-labels <scannetv2-labels.combined.tsv>");
    ScanNetOptions so;
    so.limits = opts_.limits;
    so.keep_structure = opts_.keep_structural;
    Scene s = import_scannet(scannet_inputs_from_folder(path, opts_.scannet_labels), so);
    if (!opts_.room_type.empty())
      for (Room& r : s.rooms) r.type = canonical_room_type(opts_.room_type);
    SceneInfo info;
    info.count = 1;
    on_scene(std::move(s), info);
    return;
  }

  if (is_json_lines_path(path)) {
    // One scene per line; the stem names the scenes that have no id of their own.
    LineReader in(path, opts_.limits);
    const std::string stem = to_valid_utf8(file_stem(path));
    std::string line;
    bool any = false;
    while (in.next(line)) {
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      any = true;
      const std::string name = path + ":" + std::to_string(in.line_number());
      SceneInfo info;
      info.line = in.line_number();
      Scene s;
      json doc;
      if (std::optional<Error> bad = try_parse_json(line, name, opts_.limits, doc)) {
        if (!on_line_error) throw *bad;
        on_line_error(*bad);  // no exception per bad line: a file may hold millions
        continue;
      }
      try {
        const InputFormat f = fmt == InputFormat::automatic ? detect_json(doc) : fmt;
        s = load_document(doc, f, path, name, info);
        const std::string own = own_id(doc, f);
        s.id = own.empty() ? stem + ":" + std::to_string(in.line_number()) : own;
      } catch (const Error& e) {
        // A missing asset database or label map is about the command line, not this line.
        if (!on_line_error || e.code() == ErrorCode::usage) throw;
        on_line_error(e);
        continue;
      }
      on_scene(std::move(s), info);
    }
    // A list of no scene is a mistake (a wrong or truncated file), not a run with nothing to do.
    if (!any)
      throw Error(ErrorCode::parse, path, "",
          in.line_number() == 0 ? "the JSON Lines file is empty: no scene lines"
                                : "the JSON Lines file has only blank lines: no scene");
    return;
  }

  // A forced rearrangement input is not parsed here: the importer reads the (large) file itself.
  if (fmt == InputFormat::rearrangement) return for_each_episode(path, on_scene);

  const json doc = read_json_file(path, opts_.limits);
  if (fmt == InputFormat::automatic) fmt = detect_json(doc);
  if (fmt == InputFormat::rearrangement) return for_each_episode(path, on_scene, &doc);  // parsed once
  if (fmt == InputFormat::housekeep) {
    HousekeepOptions ho;
    ho.limits = opts_.limits;
    ho.episode_first = opts_.episode_first;
    ho.episode_last = opts_.episode_last;
    std::vector<Scene> scenes = import_housekeep_json(doc, path, ho);
    SceneInfo info;
    info.count = scenes.size();
    for (Scene& s : scenes) on_scene(std::move(s), info);
    return;
  }
  SceneInfo info;
  info.count = 1;
  on_scene(load_document(doc, fmt, path, path, info), info);
}

std::vector<Scene> load_scenes(const std::string& path, const LoadOptions& opts) {
  return SceneLoader(opts).load(path);
}

}  // namespace csg::io
