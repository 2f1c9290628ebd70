#include "csg/io/housekeep.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "csg/words.hpp"

namespace csg::io {

std::optional<double> habitat_agent_yaw(double qx, double qy, double qz, double qw) {
  const double n2 = qx * qx + qy * qy + qz * qz + qw * qw;
  if (!(n2 > 1e-12) || !std::isfinite(n2)) return std::nullopt;
  // v' = q v q* for v = (0, 0, -1), the agent's forward axis, with q normalised: the third
  // column of the rotation matrix, negated.
  const double s = 2.0 / n2;
  const double fx = -(s * (qx * qz + qw * qy));
  const double fz = -(1.0 - s * (qx * qx + qy * qy));
  // Library floor plane: (x, y) = (x_h, -z_h).
  const double lx = fx, ly = -fz;
  if (std::hypot(lx, ly) < 1e-9) return std::nullopt;
  double yaw = std::atan2(ly, lx);
  if (yaw <= -std::numbers::pi) yaw += 2.0 * std::numbers::pi;
  return yaw;
}

std::string housekeep_room_type(std::string_view room_id) {
  std::string_view t = room_id;
  const std::size_t u = t.rfind('_');
  if (u != std::string_view::npos && u + 1 < t.size() &&
      std::all_of(t.begin() + static_cast<std::ptrdiff_t>(u) + 1, t.end(), [](char c) { return c >= '0' && c <= '9'; }))
    t = t.substr(0, u);
  return canonical_room_type(t);
}

bool housekeep_closed_storage(std::string_view category) {
  static const std::set<std::string, std::less<>> kClosed = {"fridge", "refrigerator", "freezer", "dishwasher",
      "washer", "dryer", "oven", "microwave", "chest", "wardrobe", "drawer"};
  const std::string words = words_of(category);
  if (kClosed.count(words)) return true;
  // "bottom cabinet", "top cabinet", "bottom cabinet no top", "cabinet"
  std::size_t pos = 0;
  while ((pos = words.find("cabinet", pos)) != std::string::npos) {
    const bool starts = pos == 0 || words[pos - 1] == ' ';
    const std::size_t end = pos + 7;
    const bool ends = end == words.size() || words[end] == ' ' || (words[end] == 's' && end + 1 == words.size());
    if (starts && ends) return true;
    pos = end;
  }
  return false;
}

std::string housekeep_house_name(std::string_view path) {
  std::string name = std::filesystem::path(std::string(path)).filename().string();
  for (const char* ext : {".gz", ".json", ".glb"})
    if (name.size() > std::char_traits<char>::length(ext) && name.ends_with(ext))
      name.resize(name.size() - std::char_traits<char>::length(ext));
  for (const char* split : {"train_", "val_", "test_"})
    if (name.size() > std::char_traits<char>::length(split) && name.starts_with(split)) {
      name.erase(0, std::char_traits<char>::length(split));
      break;
    }
  if (name.size() > 4 && name.ends_with("_int")) name.resize(name.size() - 4);
  return name;
}

bool is_housekeep_document(const json& doc) noexcept {
  if (!doc.is_object()) return false;
  const auto eps = doc.find("episodes");
  if (eps == doc.end() || !eps->is_array() || eps->empty()) return false;
  const json& first = eps->front();
  return first.is_object() && first.contains("recs_keys");
}

namespace {

/// A list of strings, each non-empty.
std::vector<std::string> strings(const JsonField& f, const Limits& lim) {
  const std::size_t n = f.array_size(lim.max_objects);
  std::vector<std::string> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const JsonField e = f.at(i);
    out.push_back(e.string());
    if (out.back().empty()) e.fail(ErrorCode::invalid, "is empty");
  }
  return out;
}

/// `f` must have `n` entries, like `other_field` (which has `n` of `what`).
void same_length(const JsonField& f, std::size_t n, const char* other_field, const char* what, const Limits& lim) {
  const std::size_t m = f.array_size(lim.max_objects);
  if (m != n)
    f.fail(ErrorCode::invalid,
        "has " + std::to_string(m) + " entries; " + other_field + " has " + std::to_string(n) + " " + what);
}

/// A receptacles × objects 0/1 matrix, by columns: the rows of the 1s of each object.
std::vector<std::vector<std::size_t>> matrix_columns(
    const JsonField& m, std::size_t rows, std::size_t cols, const Limits& lim) {
  const std::size_t nr = m.array_size(lim.max_objects);
  if (nr != rows)
    m.fail(ErrorCode::invalid, "has " + std::to_string(nr) + " rows; recs_keys has " + std::to_string(rows) +
                                   " receptacles (the matrix is receptacles x objects)");
  std::vector<std::vector<std::size_t>> out(cols);
  for (std::size_t i = 0; i < rows; ++i) {
    const JsonField row = m.at(i);
    const std::size_t nc = row.array_size(lim.max_objects);
    if (nc != cols)
      row.fail(ErrorCode::invalid, "has " + std::to_string(nc) + " entries; objs_keys has " + std::to_string(cols) +
                                       " objects (the matrix is receptacles x objects)");
    for (std::size_t j = 0; j < cols; ++j) {
      const JsonField e = row.at(j);
      const double v = e.number();
      if (v == 1.0) {
        out[j].push_back(i);
      } else if (v != 0.0) {
        e.fail(ErrorCode::invalid, "expected 0 or 1, got " + e.raw().dump());
      }
    }
  }
  return out;
}

/// An episode id as text: an integer or a non-empty string.
std::string episode_id(const JsonField& f) {
  if (f.raw().is_string()) {
    std::string s = f.string();
    if (s.empty()) f.fail(ErrorCode::invalid, "episode id is empty");
    return s;
  }
  return std::to_string(f.integer());
}

}  // namespace

