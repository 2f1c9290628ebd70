#include "csg/io/importers.hpp"

#include <filesystem>

#include "csg/error.hpp"
#include "csg/io/housekeep.hpp"
#include "csg/io/ithor.hpp"
#include "csg/io/lines.hpp"
#include "csg/io/load.hpp"
#include "csg/io/procthor.hpp"
#include "csg/io/rearrangement.hpp"
#include "csg/io/scannet.hpp"
#include "csg/io/scene_json.hpp"
#include "csg/io/spark_dsg.hpp"

namespace csg::io {

namespace fs = std::filesystem;

namespace {

void emit_one(const SceneSink& emit, Scene&& s, SceneInfo info = {}) {
  info.count = 1;
  emit(std::move(s), info);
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

bool is_thor_object(const json& o) { return o.is_object() && o.contains("objectType") && o.contains("objectId"); }

std::string string_field(const json& o, const char* key) {
  if (!o.is_object()) return {};
  const auto it = o.find(key);
  return it != o.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// --- csg-scene ---------------------------------------------------------------------------------

bool detect_csg_scene(const json& doc) { return is_scene_document(doc); }

void import_csg_scene(const ImportContext& c, const json* doc, const SceneSink& emit) {
  emit_one(emit, scene_from_json(*doc, c.name, c.options.limits));
}

std::string csg_scene_id(const json& doc) {
  const auto sc = doc.find("scene");
  return sc != doc.end() ? string_field(*sc, "id") : std::string();
}

// --- spark-dsg ---------------------------------------------------------------------------------

bool detect_spark_dsg(const json& doc) { return is_spark_dsg_document(doc); }

void import_spark_dsg(const ImportContext& c, const json* doc, const SceneSink& emit) {
  const LoadOptions& o = c.options;
  SparkDsgOptions so;
  so.limits = o.limits;
  so.category_role = o.category_role;
  so.room_type = o.room_type;
  if (!o.labels.empty())
    so.object_labels =
        c.cache.get<LabelNames>("spark-dsg:" + o.labels, [&] { return load_label_names(o.labels, o.limits); });
  so.scene_id = json_file_stem(c.path);
  emit_one(emit, import_spark_dsg_json(*doc, c.name, so));
}

// --- housekeep ---------------------------------------------------------------------------------

bool detect_housekeep(const json& doc) { return is_housekeep_document(doc); }

void import_housekeep(const ImportContext& c, const json* doc, const SceneSink& emit) {
  HousekeepOptions ho;
  ho.limits = c.options.limits;
  ho.episode_first = c.options.episode_first;
  ho.episode_last = c.options.episode_last;
  std::vector<Scene> scenes = import_housekeep_json(*doc, c.path, ho);
  SceneInfo info;
  info.count = scenes.size();
  for (Scene& s : scenes) emit(std::move(s), info);
}

// --- procthor ----------------------------------------------------------------------------------

bool detect_procthor(const json& j) {
  return j.is_object() && j.contains("rooms") && j.contains("objects") && j["objects"].is_array();
}

void import_procthor(const ImportContext& c, const json* doc, const SceneSink& emit) {
  std::string db_path = c.options.asset_db;
  // Only ProcTHOR-10K's JSON Lines files are looked up in the public data's layout: a single
  // JSON file may be a house only by the look of it (a csg-scene without its header).
  if (db_path.empty())
    db_path = find_upwards(fs::absolute(c.path).parent_path(), "asset-database.json", is_json_lines_path(c.path));
  if (db_path.empty())
    throw Error(ErrorCode::usage, c.path, "",
        "a ProcTHOR house needs the asset database: give --asset-db <asset-database.json>");
  const AssetDatabase& db =
      c.cache.get<AssetDatabase>("procthor:" + db_path, [&] { return AssetDatabase::load(db_path, c.options.limits); });
  ThorImportOptions thor = thor_options(c.options);
  thor.scene_id = thor_scene_id_from_path(c.path);
  ProcthorImportStats stats;
  Scene s = import_procthor_json(*doc, c.name, db, thor, &stats);
  SceneInfo info;
  info.unknown_assets_imported = stats.unknown_imported;
  info.unknown_assets_skipped = stats.unknown_skipped;
  info.static_made_movable = stats.static_made_movable;
  emit_one(emit, std::move(s), info);
}

std::string procthor_id(const json& doc) { return string_field(doc, "id"); }

// --- ithor -------------------------------------------------------------------------------------

bool detect_ithor(const json& j) {
  if (j.is_array()) return !j.empty() && is_thor_object(j.front());
  if (!j.is_object() || j.empty()) return false;
  const auto objects = j.find("objects");
  if (objects != j.end() && objects->is_array() && !objects->empty() && is_thor_object(objects->front())) return true;
  return is_thor_object(j.begin().value());
}

void import_ithor(const ImportContext& c, const json* doc, const SceneSink& emit) {
  ThorImportOptions thor = thor_options(c.options);
  thor.scene_id = thor_scene_id_from_path(c.path);
  emit_one(emit, import_ithor_json(*doc, c.name, thor));
}

// --- rearrangement -----------------------------------------------------------------------------

bool detect_rearrangement(const json& j) {
  if (!j.is_object() || j.empty()) return false;
  const json& first = j.begin().value();
  return first.is_array() && !first.empty() && first.front().is_object() && first.front().contains("starting_poses");
}

void import_rearrangement(const ImportContext& c, const json* doc, const SceneSink& emit) {
  const LoadOptions& o = c.options;
  std::error_code ec;
  std::string rooms = o.ithor_rooms;
  if (rooms.empty()) {
    const fs::path guess = fs::absolute(c.path).parent_path().parent_path() / "ithor" / "rooms";
    if (fs::is_directory(guess, ec)) rooms = guess.string();
  }
  if (rooms.empty())
    throw Error(ErrorCode::usage, c.path, "",
        "rearrangement episodes need their base iTHOR rooms: give --ithor-rooms <folder of FloorPlan*_physics.json>");
  std::vector<Scene> out;
  const ThorImportOptions thor = thor_options(o);  // the base rooms read as an iTHOR room would be
  const std::vector<RearrangementEpisode> episodes =
      doc ? rearrangement_from_json(*doc, c.path, o.limits) : load_rearrangement(c.path, o.limits);
  for (const RearrangementEpisode& ep : episodes) {
    if (ep.index < o.episode_first || (o.episode_last >= 0 && ep.index > o.episode_last)) continue;
    const std::string room_file = (fs::path(rooms) / (ep.scene + "_physics.json")).string();
    const Scene& base = c.cache.get<Scene>("rearrangement:" + room_file, [&] {
      ThorImportOptions t = thor;
      t.scene_id = ep.scene;
      return csg::io::import_ithor(room_file, t);
    });
    if (o.poses_start) out.push_back(apply_rearrangement(base, ep, PoseSet::start));
    if (o.poses_target) out.push_back(apply_rearrangement(base, ep, PoseSet::target));
  }
  SceneInfo info;
  info.count = out.size();
  for (Scene& s : out) emit(std::move(s), info);
}

// --- scannet -----------------------------------------------------------------------------------

bool detect_scan_folder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 17 && name.ends_with(".aggregation.json")) return true;
  }
  return false;
}

void import_scan_folder(const ImportContext& c, const json*, const SceneSink& emit) {
  const LoadOptions& o = c.options;
  if (o.scannet_labels.empty())
    throw Error(ErrorCode::usage, c.path, "",
        "a ScanNet scan needs the label map: give --scannet-labels <scannetv2-labels.combined.tsv>");
  ScanNetOptions so;
  so.limits = o.limits;
  so.keep_structure = o.keep_structural;
  Scene s = import_scannet(scannet_inputs_from_folder(c.path, o.scannet_labels), so);
  if (!o.room_type.empty())
    for (Room& r : s.rooms) r.type = canonical_room_type(o.room_type);
  emit_one(emit, std::move(s));
}

// Detection order: the self-describing formats first; ProcTHOR before iTHOR (a house's objects
// are not AI2-THOR object metadata, but an object with "rooms" is a house).
const Importer kImporters[] = {
    {.name = "csg-scene",
        .description = "csg-scene",
        .detect = detect_csg_scene,
        .in_lines = true,
        .import = import_csg_scene,
        .own_id = csg_scene_id},
    {.name = "spark-dsg",
        .description = "Spark-DSG graph",
        .detect = detect_spark_dsg,
        .in_lines = true,
        .import = import_spark_dsg},
    {.name = "housekeep", .description = "Housekeep episodes", .detect = detect_housekeep, .import = import_housekeep},
    {.name = "procthor",
        .description = "ProcTHOR house or JSON Lines of them",
        .detect = detect_procthor,
        .in_lines = true,
        .import = import_procthor,
        .own_id = procthor_id},
    {.name = "ithor",
        .description = "AI2-THOR object metadata",
        .detect = detect_ithor,
        .in_lines = true,
        .import = import_ithor},
    {.name = "rearrangement",
        .description = "rearrangement episodes",
        .detect = detect_rearrangement,
        .reads_file = true,
        .import = import_rearrangement},
    {.name = "scannet",
        .description = "ScanNet scan folder",
        .detect_folder = detect_scan_folder,
        .import = import_scan_folder},
};

}  // namespace

std::string json_file_stem(const std::string& path) {
  std::string stem = fs::path(path).filename().string();
  for (const char* ext : {".gz", ".jsonl", ".json"})
    if (stem.ends_with(ext)) stem.resize(stem.size() - std::char_traits<char>::length(ext));
  return stem;
}

std::span<const Importer> importers() noexcept { return kImporters; }

const Importer* find_importer(std::string_view name, std::span<const Importer> extra) noexcept {
  for (const Importer& i : extra)
    if (name == i.name) return &i;
  for (const Importer& i : kImporters)
    if (name == i.name) return &i;
  return nullptr;
}

std::string format_names() {
  std::string names = "auto";
  for (const Importer& i : kImporters) names += std::string(", ") + i.name;
  return names;
}

void check_format(std::string_view name, const char* field, std::span<const Importer> extra) {
  if (name != "auto" && !find_importer(name, extra))
    throw Error(
        ErrorCode::usage, "", field, "unknown format '" + std::string(name) + "' (one of: " + format_names() + ")");
}

}  // namespace csg::io
