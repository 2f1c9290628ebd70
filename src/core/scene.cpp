#include "csg/scene.hpp"

#include <cctype>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "csg/error.hpp"

namespace csg {

const char* to_string(Role r) noexcept { return r == Role::movable ? "movable" : "stationary"; }

const char* to_string(Relation r) noexcept {
  switch (r) {
    case Relation::on: return "on";
    case Relation::in: return "in";
    case Relation::none: break;
  }
  return "none";
}

bool parse_role(std::string_view s, Role& out) noexcept {
  if (s == "stationary") {
    out = Role::stationary;
    return true;
  }
  if (s == "movable") {
    out = Role::movable;
    return true;
  }
  return false;
}

bool parse_relation(std::string_view s, Relation& out) noexcept {
  if (s == "none") {
    out = Relation::none;
    return true;
  }
  if (s == "on") {
    out = Relation::on;
    return true;
  }
  if (s == "in") {
    out = Relation::in;
    return true;
  }
  return false;
}

void Scene::reindex() {
  object_index_.clear();
  room_index_.clear();
  object_index_.reserve(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (!object_index_.emplace(objects[i].id, i).second)
      throw Error(ErrorCode::invalid, "", "objects[" + std::to_string(i) + "].id",
          "duplicate object id '" + objects[i].id + "'; ids must be unique within a scene");
  }
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    if (!room_index_.emplace(rooms[i].id, i).second)
      throw Error(ErrorCode::invalid, "", "rooms[" + std::to_string(i) + "].id",
          "duplicate room id '" + rooms[i].id + "'; ids must be unique within a scene");
  }
}

std::ptrdiff_t Scene::object_index(std::string_view key) const {
  const auto it = object_index_.find(std::string(key));
  return it == object_index_.end() ? -1 : static_cast<std::ptrdiff_t>(it->second);
}

bool Scene::has_object(std::string_view key) const { return object_index(key) >= 0; }

const Object* Scene::find_object(std::string_view key) const {
  const auto i = object_index(key);
  return i < 0 ? nullptr : &objects[static_cast<std::size_t>(i)];
}

Object* Scene::find_object(std::string_view key) {
  const auto i = object_index(key);
  return i < 0 ? nullptr : &objects[static_cast<std::size_t>(i)];
}

const Object& Scene::get_object(std::string_view key) const {
  if (const Object* o = find_object(key)) return *o;
  throw Error(ErrorCode::invalid, id, "objects", "no object with id '" + std::string(key) + "'");
}

const Room* Scene::find_room(std::string_view key) const {
  const auto it = room_index_.find(std::string(key));
  return it == room_index_.end() ? nullptr : &rooms[it->second];
}

const Room& Scene::get_room(std::string_view key) const {
  if (const Room* r = find_room(key)) return *r;
  throw Error(ErrorCode::invalid, id, "rooms", "no room with id '" + std::string(key) + "'");
}

const Room* Scene::room_at(const Vec2& p) const {
  const Room* best = nullptr;
  double best_area = std::numeric_limits<double>::infinity();
  for (const Room& r : rooms) {
    if (!polygon_contains(r.polygon, p, 1e-6)) continue;
    const double a = std::abs(polygon_area(r.polygon));
    if (a < best_area) {
      best = &r;
      best_area = a;
    }
  }
  return best;
}

std::size_t Scene::count(Role r) const {
  std::size_t n = 0;
  for (const Object& o : objects) n += (o.role == r);
  return n;
}

namespace {
bool finite(const Vec3& v) { return v.allFinite(); }
std::string at(std::size_t i) { return "objects[" + std::to_string(i) + "]"; }
}  // namespace

