#include "csg/io/scene_json.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>

#include "csg/io/atomic_file.hpp"
#include "csg/version.hpp"

namespace csg::io {

namespace {

constexpr const char* kUpAxis = "z";
constexpr const char* kFloorPlane = "xy";
constexpr const char* kUnits = "m";

void check_header(const JsonField& root) {
  if (!root.is_object()) root.expected("a JSON object (a csg-scene document)");
  const auto header = root.find("header");
  if (!header)
    throw Error(ErrorCode::version, root.file(), "header",
        "missing header: this is not a csg-scene file (convert other formats with csg-build)");
  const std::string format = (*header)["format"].string();
  if (format != kSceneFormat)
    throw Error(ErrorCode::version, root.file(), "header.format",
        "format is '" + format + "', expected 'csg-scene' (convert other formats with csg-build)");
  const long long version = (*header)["version"].integer();
  if (version < 1 || version > kSceneFormatVersion)
    throw Error(ErrorCode::version, root.file(), "header.version",
        "version " + std::to_string(version) + " is not supported by libcsg " + version_string() +
            " (reads versions 1.." + std::to_string(kSceneFormatVersion) + "); upgrade libcsg");
  if (auto up = header->find("up_axis"); up && up->string() != kUpAxis)
    up->fail(ErrorCode::invalid, "up axis must be 'z' (the library frame is z-up)");
  if (auto fp = header->find("floor_plane"); fp && fp->string() != kFloorPlane)
    fp->fail(ErrorCode::invalid, "floor plane must be 'xy'");
  if (auto u = header->find("units"); u && u->string() != kUnits) u->fail(ErrorCode::invalid, "units must be 'm'");
}

Box read_box(const JsonField& f) { return Box{f["center"].vec3(), f["size"].vec3()}; }

}  // namespace

bool is_scene_document(const json& doc) noexcept {
  if (!doc.is_object()) return false;
  const auto h = doc.find("header");
  if (h == doc.end() || !h->is_object()) return false;
  const auto f = h->find("format");
  return f != h->end() && f->is_string() && f->get_ref<const std::string&>() == kSceneFormat;
}

Scene scene_from_json(const json& doc, const std::string& file, const Limits& limits) {
  const JsonField root(doc, file, "", &limits);
  check_header(root);
  Scene s;
  s.source = "csg-scene";
  if (auto sc = root.find("scene")) {
    if (auto id = sc->find("id")) s.id = id->string();
    if (auto src = sc->find("source")) s.source = src->string();
  }
  if (auto rooms = root.find("rooms")) {
    const std::size_t n = rooms->array_size(limits.max_rooms);
    s.rooms.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const JsonField r = rooms->at(i);
      Room room;
      room.id = r["id"].string();
      if (auto t = r.find("type")) room.type = t->string();
      if (auto poly = r.find("polygon")) {
        const std::size_t m = poly->array_size(limits.max_polygon_vertices);
        room.polygon.reserve(m);
        for (std::size_t k = 0; k < m; ++k) room.polygon.push_back(poly->at(k).vec2());
      }
      s.rooms.push_back(std::move(room));
    }
  }
  const JsonField objs = root["objects"];
  const std::size_t n = objs.array_size(limits.max_objects);
  s.objects.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const JsonField o = objs.at(i);
    Object obj;
    obj.id = o["id"].string();
    obj.category = o["category"].string();
    const JsonField role = o["role"];
    if (!parse_role(role.string(), obj.role)) role.fail(ErrorCode::invalid, "role must be 'stationary' or 'movable'");
    obj.box = read_box(o["box"]);
    obj.position = o.has("position") ? o["position"].vec3() : obj.box.center;
    if (auto yaw = o.find("yaw")) obj.yaw = yaw->number();
    if (auto p = o.find("parent")) obj.parent = p->string();
    if (auto rel = o.find("relation")) {
      if (!parse_relation(rel->string(), obj.relation)) rel->fail(ErrorCode::invalid, "relation must be 'on' or 'in'");
    } else if (!obj.parent.empty()) {
      o["relation"];  // throws: a parent needs a relation
    }
    if (auto room = o.find("room")) obj.room = room->string();
    if (auto v = o.find("openable")) obj.openable = v->boolean();
    if (auto v = o.find("open")) obj.is_open = v->boolean();
    if (auto v = o.find("asset")) obj.asset = v->string();
    if (auto v = o.find("name")) obj.name = v->string();
    if (auto v = o.find("asset_unknown")) obj.asset_unknown = v->boolean();
    if (auto v = o.find("known")) obj.known = v->boolean();
    if (auto v = o.find("acceptable")) {
      const std::size_t m = v->array_size(limits.max_objects);
      obj.acceptable.reserve(m);
      for (std::size_t k = 0; k < m; ++k) obj.acceptable.push_back(v->at(k).string());
    }
    s.objects.push_back(std::move(obj));
  }
  if (s.id.empty()) {
    // An anonymous scene is named after its file, so batch outputs never collide.
    std::string stem = std::filesystem::path(file).filename().string();
    for (const char* ext : {".gz", ".json"})
      if (stem.ends_with(ext)) stem.resize(stem.size() - std::strlen(ext));
    s.id = stem;
  }
  if (auto robot = root.find("robot")) {
    RobotPose pose;
    pose.position = (*robot)["position"].vec2();
    if (auto yaw = robot->find("yaw")) pose.yaw = yaw->number();
    s.robot = pose;
  }
  validate(s, file);
  try {
    s.reindex();
  } catch (const Error& e) {
    throw e.with_file(file);
  }
  return s;
}

