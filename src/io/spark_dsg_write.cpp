// Writing a Scene as a Spark-DSG scene graph (JSON).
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

// ---- writing a graph ----------------------------------------------------------------------------

namespace {

ordered_json xyz(const Vec3& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

ordered_json identity_quaternion() { return {{"w", 1.0}, {"x", 0.0}, {"y", 0.0}, {"z", 0.0}}; }

ordered_json pairs(const std::vector<std::string>& names) {
  ordered_json out = ordered_json::array();
  for (std::size_t k = 0; k < names.size(); ++k) out.push_back(ordered_json::array({k, names[k]}));
  return out;
}

/// Node ids for `ids`: an id in symbol form ("O(12)") keeps that symbol when it is unused, the
/// others take the next free index of `prefix`.
std::vector<std::uint64_t> assign_symbols(
    const std::vector<std::string>& ids, char prefix, std::unordered_set<std::uint64_t>& used) {
  std::vector<std::uint64_t> out(ids.size(), 0);
  std::vector<bool> done(ids.size(), false);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    std::uint64_t s = 0;
    if (parse_symbol(ids[k], s) && used.insert(s).second) {
      out[k] = s;
      done[k] = true;
    }
  }
  std::uint64_t next = 0;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (done[k]) continue;
    std::uint64_t s = 0;
    do s = (std::uint64_t{static_cast<unsigned char>(prefix)} << 56) | next++;
    while (!used.insert(s).second);
    out[k] = s;
  }
  return out;
}

ordered_json node_json(std::uint64_t id, std::int64_t layer, ordered_json attributes) {
  return {{"id", id}, {"layer", layer}, {"partition", 0}, {"attributes", std::move(attributes)}};
}

ordered_json edge_json(std::uint64_t a, std::uint64_t b) {
  return {{"source", a}, {"target", b}, {"info", {{"type", "EdgeAttributes"}, {"weighted", false}, {"weight", 1.0}}}};
}

ordered_json semantic_attributes(
    const char* type, const std::string& name, const Vec3& position, const Box* box, std::size_t label) {
  ordered_json a;
  a["type"] = type;
  a["position"] = xyz(position);
  a["last_update_time_ns"] = 0;
  a["is_active"] = false;
  a["is_predicted"] = false;
  a["name"] = name;
  a["color"] = {{"r", 0}, {"g", 0}, {"b", 0}, {"a", 255}};
  if (box)
    a["bounding_box"] = {{"type", "AABB"}, {"dimensions", xyz(box->size)}, {"world_P_center", xyz(box->center)},
        {"world_R_center", identity_quaternion()}};
  else
    a["bounding_box"] = {{"type", "INVALID"}, {"dimensions", xyz(Vec3::Zero())}, {"world_P_center", xyz(Vec3::Zero())},
        {"world_R_center", identity_quaternion()}};
  a["semantic_label"] = label;
  a["semantic_feature"] = {{"rows", 0}, {"cols", 0}, {"data", ordered_json::array()}};
  return a;
}

}  // namespace

