#include "csg/io/ithor.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <unordered_map>

#include "csg/error.hpp"
#include "csg/support.hpp"

namespace csg::io {

double unity_yaw_to_library(double theta_deg) {
  double y = std::remainder((90.0 - theta_deg) * std::numbers::pi / 180.0, 2.0 * std::numbers::pi);
  if (y <= -std::numbers::pi) y += 2.0 * std::numbers::pi;
  return y;
}

std::optional<int> ithor_floorplan(std::string_view id, bool derived) {
  constexpr std::string_view kPrefix = "FloorPlan";
  if (!id.starts_with(kPrefix)) return std::nullopt;
  id.remove_prefix(kPrefix.size());
  int n = 0;
  const auto [p, ec] = std::from_chars(id.data(), id.data() + id.size(), n);
  if (ec != std::errc{} || p == id.data() || *id.data() == '+' || *id.data() == '-') return std::nullopt;
  const bool whole = p == id.data() + id.size();
  if (!whole && (!derived || (*p != '_' && *p != '/' && *p != '-'))) return std::nullopt;
  const int type = n / 100, k = n % 100;
  if (type == 1 || type > 4 || k < 1 || k > 30) return std::nullopt;
  return n;
}

std::string ithor_room_type(int n) {
  if (n >= 1 && n <= 30) return "kitchen";
  if (n >= 201 && n <= 230) return "living_room";
  if (n >= 301 && n <= 330) return "bedroom";
  if (n >= 401 && n <= 430) return "bathroom";
  return {};
}

std::string ithor_room_type(std::string_view scene_id) {
  const auto n = ithor_floorplan(scene_id);
  return n ? ithor_room_type(*n) : std::string();
}

const char* to_string(IthorSplit s) noexcept {
  switch (s) {
    case IthorSplit::train: return "train";
    case IthorSplit::val: return "val";
    case IthorSplit::test: return "test";
  }
  return "?";
}

std::optional<IthorSplit> ithor_split(std::string_view scene_id) {
  const auto n = ithor_floorplan(scene_id);
  if (!n) return std::nullopt;
  const int k = *n % 100;
  if (k <= 20) return IthorSplit::train;
  if (k <= 25) return IthorSplit::val;
  return IthorSplit::test;
}

IthorRoomRange IthorRoomRange::parse(const std::string& s, const char* option) {
  IthorRoomRange r;
  if (s == "all") {
    r.all = true;
    return r;
  }
  int a = 0, b = 0;
  char dash = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &a, &dash, &b, &extra) != 3 || dash != '-' || a < 1 || b > 99 || a > b)
    throw Error(
        ErrorCode::usage, "", option, "expected FIRST-LAST with 1 <= FIRST <= LAST <= 99, or 'all'; got '" + s + "'");
  r.first = a;
  r.last = b;
  return r;
}

bool IthorRoomRange::keeps(std::string_view scene_id) const {
  const auto n = ithor_floorplan(scene_id, /*derived=*/false);
  if (all || !n) return true;
  const int k = *n % 100;
  return k >= first && k <= last;
}

bool is_structural_type(std::string_view t) { return t == "Floor" || t == "Wall" || t == "Ceiling"; }

const char* to_string(UnknownAssets u) noexcept {
  switch (u) {
    case UnknownAssets::keep: return "import";
    case UnknownAssets::skip: return "skip";
    case UnknownAssets::error: return "error";
  }
  return "import";
}

bool parse_unknown_assets(std::string_view s, UnknownAssets& out) noexcept {
  for (UnknownAssets u : {UnknownAssets::keep, UnknownAssets::skip, UnknownAssets::error})
    if (s == to_string(u)) {
      out = u;
      return true;
    }
  return false;
}

std::string thor_scene_id_from_path(const std::string& path) {
  std::string s = path;
  if (const auto slash = s.find_last_of('/'); slash != std::string::npos) s = s.substr(slash + 1);
  for (std::string_view suffix : {".gz", ".json", "_physics"})
    if (s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0)
      s.resize(s.size() - suffix.size());
  return s;
}