ordered_json scene_to_json(const Scene& s) {
  ordered_json doc;
  doc["header"] = {{"format", kSceneFormat}, {"version", kSceneFormatVersion}, {"units", kUnits}, {"up_axis", kUpAxis},
      {"floor_plane", kFloorPlane}, {"generator", std::string("libcsg ") + version_string()}};
  doc["scene"] = {{"id", s.id}, {"source", s.source}};
  ordered_json rooms = ordered_json::array();
  for (const Room& r : s.rooms) {
    ordered_json poly = ordered_json::array();
    for (const Vec2& p : r.polygon) poly.push_back(to_json_array(p));
    rooms.push_back({{"id", r.id}, {"type", r.type}, {"polygon", std::move(poly)}});
  }
  doc["rooms"] = std::move(rooms);
  ordered_json objs = ordered_json::array();
  for (const Object& o : s.objects) {
    ordered_json j;
    j["id"] = o.id;
    j["category"] = o.category;
    j["role"] = to_string(o.role);
    j["position"] = to_json_array(o.position);
    j["box"] = {{"center", to_json_array(o.box.center)}, {"size", to_json_array(o.box.size)}};
    if (o.yaw) j["yaw"] = *o.yaw;
    if (!o.parent.empty()) {
      j["parent"] = o.parent;
      j["relation"] = to_string(o.relation);
    }
    if (!o.room.empty()) j["room"] = o.room;
    if (o.openable) {
      j["openable"] = true;
      j["open"] = o.is_open;
    }
    if (!o.asset.empty()) j["asset"] = o.asset;
    if (!o.name.empty()) j["name"] = o.name;
    if (o.asset_unknown) j["asset_unknown"] = true;
    if (!o.acceptable.empty()) j["acceptable"] = o.acceptable;
    if (o.known) j["known"] = true;
    objs.push_back(std::move(j));
  }
  doc["objects"] = std::move(objs);
  if (s.robot) doc["robot"] = {{"position", to_json_array(s.robot->position)}, {"yaw", s.robot->yaw}};
  return doc;
}

Scene load_scene(const std::string& path, const Limits& limits) {
  return scene_from_json(read_json_file(path, limits), path, limits);
}

void save_scene(const Scene& scene, const std::string& path) {
  write_file_atomic(path, scene_to_json(scene).dump(2) + "\n");
}

}  // namespace csg::io
