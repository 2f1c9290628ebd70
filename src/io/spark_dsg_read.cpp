// Reading a Spark-DSG scene graph (JSON) into a Scene.
#include "csg/io/spark_dsg.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "csg/io/atomic_file.hpp"
#include "csg/support.hpp"
#include "csg/words.hpp"

#include "spark_dsg_detail.hpp"

namespace csg::io {

using namespace spark_dsg_detail;

namespace {

std::uint64_t read_node_id(const JsonField& f) {
  const json& j = f.raw();
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer()) {
    const auto v = j.get<std::int64_t>();
    if (v < 0) f.fail(ErrorCode::invalid, "a node id must not be negative");
    return static_cast<std::uint64_t>(v);
  }
  f.expected("a node id (an unsigned integer)");
}

/// A label as Spark-DSG writes it: an integer; none when absent, null, or the uint32 maximum that
/// Spark-DSG stores for "no label".
std::optional<std::int64_t> read_label(const JsonField& a) {
  const auto l = a.find("semantic_label");
  if (!l) return std::nullopt;
  const json& j = l->raw();
  std::int64_t label = 0;
  if (j.is_number_unsigned()) {
    const auto u = j.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      l->fail(ErrorCode::invalid, "label too large");
    label = static_cast<std::int64_t>(u);
  } else {
    label = l->integer();
  }
  if (label == std::numeric_limits<std::uint32_t>::max()) return std::nullopt;
  return label;
}

/// Adds label -> name to a graph's label space; a label named twice differently is
/// Error(invalid), as in label files (the last name silently won).
void put_label(LabelNames& out, std::int64_t label, std::string name, const JsonField& at) {
  const auto [it, fresh] = out.emplace(label, name);
  if (!fresh && it->second != name)
    at.fail(ErrorCode::invalid, "label " + std::to_string(label) + " is named twice: '" + excerpt(it->second) +
                                    "' and '" + excerpt(name) + "'");
}

/// A label space: {"<label>": "name"} or Spark-DSG's own [[label, "name"], ...].
LabelNames read_labelspace(const JsonField& f) {
  LabelNames out;
  if (f.is_object()) {
    for (auto it = f.raw().begin(); it != f.raw().end(); ++it) {
      const JsonField name = f[it.key()];
      std::int64_t label = 0;
      const std::string& key = it.key();
      const auto [p, ec] = std::from_chars(key.data(), key.data() + key.size(), label);
      if (key.empty() || ec != std::errc() || p != key.data() + key.size())
        name.fail(ErrorCode::parse, "label space key '" + excerpt(key) + "' is not an integer label");
      put_label(out, label, name.string(), name);
    }
    return out;
  }
  const std::size_t n = f.array_size(1'000'000);
  for (std::size_t i = 0; i < n; ++i) {
    const JsonField e = f.at(i);
    if (!e.is_array() || e.raw().size() != 2) e.expected("a [label, name] pair");
    put_label(out, e.at(0).integer(), e.at(1).string(), e);
  }
  return out;
}

Vec3 read_quaternion_rotated_half_extents(const JsonField& q, const Vec3& half) {
  double w = q["w"].number(), x = q["x"].number(), y = q["y"].number(), z = q["z"].number();
  // Scaled by the largest component first: the squares of components of 1e200 overflow to
  // infinity, which left the box unrotated.
  const double m = std::max({std::abs(w), std::abs(x), std::abs(y), std::abs(z)});
  if (!(m > 0.0)) q.fail(ErrorCode::invalid, "the rotation quaternion is zero");
  w /= m, x /= m, y /= m, z /= m;
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  if (!(m * n > 1e-9)) q.fail(ErrorCode::invalid, "the rotation quaternion is zero");
  const double a = w / n, b = x / n, c = y / n, d = z / n;
  Eigen::Matrix3d r;
  r << 1 - 2 * (c * c + d * d), 2 * (b * c - a * d), 2 * (b * d + a * c),  //
      2 * (b * c + a * d), 1 - 2 * (b * b + d * d), 2 * (c * d - a * b),   //
      2 * (b * d - a * c), 2 * (c * d + a * b), 1 - 2 * (b * b + c * c);
  return r.cwiseAbs() * half;
}

/// A Spark-DSG bounding box as an axis-aligned Box; `position` is the node's position (the box
/// of an INVALID bounding box is empty there).
Box read_box(const JsonField& bb, const Vec3& position) {
  if (!bb.is_object()) bb.expected("an object {type, dimensions, world_P_center, world_R_center}");
  std::string type = "INVALID";
  if (auto t = bb.find("type")) {
    if (t->raw().is_number()) {
      static const char* kTypes[] = {"INVALID", "AABB", "OBB", "RAABB"};
      const long long k = t->integer();
      if (k < 0 || k > 3) t->fail(ErrorCode::invalid, "unknown bounding box type " + std::to_string(k));
      type = kTypes[k];
    } else {
      type = t->string();
    }
  }
  if (type == "INVALID") return Box{position, Vec3::Zero()};
  if (type != "AABB" && type != "OBB" && type != "RAABB")
    bb["type"].fail(ErrorCode::invalid, "unknown bounding box type '" + type + "' (INVALID, AABB, OBB or RAABB)");
  Vec3 dims = Vec3::Zero();
  std::optional<Vec3> lo, hi;
  if (bb.has("min") && bb.has("max")) {
    lo = bb["min"].vec3();
    hi = bb["max"].vec3();
  }
  if (bb.has("dimensions")) {
    dims = bb["dimensions"].vec3();
    if ((dims.array() < 0).any()) bb["dimensions"].fail(ErrorCode::invalid, "box dimensions must be >= 0");
  } else if (lo) {
    dims = *hi - *lo;
    if ((dims.array() < 0).any()) bb["max"].fail(ErrorCode::invalid, "box max is below its min");
  } else {
    (void)bb["dimensions"].vec3();  // throws: missing, or not 3 numbers (Spark-DSG writes null for NaN)
  }
  Vec3 center = position;
  if (bb.has("world_P_center"))
    center = bb["world_P_center"].vec3();
  else if (lo)
    center = 0.5 * (*lo + *hi);
  else
    (void)bb["world_P_center"].vec3();  // throws: missing or malformed
  Vec3 size = dims;
  if (type != "AABB") {
    if (auto q = bb.find("world_R_center")) size = 2.0 * read_quaternion_rotated_half_extents(*q, 0.5 * dims);
  }
  return Box{center, size};
}

struct Node {
  std::uint64_t id = 0;
  std::int64_t layer = 0, partition = 0;
  std::size_t index = 0;  // position in "nodes"
};

/// Ids for a set of nodes: their names when all are set and distinct, else their symbols.
std::vector<std::string> node_ids(const std::vector<std::pair<std::uint64_t, std::string>>& nodes) {
  std::unordered_set<std::string> seen;
  bool names_ok = true;
  for (const auto& [id, name] : nodes) names_ok = names_ok && !name.empty() && seen.insert(name).second;
  std::vector<std::string> out;
  out.reserve(nodes.size());
  for (const auto& [id, name] : nodes) out.push_back(names_ok ? name : symbol_label(id));
  return out;
}

std::string scene_id_from_path(const std::string& file) {
  std::string stem = std::filesystem::path(file).filename().string();
  for (const char* ext : {".gz", ".json"})
    if (stem.ends_with(ext)) stem.resize(stem.size() - std::char_traits<char>::length(ext));
  return stem;
}

std::string label_name(const LabelNames& names, std::optional<std::int64_t> label) {
  if (!label) return "unknown";
  const auto it = names.find(*label);
  return it != names.end() ? it->second : "label_" + std::to_string(*label);
}

}  // namespace