namespace {

struct Parsed {
  Object obj;
  std::string path;                  // "[3]", "objects[3]" or "[\"Apple|...\"]"
  std::vector<std::string> parents;  // parentReceptacles as written
  bool structural = false;
};

Parsed parse_object(const JsonField& f) {
  if (!f.is_object()) f.expected("an object (one AI2-THOR object's metadata)");
  Parsed p;
  p.path = f.path();
  Object& o = p.obj;
  const JsonField id = f["objectId"];
  o.id = id.string();
  if (o.id.empty()) id.fail(ErrorCode::invalid, "objectId is empty");
  const JsonField type = f["objectType"];
  o.category = type.string();
  if (o.category.empty()) type.fail(ErrorCode::invalid, "objectType is empty");
  p.structural = is_structural_type(o.category);
  if (auto n = f.find("name")) o.name = n->string();
  if (auto a = f.find("assetId")) o.asset = a->string();
  o.position = unity_to_library(f["position"].xyz());
  if (auto r = f.find("rotation")) o.yaw = unity_yaw_to_library((*r)["y"].number());
  const JsonField bb = f["axisAlignedBoundingBox"];
  o.box.center = unity_to_library(bb["center"].xyz());
  const JsonField size = bb["size"];
  o.box.size = unity_to_library(size.xyz());
  if ((o.box.size.array() < 0).any()) size.fail(ErrorCode::invalid, "box size must be >= 0");
  o.role = f["pickupable"].boolean() ? Role::movable : Role::stationary;
  if (auto v = f.find("openable")) o.openable = v->boolean();
  if (auto v = f.find("isOpen")) o.is_open = v->boolean();
  if (auto pr = f.find("parentReceptacles")) {
    const std::size_t n = pr->array_size(1000);
    for (std::size_t k = 0; k < n; ++k) p.parents.push_back(pr->at(k).string());
  }
  return p;
}

Polygon footprint_rectangle(const Box& b) {
  const Vec3 lo = b.min(), hi = b.max();
  return {Vec2(lo.x(), lo.y()), Vec2(hi.x(), lo.y()), Vec2(hi.x(), hi.y()), Vec2(lo.x(), hi.y())};
}

}  // namespace

Scene import_ithor(const std::string& path, const ThorImportOptions& opts) {
  return import_ithor_json(read_json_file(path, opts.limits), path, opts);
}

