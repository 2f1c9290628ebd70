#include "csg/io/procthor.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "csg/support.hpp"
#include "csg/words.hpp"

namespace csg::io {

AssetDatabase AssetDatabase::load(const std::string& path, const Limits& limits) {
  return from_json(read_json_file(path, limits), path, limits);
}

AssetDatabase AssetDatabase::from_json(const json& j, const std::string& file, const Limits& limits) {
  const JsonField top(j, file, "", &limits);
  if (!top.is_object()) top.expected("an object (objectType -> list of assets)");
  AssetDatabase db;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const JsonField list(it.value(), file, it.key(), &limits);
    const std::size_t n = list.array_size(limits.max_objects);
    for (std::size_t i = 0; i < n; ++i) {
      const JsonField a = list.at(i);
      AssetInfo info;
      const JsonField id = a["assetId"];
      info.asset_id = id.string();
      if (info.asset_id.empty()) id.fail(ErrorCode::invalid, "assetId is empty");
      const JsonField type = a["objectType"];
      info.object_type = type.string();
      if (info.object_type.empty()) type.fail(ErrorCode::invalid, "objectType is empty");
      if (auto p = a.find("primaryProperty")) info.primary_property = p->string();
      const JsonField bb = a["boundingBox"];
      info.size = unity_to_library(bb.xyz());
      if ((info.size.array() < 0).any()) bb.fail(ErrorCode::invalid, "bounding box size must be >= 0");
      if (auto sp = a.find("secondaryProperties")) {
        const std::size_t m = sp->array_size(1000);
        for (std::size_t k = 0; k < m; ++k) info.openable |= sp->at(k).string() == "CanOpen";
      }
      if (db.assets_.size() >= limits.max_objects)
        a.fail(ErrorCode::limit, "more than " + std::to_string(limits.max_objects) + " assets");
      if (!db.index_.emplace(info.asset_id, db.assets_.size()).second)
        id.fail(ErrorCode::invalid, "duplicate assetId '" + info.asset_id + "'");
      db.assets_.push_back(std::move(info));
    }
  }
  return db;
}

const AssetInfo* AssetDatabase::find(std::string_view asset_id) const {
  const auto it = index_.find(std::string(asset_id));
  return it == index_.end() ? nullptr : &assets_[it->second];
}

Vec2 rotated_extents(const Vec2& size_xy, double yaw_deg) {
  double a = std::fmod(yaw_deg, 90.0);
  if (a < 0) a += 90.0;
  constexpr double snap = 0.01;  // degrees; house files carry 179.99998 for 180
  if (a < snap || a > 90.0 - snap) {
    const long quarter = std::lround(yaw_deg / 90.0);
    return (quarter % 2 == 0) ? size_xy : Vec2(size_xy.y(), size_xy.x());
  }
  const double r = yaw_deg * std::numbers::pi / 180.0;
  const double c = std::abs(std::cos(r)), s = std::abs(std::sin(r));
  return Vec2(c * size_xy.x() + s * size_xy.y(), s * size_xy.x() + c * size_xy.y());
}

std::string unknown_asset_category(std::string_view object_type) {
  // Objaverse types are "Obja" + the CamelCase name of the thing.
  if (object_type.size() > 4 && object_type.substr(0, 4) == "Obja" && object_type[4] >= 'A' && object_type[4] <= 'Z')
    object_type.remove_prefix(4);
  return words_of(object_type);
}

namespace {

struct Importer {
  const ThorImportOptions& opts;
  const AssetDatabase& db;
  Scene& scene;
  ProcthorImportStats& stats;
  std::unordered_map<std::string, std::size_t> index{};

  void add_children(const JsonField& f, const std::string& parent, std::size_t depth) {
    if (auto ch = f.find("children")) {
      const std::size_t n = ch->array_size(opts.limits.max_objects);
      for (std::size_t k = 0; k < n; ++k) add(ch->at(k), parent, depth + 1);
    }
  }

  /// Category, role and box of an object whose asset the database lacks (see procthor.hpp).
  void guess_unknown(const JsonField& f, const JsonField& asset, const std::string& parent, Object& o) const {
    const auto type = f.find("objectType");
    if (!type)
      asset.fail(ErrorCode::invalid, "unknown assetId '" + o.asset +
                                         "' (not in the asset database) and no objectType to import it by "
                                         "(--unknown-assets skip leaves such objects out)");
    o.category = unknown_asset_category(type->string());
    if (o.category.empty()) type->fail(ErrorCode::invalid, "objectType has no letters to name a category by");
    bool kinematic = false;
    if (auto k = f.find("kinematic")) kinematic = k->boolean();
    bool has_children = false;
    if (auto ch = f.find("children")) has_children = ch->array_size(opts.limits.max_objects) > 0;
    if (kinematic || has_children) {
      o.role = Role::stationary;  // fixed in place by the generator, or holding other objects
    } else if (const auto r = category_role(opts.category_role, o.category)) {
      o.role = *r;
    } else {
      o.role = parent.empty() ? Role::stationary : Role::movable;  // ProcTHOR places small objects on receptacles
    }
    const double side = o.role == Role::movable ? kUnknownMovableBox : kUnknownStationaryBox;
    o.box.center = o.position;
    o.box.size = Vec3::Constant(side);
    o.asset_unknown = true;
  }

