#include "csg/io/load.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

#include "csg/io/ithor.hpp"
#include "csg/io/json.hpp"
#include "csg/io/procthor.hpp"
#include "csg/io/rearrangement.hpp"
#include "csg/io/scannet.hpp"
#include "csg/io/scene_json.hpp"

namespace csg::io {

namespace fs = std::filesystem;

const char* to_string(InputFormat f) noexcept {
  switch (f) {
    case InputFormat::csg_scene: return "csg-scene";
    case InputFormat::ithor: return "ithor";
    case InputFormat::procthor: return "procthor";
    case InputFormat::rearrangement: return "rearrangement";
    case InputFormat::scannet: return "scannet";
    case InputFormat::automatic: break;
  }
  return "auto";
}

bool parse_input_format(std::string_view s, InputFormat& out) noexcept {
  for (InputFormat f : {InputFormat::automatic, InputFormat::csg_scene, InputFormat::ithor, InputFormat::procthor,
                        InputFormat::rearrangement, InputFormat::scannet})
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

[[noreturn]] void unknown_format(const std::string& path) {
  throw Error(ErrorCode::unsupported, path, "",
              "not a known scene format (csg-scene, AI2-THOR object metadata, ProcTHOR house, rearrangement "
              "episodes, ScanNet scan folder); give --format to force one");
}

std::string find_upwards(const fs::path& start, const std::string& name) {
  for (fs::path p = start; !p.empty(); p = p.parent_path()) {
    if (fs::exists(p / name)) return (p / name).string();
    if (p == p.parent_path()) break;
  }
  return {};
}

}  // namespace

InputFormat detect_format(const std::string& path, const Limits& limits) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (is_scan_folder(path)) return InputFormat::scannet;
    unknown_format(path);
  }
  const InputFormat f = detect_json(read_json_file(path, limits));
  if (f == InputFormat::automatic) unknown_format(path);
  return f;
}

std::vector<std::string> expand_inputs(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(ErrorCode::io, path, "", "no such file or folder");
  if (!fs::is_directory(path, ec) || is_scan_folder(path)) return {path};
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(path, ec)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(".")) continue;  // hidden files and our own temporary outputs
    if (e.is_directory() ? is_scan_folder(e.path()) : (name.ends_with(".json") || name.ends_with(".json.gz")))
      out.push_back(e.path().string());
  }
  if (ec) throw Error(ErrorCode::io, path, "", "cannot list the folder: " + ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

struct SceneLoader::Cache {
  std::map<std::string, AssetDatabase> asset_dbs;
  std::map<std::string, Scene> ithor_rooms;
  std::unique_ptr<ScanNetLabelMap> labels;
};

SceneLoader::SceneLoader(LoadOptions opts) : opts_(std::move(opts)), cache_(std::make_unique<Cache>()) {}
SceneLoader::~SceneLoader() = default;
SceneLoader::SceneLoader(SceneLoader&&) noexcept = default;
SceneLoader& SceneLoader::operator=(SceneLoader&&) noexcept = default;

std::vector<Scene> SceneLoader::load(const std::string& path) {
  std::error_code ec;
  ThorImportOptions thor;
  thor.limits = opts_.limits;
  thor.room_type = opts_.room_type;
  thor.keep_structural = opts_.keep_structural;

  InputFormat fmt = opts_.format;
  if (fs::is_directory(path, ec)) {
    if (fmt == InputFormat::automatic && is_scan_folder(path)) fmt = InputFormat::scannet;
    if (fmt != InputFormat::scannet) unknown_format(path);
    if (opts_.scannet_labels.empty())
      throw Error(ErrorCode::usage, path, "", "a ScanNet scan needs the label map: give --scannet-labels <scannetv2-labels.combined.tsv>");
    ScanNetOptions so;
    so.limits = opts_.limits;
    so.keep_structure = opts_.keep_structural;
    Scene s = import_scannet(scannet_inputs_from_folder(path, opts_.scannet_labels), so);
    if (!opts_.room_type.empty())
      for (Room& r : s.rooms) r.type = canonical_room_type(opts_.room_type);
    return {std::move(s)};
  }

  json doc;
  // A forced rearrangement input is not parsed here: the importer reads the (large) file itself.
  if (fmt != InputFormat::rearrangement) {
    doc = read_json_file(path, opts_.limits);
    if (fmt == InputFormat::automatic) fmt = detect_json(doc);
  }
  switch (fmt) {
    case InputFormat::csg_scene: return {scene_from_json(doc, path, opts_.limits)};
    case InputFormat::ithor: {
      thor.scene_id = thor_scene_id_from_path(path);
      return {import_ithor_json(doc, path, thor)};
    }
    case InputFormat::procthor: {
      std::string db_path = opts_.asset_db;
      if (db_path.empty()) db_path = find_upwards(fs::absolute(path).parent_path(), "asset-database.json");
      if (db_path.empty())
        throw Error(ErrorCode::usage, path, "", "a ProcTHOR house needs the asset database: give --asset-db <asset-database.json>");
      auto it = cache_->asset_dbs.find(db_path);
      if (it == cache_->asset_dbs.end()) it = cache_->asset_dbs.emplace(db_path, AssetDatabase::load(db_path, opts_.limits)).first;
      thor.scene_id = thor_scene_id_from_path(path);
      return {import_procthor_json(doc, path, it->second, thor)};
    }
    case InputFormat::rearrangement: {
      std::string rooms = opts_.ithor_rooms;
      if (rooms.empty()) {
        const fs::path guess = fs::absolute(path).parent_path().parent_path() / "ithor" / "rooms";
        if (fs::is_directory(guess, ec)) rooms = guess.string();
      }
      if (rooms.empty())
        throw Error(ErrorCode::usage, path, "",
                    "rearrangement episodes need their base iTHOR rooms: give --ithor-rooms <folder of FloorPlan*_physics.json>");
      std::vector<Scene> out;
      for (const RearrangementEpisode& ep : load_rearrangement(path, opts_.limits)) {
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
      return out;
    }
    case InputFormat::scannet:
      throw Error(ErrorCode::usage, path, "", "a ScanNet input is a scan folder, not a file");
    case InputFormat::automatic: break;
  }
  unknown_format(path);
}

std::vector<Scene> load_scenes(const std::string& path, const LoadOptions& opts) { return SceneLoader(opts).load(path); }

}  // namespace csg::io