void validate(const Scene& s, const std::string& file) {
  std::unordered_set<std::string> room_ids;
  for (std::size_t i = 0; i < s.rooms.size(); ++i) {
    const Room& r = s.rooms[i];
    const std::string f = "rooms[" + std::to_string(i) + "]";
    if (r.id.empty()) throw Error(ErrorCode::invalid, file, f + ".id", "room id is empty");
    if (!room_ids.insert(r.id).second)
      throw Error(ErrorCode::invalid, file, f + ".id", "duplicate room id '" + r.id + "'");
    if (!r.polygon.empty() && r.polygon.size() < 3)
      throw Error(ErrorCode::invalid, file, f + ".polygon", "a floor polygon needs at least 3 vertices");
    for (std::size_t k = 0; k < r.polygon.size(); ++k) {
      if (!r.polygon[k].allFinite())
        throw Error(ErrorCode::invalid, file, f + ".polygon[" + std::to_string(k) + "]", "coordinate is not finite");
      // As for objects below: 100 km is a unit or parsing error (a floor no grid could hold).
      if ((r.polygon[k].cwiseAbs().array() > 1e5).any())
        throw Error(ErrorCode::invalid, file, f + ".polygon[" + std::to_string(k) + "]",
            "coordinate beyond 1e5 m; the format is in metres");
    }
    // A room of no area contains no point: nothing could be placed in it or searched there.
    if (r.polygon.size() >= 3 && !(std::abs(polygon_area(r.polygon)) > 1e-9))
      throw Error(ErrorCode::invalid, file, f + ".polygon",
          "encloses no area (its vertices are collinear or repeated); room '" + r.id + "'");
  }
  std::unordered_map<std::string, std::size_t> ids;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const Object& o = s.objects[i];
    if (o.id.empty()) throw Error(ErrorCode::invalid, file, at(i) + ".id", "object id is empty");
    if (!ids.emplace(o.id, i).second)
      throw Error(ErrorCode::invalid, file, at(i) + ".id", "duplicate object id '" + o.id + "'");
    if (o.category.empty()) throw Error(ErrorCode::invalid, file, at(i) + ".category", "category is empty");
    if (!finite(o.position))
      throw Error(ErrorCode::invalid, file, at(i) + ".position", "coordinate is NaN or infinite");
    if (!finite(o.box.center))
      throw Error(ErrorCode::invalid, file, at(i) + ".box.center", "coordinate is NaN or infinite");
    if (!finite(o.box.size) || (o.box.size.array() < 0).any())
      throw Error(ErrorCode::invalid, file, at(i) + ".box.size", "sizes must be finite and >= 0");
    constexpr double kMaxCoord = 1e5;  // 100 km: anything beyond is a unit or parsing error
    // The box first: a scene file's position defaults to the box centre, so naming position would
    // point the user at a field they never wrote.
    const auto beyond = [&](const Vec3& v) { return (v.cwiseAbs().array() > kMaxCoord).any(); };
    const char* far = beyond(o.box.center) ? ".box.center"
                      : beyond(o.box.size) ? ".box.size"
                      : beyond(o.position) ? ".position"
                                           : nullptr;
    if (far) throw Error(ErrorCode::invalid, file, at(i) + far, "coordinate beyond 1e5 m; the format is in metres");
    if (o.yaw && !std::isfinite(*o.yaw)) throw Error(ErrorCode::invalid, file, at(i) + ".yaw", "yaw is not finite");
    if (o.parent.empty() != (o.relation == Relation::none))
      throw Error(ErrorCode::invalid, file, at(i) + ".relation",
          "relation must be 'on' or 'in' when a parent is given, and absent otherwise");
    if (!o.room.empty() && !room_ids.count(o.room))
      throw Error(ErrorCode::invalid, file, at(i) + ".room", "room '" + o.room + "' does not exist");
    if (o.known && o.role != Role::movable)
      throw Error(ErrorCode::invalid, file, at(i) + ".known",
          "only a movable object can be known; '" + o.id +
              "' is stationary, and stationary items are always graph nodes");
  }
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const Object& o = s.objects[i];
    if (o.parent.empty()) continue;
    if (o.parent == o.id)
      throw Error(ErrorCode::invalid, file, at(i) + ".parent", "an object cannot be its own parent");
    if (!ids.count(o.parent))
      throw Error(ErrorCode::invalid, file, at(i) + ".parent", "parent '" + o.parent + "' does not exist");
  }
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const Object& o = s.objects[i];
    if (o.acceptable.empty()) continue;
    const std::string f = at(i) + ".acceptable";
    if (o.role != Role::movable)
      throw Error(
          ErrorCode::invalid, file, f, "only a movable object has acceptable items; '" + o.id + "' is stationary");
    std::unordered_set<std::string_view> seen;
    for (std::size_t k = 0; k < o.acceptable.size(); ++k) {
      const std::string& a = o.acceptable[k];
      const std::string fk = f + "[" + std::to_string(k) + "]";
      const auto it = ids.find(a);
      if (it == ids.end()) throw Error(ErrorCode::invalid, file, fk, "item '" + a + "' does not exist");
      if (s.objects[it->second].role != Role::stationary)
        throw Error(ErrorCode::invalid, file, fk, "'" + a + "' is not a stationary item");
      if (!seen.insert(a).second) throw Error(ErrorCode::invalid, file, fk, "'" + a + "' is listed twice");
    }
  }
  // Parent cycles: follow each chain at most N steps, with a visited mark per walk start.
  std::vector<int> state(s.objects.size(), 0);  // 0 = unseen, 1 = on current path, 2 = done
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    std::vector<std::size_t> path;
    std::size_t cur = i;
    while (state[cur] == 0) {
      state[cur] = 1;
      path.push_back(cur);
      const Object& o = s.objects[cur];
      if (o.parent.empty()) break;
      cur = ids.at(o.parent);
      if (state[cur] == 1)
        throw Error(ErrorCode::invalid, file, at(cur) + ".parent",
            "parent cycle through '" + s.objects[cur].id + "'; a receptacle chain must end");
    }
    for (std::size_t k : path) state[k] = 2;
  }
  if (s.robot && (!s.robot->position.allFinite() || !std::isfinite(s.robot->yaw)))
    throw Error(ErrorCode::invalid, file, "robot", "robot pose is not finite");
}

std::string table_cell(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else if (ch == '|') {
      out += "\\|";
    } else {
      out += ch;
    }
  }
  return out;
}

void mark_known(
    Scene& scene, const std::vector<std::string>& ids, bool all, const std::string& file, const std::string& field) {
  for (const std::string& id : ids) {
    const Object* o = scene.find_object(id);
    if (!o)
      throw Error(ErrorCode::usage, file.empty() ? scene.id : file, field,
          "scene '" + scene.id + "' has no object with id '" + id + "'");
    if (o->role != Role::movable)
      throw Error(ErrorCode::usage, file.empty() ? scene.id : file, field,
          "'" + id +
              "' is a stationary item; only movable objects can be known (stationary items are always graph nodes)");
  }
  for (const std::string& id : ids) scene.find_object(id)->known = true;
  if (all)
    for (Object& o : scene.objects)
      if (o.role == Role::movable) o.known = true;
}

std::string canonical_room_type(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == ' ' || c == '_' || c == '-') {
      if (!out.empty() && out.back() != '_') out += '_';
      continue;
    }
    if (std::isupper(static_cast<unsigned char>(c)) && i > 0 && std::islower(static_cast<unsigned char>(s[i - 1])) &&
        !out.empty() && out.back() != '_')
      out += '_';
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

}  // namespace csg