  void add(const JsonField& f, const std::string& parent, std::size_t depth) {
    if (depth > 64) f.fail(ErrorCode::limit, "children nested more than 64 levels deep");
    if (!f.is_object()) f.expected("an object");
    if (scene.objects.size() >= opts.limits.max_objects)
      f.fail(ErrorCode::limit, "more than " + std::to_string(opts.limits.max_objects) + " objects");
    Object o;
    const JsonField asset = f["assetId"];
    o.asset = asset.string();
    const AssetInfo* info = db.find(o.asset);
    if (!info) {
      if (opts.unknown_assets == UnknownAssets::error)
        asset.fail(ErrorCode::invalid, "unknown assetId '" + o.asset + "' (not in the asset database)");
      if (opts.unknown_assets == UnknownAssets::skip) {
        ++stats.unknown_skipped;
        add_children(f, parent, depth);
        return;
      }
    }
    const JsonField id = f["id"];
    o.id = id.string();
    if (o.id.empty()) id.fail(ErrorCode::invalid, "object id is empty");
    if (auto v = f.find("openness")) o.is_open = v->number() > 0;
    o.position = unity_to_library(f["position"].xyz());
    double yaw_deg = 0;
    if (auto r = f.find("rotation")) yaw_deg = (*r)["y"].number();
    o.yaw = unity_yaw_to_library(yaw_deg);
    if (info) {
      o.category = info->object_type;
      o.role = info->primary_property == "CanPickup" ? Role::movable : Role::stationary;
      // RoboTHOR's decorative mugs, pens and books are Static in the database but are what a
      // robot is asked to find: the type decides, not the asset.
      if (info->primary_property == "Static" && category_role(opts.category_role, o.category) == Role::movable) {
        o.role = Role::movable;
        ++stats.static_made_movable;
      }
      o.openable = info->openable;
      // A turn about the vertical gives the same footprint extents whichever way it is measured.
      const Vec2 ext = rotated_extents(info->size.head<2>(), yaw_deg);
      o.box.center = o.position;
      o.box.size = Vec3(ext.x(), ext.y(), info->size.z());
    } else {
      guess_unknown(f, asset, parent, o);
      ++stats.unknown_imported;
    }
    if (!parent.empty()) {
      o.parent = parent;
      o.relation = box_relation(o.box, scene.objects[index.at(parent)].box);
    }
    o.room = room_of(f, o.position.head<2>());
    if (!index.emplace(o.id, scene.objects.size()).second)
      id.fail(ErrorCode::invalid, "duplicate object id '" + o.id + "'");
    const std::string me = o.id;
    scene.objects.push_back(std::move(o));
    add_children(f, me, depth);
  }

  std::string room_of(const JsonField& f, const Vec2& p) const {
    if (const Room* r = scene.room_at(p)) return r->id;
    const Room* best = nullptr;
    double d = std::numeric_limits<double>::infinity();
    for (const Room& r : scene.rooms) {
      const double e = polygon_boundary_distance(r.polygon, p);
      if (e < d) {
        d = e;
        best = &r;
      }
    }
    if (best && d <= kRoomSnapTolerance) return best->id;
    f["position"].fail(ErrorCode::invalid,
        "object lies in no room (" +
            (best ? "nearest floor polygon is " + std::to_string(d) + " m away" : std::string("no rooms")) + ")");
  }
};

}  // namespace

Scene import_procthor(
    const std::string& house_path, const AssetDatabase& db, const ThorImportOptions& opts, ProcthorImportStats* stats) {
  return import_procthor_json(read_json_file(house_path, opts.limits), house_path, db, opts, stats);
}

Scene import_procthor_json(const json& house, const std::string& file, const AssetDatabase& db,
    const ThorImportOptions& opts, ProcthorImportStats* stats) {
  const Limits& lim = opts.limits;
  const JsonField top(house, file, "", &lim);
  if (!top.is_object()) top.expected("an object (an AI2-THOR house)");
  Scene scene;
  scene.id = opts.scene_id.empty() ? thor_scene_id_from_path(file) : opts.scene_id;
  scene.source = "procthor";

  const JsonField rooms = top["rooms"];
  const std::size_t nr = rooms.array_size(lim.max_rooms);
  for (std::size_t i = 0; i < nr; ++i) {
    const JsonField r = rooms.at(i);
    Room room;
    const JsonField id = r["id"];
    room.id = id.string();
    if (room.id.empty()) id.fail(ErrorCode::invalid, "room id is empty");
    for (const Room& other : scene.rooms)
      if (other.id == room.id) id.fail(ErrorCode::invalid, "duplicate room id '" + room.id + "'");
    room.type = canonical_room_type(opts.room_type.empty() ? r["roomType"].string() : opts.room_type);
    if (room.type.empty()) r["roomType"].fail(ErrorCode::invalid, "roomType is empty");
    const JsonField poly = r["floorPolygon"];
    const std::size_t nv = poly.array_size(lim.max_polygon_vertices);
    if (nv < 3) poly.fail(ErrorCode::invalid, "a floor polygon needs at least 3 vertices");
    for (std::size_t k = 0; k < nv; ++k) {
      const Vec3 v = poly.at(k).xyz();
      room.polygon.emplace_back(v.x(), v.z());
    }
    scene.rooms.push_back(std::move(room));
  }
  scene.reindex();

  ProcthorImportStats local;
  Importer imp{opts, db, scene, local};
  const JsonField objects = top["objects"];
  const std::size_t n = objects.array_size(lim.max_objects);
  for (std::size_t i = 0; i < n; ++i) imp.add(objects.at(i), {}, 0);

  if (auto meta = top.find("metadata"); meta && meta->is_object()) {
    if (auto agent = meta->find("agent")) {
      RobotPose pose;
      pose.position = unity_to_library((*agent)["position"].xyz()).head<2>();
      if (auto r = agent->find("rotation")) pose.yaw = unity_yaw_to_library((*r)["y"].number());
      scene.robot = pose;
    }
  }
  scene.reindex();
  validate(scene, file);
  if (stats) *stats = local;
  return scene;
}

}  // namespace csg::io