bool is_spark_dsg_document(const json& doc) noexcept {
  if (!doc.is_object()) return false;
  if (doc.contains("SPARK_DSG_header")) return true;
  const auto nodes = doc.find("nodes"), edges = doc.find("edges");
  return nodes != doc.end() && nodes->is_array() && edges != doc.end() && edges->is_array() &&
         (doc.contains("layer_ids") || doc.contains("layer_keys"));
}

Scene import_spark_dsg(const std::string& path, const SparkDsgOptions& opts) {
  return import_spark_dsg_json(read_json_file(path, opts.limits), path, opts);
}

Scene import_spark_dsg_json(const json& doc, const std::string& file, const SparkDsgOptions& opts) {
  const Limits& lim = opts.limits;
  const JsonField top(doc, file, "", &lim);
  if (!top.is_object()) top.expected("an object (a Spark-DSG scene graph)");

  if (auto h = top.find("SPARK_DSG_header")) {
    const JsonField v = (*h)["version"];
    const long long major = v["major"].integer(), minor = v["minor"].integer(), patch = v["patch"].integer();
    if (major > 1)
      v.fail(ErrorCode::version, "Spark-DSG format " + std::to_string(major) + "." + std::to_string(minor) + "." +
                                     std::to_string(patch) +
                                     " is newer than this importer reads (1.x); upgrade libcsg");
  }

  // The declared layers (partitions are not checked: agents and mesh places live in partitions
  // of declared layers).
  std::set<std::int64_t> layers;
  std::string layers_field;
  if (auto lk = top.find("layer_keys")) {
    layers_field = "layer_keys";
    const std::size_t n = lk->array_size(1000);
    for (std::size_t i = 0; i < n; ++i) {
      const JsonField k = lk->at(i);
      layers.insert(k.raw().is_number() ? k.integer() : k["layer"].integer());
    }
  } else if (auto li = top.find("layer_ids")) {
    layers_field = "layer_ids";
    const std::size_t n = li->array_size(1000);
    for (std::size_t i = 0; i < n; ++i) layers.insert(li->at(i).integer());
    if (auto mesh = top.find("mesh_layer_id")) layers.insert(mesh->integer());
  } else {
    throw Error(ErrorCode::parse, file, "layer_keys",
        "required field is missing (a Spark-DSG graph declares its layers in layer_keys, or layer_ids in legacy "
        "files)");
  }
  if (!layers.count(kObjectsLayer))
    throw Error(
        ErrorCode::invalid, file, layers_field, "the graph has no objects layer (2): there is nothing to import");

  const JsonField nodes = top["nodes"];
  const std::size_t nn = nodes.array_size(lim.max_edges);
  std::vector<Node> objects, places, rooms;
  std::unordered_map<std::uint64_t, std::size_t> by_id;  // node id -> index into "nodes"
  std::vector<Node> all(nn);
  for (std::size_t i = 0; i < nn; ++i) {
    const JsonField n = nodes.at(i);
    if (!n.is_object()) n.expected("an object {id, layer, attributes}");
    Node node;
    node.index = i;
    node.id = read_node_id(n["id"]);
    node.layer = n["layer"].integer();
    if (auto p = n.find("partition")) node.partition = p->integer();
    if (!layers.count(node.layer))
      n["layer"].fail(ErrorCode::invalid,
          "layer " + std::to_string(node.layer) + " is not one of the graph's layers (" + layers_field + ")");
    const JsonField attrs = n["attributes"];
    if (!attrs.is_object()) attrs.expected("an object");
    if (!by_id.emplace(node.id, i).second)
      n["id"].fail(
          ErrorCode::invalid, "duplicate node id " + std::to_string(node.id) + " (" + symbol_label(node.id) + ")");
    all[i] = node;
    std::string type;
    if (auto t = attrs.find("type")) type = t->string();
    if (node.layer == kObjectsLayer && node.partition == 0 && type != "AgentNodeAttributes")
      objects.push_back(node);
    else if (node.layer == kPlacesLayer)
      places.push_back(node);
    else if (node.layer == kRoomsLayer && node.partition == 0)
      rooms.push_back(node);
  }
  if (objects.size() > lim.max_objects)
    nodes.fail(ErrorCode::limit, "more than " + std::to_string(lim.max_objects) + " objects");
  if (rooms.size() > lim.max_rooms)
    nodes.fail(ErrorCode::limit, "more than " + std::to_string(lim.max_rooms) + " rooms");

  // Undirected adjacency between the nodes we read; an edge to a node the file does not have
  // (Hydra leaves some after pruning) links nothing and is dropped.
  std::unordered_map<std::uint64_t, std::vector<std::uint64_t>> adj;
  const JsonField edges = top["edges"];
  const std::size_t ne = edges.array_size(lim.max_edges);
  for (std::size_t i = 0; i < ne; ++i) {
    const JsonField e = edges.at(i);
    if (!e.is_object()) e.expected("an object {source, target, info}");
    const std::uint64_t s = read_node_id(e["source"]), t = read_node_id(e["target"]);
    if (!by_id.count(s) || !by_id.count(t) || s == t) continue;
    adj[s].push_back(t);
    adj[t].push_back(s);
  }

  LabelNames object_labels = opts.object_labels, room_labels;
  if (auto meta = top.find("metadata"); meta && meta->is_object()) {
    if (auto ls = meta->find("labelspaces"); ls && ls->is_object()) {
      if (object_labels.empty())
        if (auto l = ls->find("_l2p0")) object_labels = read_labelspace(*l);
      if (auto l = ls->find("_l4p0")) room_labels = read_labelspace(*l);
    }
  }

  Scene scene;
  scene.id = opts.scene_id.empty() ? scene_id_from_path(file) : opts.scene_id;
  scene.source = "spark-dsg";

  auto attrs_of = [&](const Node& n) { return nodes.at(n.index)["attributes"]; };
  auto name_of = [&](const Node& n) {
    const JsonField a = attrs_of(n);
    if (auto nm = a.find("name")) return nm->string();
    return std::string();
  };

  // Rooms.
  std::vector<std::pair<std::uint64_t, std::string>> room_names;
  for (const Node& r : rooms) room_names.emplace_back(r.id, name_of(r));
  const std::vector<std::string> room_ids = node_ids(room_names);
  std::unordered_map<std::uint64_t, std::size_t> room_index;
  for (std::size_t k = 0; k < rooms.size(); ++k) {
    const JsonField a = attrs_of(rooms[k]);
    Room room;
    room.id = room_ids[k];
    room.type = opts.room_type.empty() ? "unknown" : canonical_room_type(opts.room_type);
    if (opts.room_type.empty()) {
      if (const auto label = read_label(a); label && room_labels.count(*label)) {
        room.type = canonical_room_type(room_labels.at(*label));
        if (room.type.empty()) room.type = "unknown";
      }
    }
    room_index.emplace(rooms[k].id, k);
    scene.rooms.push_back(std::move(room));
  }

  // Places and their rooms.
  std::unordered_map<std::uint64_t, Vec3> place_pos;
  std::unordered_map<std::uint64_t, std::ptrdiff_t> place_room;
  std::vector<std::vector<Vec2>> hull_points(rooms.size());
  for (const Node& p : places) {
    const JsonField pf = attrs_of(p)["position"];
    const Vec3 pos = pf.vec3();
    // Places shape the room polygons: one at 1e300 emptied its room's hull, one at 1e7 m made a
    // floor no grid can hold. The same bound as for objects (core validate()).
    if ((pos.cwiseAbs().array() > kMaxCoordinate).any())
      pf.fail(ErrorCode::invalid, "coordinate beyond 1e5 m; Spark-DSG positions are in metres");
    place_pos.emplace(p.id, pos);
    std::ptrdiff_t room = -1;
    // A place has one parent room in Spark-DSG; should a file give several, the first edge wins.
    if (const auto it = adj.find(p.id); it != adj.end())
      for (std::uint64_t nb : it->second)
        if (const auto r = room_index.find(nb); r != room_index.end()) {
          room = static_cast<std::ptrdiff_t>(r->second);
          break;
        }
    place_room.emplace(p.id, room);
    if (room >= 0) hull_points[static_cast<std::size_t>(room)].emplace_back(pos.x(), pos.y());
  }

  // Objects.
  std::vector<std::pair<std::uint64_t, std::string>> object_names;
  for (const Node& o : objects) object_names.emplace_back(o.id, name_of(o));
  const std::vector<std::string> object_ids = node_ids(object_names);
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const JsonField a = attrs_of(objects[k]);
    Object o;
    o.id = object_ids[k];
    if (object_names[k].second != o.id) o.name = object_names[k].second;
    o.position = a["position"].vec3();
    o.box = read_box(a["bounding_box"], o.position);
    o.category = label_name(object_labels, read_label(a));
    o.role = category_role(opts.category_role, o.category).value_or(Role::stationary);

    // The room: breadth-first from the object's places to the nearest level holding places
    // with a room, then the place nearest the object decides.
    std::vector<std::uint64_t> frontier;
    std::unordered_set<std::uint64_t> seen;
    if (const auto it = adj.find(objects[k].id); it != adj.end())
      for (std::uint64_t nb : it->second)
        if (place_pos.count(nb) && seen.insert(nb).second) frontier.push_back(nb);
    std::ptrdiff_t room = -1;
    while (!frontier.empty() && room < 0) {
      double best = std::numeric_limits<double>::infinity();
      std::size_t best_index = std::numeric_limits<std::size_t>::max();
      for (std::uint64_t p : frontier) {
        const std::ptrdiff_t r = place_room.at(p);
        if (r < 0) continue;
        const double d = (place_pos.at(p) - o.position).norm();
        const std::size_t idx = by_id.at(p);
        if (d < best || (d == best && idx < best_index)) {
          best = d;
          best_index = idx;
          room = r;
        }
      }
      if (room >= 0) break;
      std::vector<std::uint64_t> next;
      for (std::uint64_t p : frontier)
        if (const auto it = adj.find(p); it != adj.end())
          for (std::uint64_t nb : it->second)
            if (place_pos.count(nb) && seen.insert(nb).second) next.push_back(nb);
      frontier = std::move(next);
    }
    if (room >= 0) {
      o.room = scene.rooms[static_cast<std::size_t>(room)].id;
      const Vec3 lo = o.box.min(), hi = o.box.max();
      auto& pts = hull_points[static_cast<std::size_t>(room)];
      pts.insert(pts.end(), {Vec2(lo.x(), lo.y()), Vec2(hi.x(), lo.y()), Vec2(hi.x(), hi.y()), Vec2(lo.x(), hi.y())});
    }
    scene.objects.push_back(std::move(o));
  }
  for (std::size_t k = 0; k < scene.rooms.size(); ++k) {
    scene.rooms[k].polygon = convex_hull(std::move(hull_points[k]));
    if (scene.rooms[k].polygon.size() > lim.max_polygon_vertices)
      throw Error(ErrorCode::limit, file, "nodes",
          "room " + scene.rooms[k].id + " has more than " + std::to_string(lim.max_polygon_vertices) +
              " polygon vertices");
  }

  try {
    scene.reindex();
  } catch (const Error& e) {
    throw e.with_file(file);
  }
  // Perception boxes are noisy like scans: a book's box may reach into the shelf it stands on.
  SupportOptions support;
  support.scan_noise = true;
  infer_support(scene, support);
  validate(scene, file);
  return scene;
}

}  // namespace csg::io