Scene import_ithor_json(const json& root, const std::string& file, const ThorImportOptions& opts) {
  const Limits& lim = opts.limits;
  std::vector<Parsed> all;
  const JsonField top(root, file, "", &lim);
  auto parse_list = [&](const JsonField& list) {
    const std::size_t n = list.array_size(lim.max_objects);
    all.reserve(n);
    for (std::size_t i = 0; i < n; ++i) all.push_back(parse_object(list.at(i)));
  };
  if (root.is_array()) {
    parse_list(top);
  } else if (root.is_object() && root.contains("objects") && root["objects"].is_array()) {
    parse_list(top["objects"]);
  } else if (root.is_object()) {
    if (root.size() > lim.max_objects)
      top.fail(ErrorCode::limit, "dict of " + std::to_string(root.size()) + " objects exceeds the limit of " +
                                     std::to_string(lim.max_objects));
    all.reserve(root.size());
    for (auto it = root.begin(); it != root.end(); ++it) {
      const JsonField f(it.value(), file, "[\"" + it.key() + "\"]", &lim);
      Parsed p = parse_object(f);
      if (p.obj.id != it.key())
        f["objectId"].fail(ErrorCode::invalid, "objectId '" + p.obj.id + "' differs from its key '" + it.key() + "'");
      all.push_back(std::move(p));
    }
  } else {
    top.expected("a list of AI2-THOR objects or a dict keyed by objectId");
  }

  std::unordered_map<std::string, std::size_t> by_id;
  by_id.reserve(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    const auto [it, fresh] = by_id.emplace(all[i].obj.id, i);
    if (!fresh)
      throw Error(ErrorCode::invalid, file, all[i].path + ".objectId",
          "duplicate objectId '" + all[i].obj.id + "' (first at " + all[it->second].path + ")");
  }

  // Primary parent: the rule documented in ithor.hpp.
  std::vector<Box> boxes;
  std::vector<Relation> fits;
  std::vector<std::size_t> cand;
  for (std::size_t i = 0; i < all.size(); ++i) {
    Parsed& p = all[i];
    boxes.clear();
    fits.clear();
    cand.clear();
    for (std::size_t k = 0; k < p.parents.size(); ++k) {
      const auto it = by_id.find(p.parents[k]);
      if (it == by_id.end())
        throw Error(ErrorCode::invalid, file, p.path + ".parentReceptacles[" + std::to_string(k) + "]",
            "parent '" + p.parents[k] + "' is not an object of this file");
      const std::size_t j = it->second;
      if (j == i || all[j].structural) continue;
      // Something one can pick up cannot hold up furniture (FloorPlan8 lists a mug as a cabinet's parent).
      if (p.obj.role == Role::stationary && all[j].obj.role == Role::movable) continue;
      const Box& pb = all[j].obj.box;
      const Relation fit = box_relation(p.obj.box, pb);
      // A receptacle reaching above the object's centre without containing it is beside it, not under it.
      if (fit == Relation::on && pb.max().z() > p.obj.box.center.z()) continue;
      boxes.push_back(pb);
      fits.push_back(fit);
      cand.push_back(j);
    }
    const SupportChoice c = choose_support(p.obj.box, boxes, fits);
    if (c.index >= 0) {
      p.obj.parent = all[cand[static_cast<std::size_t>(c.index)]].obj.id;
      p.obj.relation = c.relation;
    }
  }

  // A cycle needs two objects each holding the other up; the geometric filter removes those in the
  // real data (FloorPlan9, 17, 18 list some), so one that remains is reported, not broken arbitrarily.
  {
    std::vector<int> state(all.size(), 0);  // 0 unseen, 1 on the current walk, 2 done
    for (std::size_t s = 0; s < all.size(); ++s) {
      std::vector<std::size_t> walk;
      std::size_t cur = s;
      while (state[cur] == 0) {
        state[cur] = 1;
        walk.push_back(cur);
        if (all[cur].obj.parent.empty()) break;
        const std::size_t nxt = by_id.at(all[cur].obj.parent);
        if (state[nxt] == 1)
          throw Error(ErrorCode::invalid, file, all[cur].path + ".parentReceptacles",
              "parent cycle through '" + all[cur].obj.id + "' and '" + all[nxt].obj.id +
                  "': each would hold the other up");
        cur = nxt;
      }
      for (std::size_t k : walk) state[k] = 2;
    }
  }

  Scene scene;
  scene.id = opts.scene_id.empty() ? thor_scene_id_from_path(file) : opts.scene_id;
  scene.source = "ithor";
  Room room;
  room.id = "room";
  room.type =
      opts.room_type.empty() ? ithor_room_type(std::string_view(scene.id)) : canonical_room_type(opts.room_type);
  if (room.type.empty()) room.type = "unknown";
  std::optional<Box> floor, everything;
  for (const Parsed& p : all) {
    everything = everything ? Box::merge(*everything, p.obj.box) : p.obj.box;
    if (p.obj.category == "Floor") floor = floor ? Box::merge(*floor, p.obj.box) : p.obj.box;
  }
  if (floor)
    room.polygon = footprint_rectangle(*floor);
  else if (everything)
    room.polygon = footprint_rectangle(*everything);
  scene.rooms.push_back(std::move(room));

  scene.objects.reserve(all.size());
  for (Parsed& p : all) {
    if (p.structural && !opts.keep_structural) continue;
    p.obj.room = "room";
    scene.objects.push_back(std::move(p.obj));
  }
  scene.reindex();
  validate(scene, file);
  return scene;
}

}  // namespace csg::io