ordered_json spark_dsg_to_json(const Scene& scene) {
  std::vector<std::string> categories, room_types;
  std::unordered_map<std::string, std::size_t> category_label, room_label;
  for (const Object& o : scene.objects)
    if (category_label.emplace(o.category, categories.size()).second) categories.push_back(o.category);
  for (const Room& r : scene.rooms)
    if (room_label.emplace(r.type, room_types.size()).second) room_types.push_back(r.type);

  std::unordered_set<std::uint64_t> used;
  std::vector<std::string> object_ids, room_ids;
  for (const Object& o : scene.objects) object_ids.push_back(o.id);
  for (const Room& r : scene.rooms) room_ids.push_back(r.id);
  const std::vector<std::uint64_t> object_nodes = assign_symbols(object_ids, 'O', used);
  const std::vector<std::uint64_t> room_nodes = assign_symbols(room_ids, 'R', used);

  ordered_json nodes = ordered_json::array(), edges = ordered_json::array();
  // One place per polygon vertex, linked to its room and to its neighbours along the boundary:
  // the importer's hull of a room's places gives the polygon back.
  std::uint64_t next_place = 0;
  std::vector<std::vector<std::uint64_t>> room_places(scene.rooms.size());
  for (std::size_t k = 0; k < scene.rooms.size(); ++k) {
    for (const Vec2& v : scene.rooms[k].polygon) {
      std::uint64_t id = 0;
      do id = (std::uint64_t{'p'} << 56) | next_place++;
      while (!used.insert(id).second);
      ordered_json a;
      a["type"] = "PlaceNodeAttributes";
      a["position"] = xyz(Vec3(v.x(), v.y(), 0.0));
      a["last_update_time_ns"] = 0;
      a["is_active"] = false;
      a["is_predicted"] = false;
      a["name"] = "";
      a["semantic_label"] = 0;
      a["distance"] = 0.0;
      a["num_basis_points"] = 0;
      nodes.push_back(node_json(id, kPlacesLayer, std::move(a)));
      room_places[k].push_back(id);
    }
  }
  for (std::size_t k = 0; k < scene.rooms.size(); ++k) {
    const Room& r = scene.rooms[k];
    Vec3 centre = Vec3::Zero();
    for (const Vec2& v : r.polygon) centre.head<2>() += v;
    if (!r.polygon.empty()) centre /= static_cast<double>(r.polygon.size());
    nodes.push_back(node_json(room_nodes[k], kRoomsLayer,
        semantic_attributes("RoomNodeAttributes", r.id, centre, nullptr, room_label.at(r.type))));
    const auto& ps = room_places[k];
    for (std::size_t v = 0; v < ps.size(); ++v) {
      edges.push_back(edge_json(room_nodes[k], ps[v]));
      if (ps.size() > 1 && (v + 1 < ps.size() || ps.size() > 2))
        edges.push_back(edge_json(ps[v], ps[(v + 1) % ps.size()]));
    }
  }
  std::unordered_map<std::string, std::size_t> room_of;
  for (std::size_t k = 0; k < scene.rooms.size(); ++k) room_of.emplace(scene.rooms[k].id, k);
  // Names are what the importer reads ids from (when all are set and distinct; else the node
  // symbols). Ids that are all symbols come from a graph whose names did not qualify: its names
  // are written as they are ("" included), so that the importer falls back to the same symbols
  // again (writing an id for the one empty name changed 7 of 8 ids). Any other ids are written
  // as the names.
  std::vector<std::string> names;
  {
    std::uint64_t symbol = 0;
    bool symbols = !scene.objects.empty();
    for (const Object& o : scene.objects) symbols = symbols && parse_symbol(o.id, symbol);
    std::unordered_set<std::string> seen;
    bool names_qualify = true;
    for (const Object& o : scene.objects)
      names_qualify = names_qualify && !o.name.empty() && seen.insert(o.name).second;
    for (const Object& o : scene.objects) names.push_back(symbols && !names_qualify ? o.name : o.id);
  }
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    const std::string& name = names[i];
    ordered_json a =
        semantic_attributes("ObjectNodeAttributes", name, o.position, &o.box, category_label.at(o.category));
    a["registered"] = false;
    a["world_R_object"] = identity_quaternion();
    a["mesh_connections"] = ordered_json::array();
    nodes.push_back(node_json(object_nodes[i], kObjectsLayer, std::move(a)));
    if (const auto it = room_of.find(o.room); it != room_of.end() && !room_places[it->second].empty()) {
      const Polygon& poly = scene.rooms[it->second].polygon;
      std::size_t best = 0;
      for (std::size_t v = 1; v < poly.size(); ++v)
        if ((poly[v] - o.position.head<2>()).norm() < (poly[best] - o.position.head<2>()).norm()) best = v;
      edges.push_back(edge_json(object_nodes[i], room_places[it->second][best]));
    }
  }

  ordered_json doc;
  doc["SPARK_DSG_header"] = {{"project_name", "main"}, {"version", {{"major", 1}, {"minor", 1}, {"patch", 3}}}};
  doc["directed"] = false;
  doc["multigraph"] = false;
  doc["layer_keys"] = ordered_json::array({{{"layer", kObjectsLayer}, {"partition", 0}},
      {{"layer", kPlacesLayer}, {"partition", 0}}, {{"layer", kRoomsLayer}, {"partition", 0}}});
  doc["layer_names"] = {{"OBJECTS", {{"layer", kObjectsLayer}, {"partition", 0}}},
      {"PLACES", {{"layer", kPlacesLayer}, {"partition", 0}}}, {"ROOMS", {{"layer", kRoomsLayer}, {"partition", 0}}}};
  doc["metadata"] = {{"labelspaces", {{"_l2p0", pairs(categories)}, {"_l4p0", pairs(room_types)}}}};
  doc["nodes"] = std::move(nodes);
  doc["edges"] = std::move(edges);
  return doc;
}

void save_spark_dsg(const Scene& scene, const std::string& path) {
  write_file_atomic(path, spark_dsg_to_json(scene).dump(1) + "\n");
}

}  // namespace csg::io