Scene import_housekeep_episode(
    const json& episode, const std::string& file, std::size_t index, const std::string& house, const Limits& lim) {
  const JsonField e(episode, file, "episodes[" + std::to_string(index) + "]", &lim);
  if (!e.is_object()) e.expected("an object (one Housekeep episode)");
  Scene s;
  s.source = "housekeep";
  std::string h = house;
  if (h.empty()) {
    if (auto sid = e.find("scene_id")) h = housekeep_house_name(sid->string());
    if (h.empty()) h = housekeep_house_name(file);
  }
  s.id = h + "/ep" + episode_id(e["episode_id"]);

  // Receptacles.
  const JsonField rkeys = e["recs_keys"];
  const std::vector<std::string> keys = strings(rkeys, lim);
  const std::size_t nr = keys.size();
  const JsonField rcats = e["recs_cats"];
  same_length(rcats, nr, "recs_keys", "receptacles", lim);
  const std::vector<std::string> rec_cats = strings(rcats, lim);
  const JsonField rpos = e["recs_pos"];
  same_length(rpos, nr, "recs_keys", "receptacles", lim);
  const JsonField packers = e["recs_packers"];
  if (!packers.is_object()) packers.expected("an object (receptacle key -> footprint)");

  const JsonField okeys_f = e["objs_keys"];
  const std::vector<std::string> okeys = strings(okeys_f, lim);
  const std::size_t no = okeys.size();
  if (nr + no > lim.max_objects)
    e.fail(ErrorCode::limit, std::to_string(nr + no) + " receptacles and objects exceed the limit of " +
                                 std::to_string(lim.max_objects) + " objects");
  const JsonField ocats = e["objs_cats"];
  same_length(ocats, no, "objs_keys", "objects", lim);
  const std::vector<std::string> obj_cats = strings(ocats, lim);
  const JsonField opos = e["objs_pos"];
  same_length(opos, no, "objs_keys", "objects", lim);

  std::unordered_set<std::string> ids;
  std::map<std::string, std::array<double, 4>> extents;  // room id -> x0, x1, y0, y1 of its footprints
  s.objects.reserve(nr + no);
  for (std::size_t i = 0; i < nr; ++i) {
    const std::string& key = keys[i];
    const JsonField kf = rkeys.at(i);
    const std::size_t dash = key.find('-');
    if (dash == std::string::npos || dash == 0 || dash + 1 == key.size())
      kf.fail(ErrorCode::invalid, "receptacle key '" + key + "' is not ROOM-NAME (e.g. bathroom_0-bathtub_46_0.urdf)");
    Object o;
    o.id = key.ends_with(".urdf") && key.size() > 5 ? key.substr(0, key.size() - 5) : key;
    if (!ids.insert(o.id).second) kf.fail(ErrorCode::invalid, "duplicate receptacle '" + o.id + "'");
    o.category = rec_cats[i];
    o.role = Role::stationary;
    const Vec3 ph = rpos.at(i).vec3();
    o.position = habitat_to_library(ph);
    const JsonField pk = packers[key];
    const Vec2 bl = pk["bottom_left"].vec2();
    const JsonField size_f = pk["size"];
    const Vec2 sz = size_f.vec2();
    if ((sz.array() < 0).any()) size_f.fail(ErrorCode::invalid, "footprint sizes must be >= 0");
    // Habitat (x, z) footprint [bl.x, bl.x + w] x [bl.z, bl.z + d] -> library y = -z.
    const double x0 = bl.x(), x1 = bl.x() + sz.x(), y0 = -(bl.y() + sz.y()), y1 = -bl.y();
    const double yc = ph.y();
    double z0 = 0.0, z1 = std::max(2.0 * yc, kHousekeepMinItemHeight);
    if (2.0 * yc > kHousekeepMaxStandingTop) {  // wall-mounted
      z0 = yc - 0.5 * kHousekeepWallItemHeight;
      z1 = yc + 0.5 * kHousekeepWallItemHeight;
    }
    o.box.center = Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1));
    o.box.size = Vec3(x1 - x0, y1 - y0, z1 - z0);
    o.openable = housekeep_closed_storage(o.category);
    const std::string room = key.substr(0, dash);
    if (room != "None") {
      o.room = room;
      auto [it, fresh] = extents.try_emplace(room, std::array<double, 4>{x0, x1, y0, y1});
      if (!fresh) {
        auto& r = it->second;
        r = {std::min(r[0], x0), std::max(r[1], x1), std::min(r[2], y0), std::max(r[3], y1)};
      }
    }
    s.objects.push_back(std::move(o));
  }
  for (const auto& [id, r] : extents) {
    Room room;
    room.id = id;
    room.type = housekeep_room_type(id);
    if (room.type.empty()) room.type = "unknown";
    const double m = kHousekeepRoomMargin;
    room.polygon = {{r[0] - m, r[2] - m}, {r[1] + m, r[2] - m}, {r[1] + m, r[3] + m}, {r[0] - m, r[3] + m}};
    s.rooms.push_back(std::move(room));
  }

  // Objects on their start receptacle, with the receptacles where they belong.
  const std::vector<std::vector<std::size_t>> start = matrix_columns(e["start_matrix"], nr, no, lim);
  const std::vector<std::vector<std::size_t>> end = matrix_columns(e["end_matrix"], nr, no, lim);
  for (std::size_t j = 0; j < no; ++j) {
    const JsonField kf = okeys_f.at(j);
    Object o;
    o.id = okeys[j];
    if (!ids.insert(o.id).second)
      kf.fail(ErrorCode::invalid, "duplicate object '" + o.id + "' (another object or a receptacle has this id)");
    o.category = obj_cats[j];
    o.role = Role::movable;
    o.position = habitat_to_library(opos.at(j).vec3());
    o.box.center = o.position;
    o.box.size = Vec3::Constant(kHousekeepObjectSize);
    if (start[j].size() != 1)
      e["start_matrix"].fail(ErrorCode::invalid, "object '" + o.id + "' (column " + std::to_string(j) + ") has " +
                                                     std::to_string(start[j].size()) +
                                                     " start receptacles; exactly one entry of its column must be 1");
    const Object& parent = s.objects[start[j].front()];
    o.parent = parent.id;
    o.relation = housekeep_closed_storage(parent.category) ? Relation::in : Relation::on;
    o.room = parent.room;
    for (const std::size_t i : end[j]) o.acceptable.push_back(s.objects[i].id);
    s.objects.push_back(std::move(o));
  }

  if (auto sp = e.find("start_position")) {
    RobotPose pose;
    pose.position = habitat_to_library(sp->vec3()).head<2>();
    if (auto sr = e.find("start_rotation")) {
      if (sr->array_size(16) != 4) sr->fail(ErrorCode::invalid, "expected a quaternion [x, y, z, w]");
      const auto yaw =
          habitat_agent_yaw(sr->at(0).number(), sr->at(1).number(), sr->at(2).number(), sr->at(3).number());
      if (!yaw) sr->fail(ErrorCode::invalid, "the rotation gives no heading on the floor (zero or vertical)");
      pose.yaw = *yaw;
    }
    s.robot = pose;
  }
  try {
    s.reindex();
  } catch (const Error& err) {
    throw err.with_file(file);
  }
  validate(s, file);
  return s;
}

std::vector<Scene> import_housekeep_json(const json& doc, const std::string& file, const HousekeepOptions& opts) {
  const JsonField top(doc, file, "", &opts.limits);
  if (!top.is_object()) top.expected("an object {\"episodes\": [...]} (a Housekeep episode file)");
  const JsonField eps = top["episodes"];
  const std::size_t n = eps.array_size(opts.limits.max_objects);
  std::vector<Scene> out;
  std::unordered_map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < n; ++i) {
    if (static_cast<long long>(i) < opts.episode_first) continue;
    if (opts.episode_last >= 0 && static_cast<long long>(i) > opts.episode_last) break;
    Scene s = import_housekeep_episode(eps.at(i).raw(), file, i, {}, opts.limits);
    if (const auto [it, fresh] = seen.emplace(s.id, i); !fresh)
      eps.at(i)["episode_id"].fail(
          ErrorCode::invalid, "scene '" + s.id + "' again (episode " + std::to_string(it->second) + " has this id)");
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Scene> import_housekeep(const std::string& path, const HousekeepOptions& opts) {
  return import_housekeep_json(read_json_file(path, opts.limits), path, opts);
}

}  // namespace csg::io
