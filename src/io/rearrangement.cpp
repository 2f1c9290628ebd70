#include "csg/io/rearrangement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "csg/io/ithor.hpp"
#include "csg/io/json.hpp"
#include "csg/support.hpp"

namespace csg::io {

namespace {

ObjectPose parse_pose(const JsonField& f) {
  if (!f.is_object()) f.expected("an object {name, position, rotation}");
  ObjectPose p;
  const JsonField name = f.has("name") ? f["name"] : f["objectName"];
  p.name = name.string();
  if (p.name.empty()) name.fail(ErrorCode::invalid, "object name is empty");
  p.position = unity_to_library(f["position"].xyz());
  p.yaw = unity_yaw_to_library(f["rotation"]["y"].number());
  return p;
}

std::vector<ObjectPose> parse_poses(const JsonField& list, const Limits& lim) {
  const std::size_t n = list.array_size(lim.max_objects);
  std::vector<ObjectPose> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) out.push_back(parse_pose(list.at(k)));
  return out;
}

/// Angle wrapped to (-π, π].
double wrap(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

}  // namespace

std::vector<RearrangementEpisode> load_rearrangement(
    const std::string& path, const Limits& limits, std::string_view scene) {
  return rearrangement_from_json(read_json_file(path, limits), path, limits, scene);
}

std::vector<RearrangementEpisode> rearrangement_from_json(
    const json& root, const std::string& path, const Limits& limits, std::string_view scene) {
  const JsonField top(root, path, "", &limits);
  if (!top.is_object()) top.expected("an object (scene -> list of episodes)");
  std::vector<RearrangementEpisode> out;
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (!scene.empty() && it.key() != scene) continue;
    const JsonField eps(it.value(), path, it.key(), &limits);
    // The key names the base room file <key>_physics.json in --ithor-rooms: it must be a plain
    // name (FloorPlan1), never a path ("../../x" would read outside that folder).
    const std::string& key = it.key();
    const bool plain = !key.empty() && key.size() <= 128 && key != "." && key != ".." &&
                       std::all_of(key.begin(), key.end(),
                           [](char c) {
                             return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                                    c == '_' || c == '-' || c == '.';
                           }) &&
                       key.find("..") == std::string::npos;
    if (!plain)
      throw Error(ErrorCode::invalid, path, key.size() > 80 ? key.substr(0, 80) + "..." : key,
          "is not a room name (letters, digits, '_', '-', '.'; no folders): the key names the base room file "
          "<key>_physics.json in --ithor-rooms");
    const std::size_t n = eps.array_size(limits.max_objects);
    for (std::size_t i = 0; i < n; ++i) {
      const JsonField e = eps.at(i);
      if (!e.is_object()) e.expected("an object (one episode)");
      RearrangementEpisode ep;
      ep.scene = it.key();
      ep.index = static_cast<int>(i);
      ep.file = path;
      ep.start = parse_poses(e["starting_poses"], limits);
      ep.target = parse_poses(e["target_poses"], limits);
      if (auto od = e.find("openable_data")) {
        const std::size_t m = od->array_size(limits.max_objects);
        for (std::size_t k = 0; k < m; ++k) {
          const JsonField d = od->at(k);
          const JsonField name = d.has("name") ? d["name"] : d["objectName"];
          const std::string nm = name.string();
          ep.open_start.emplace_back(nm, d["start_openness"].number() > 0);
          ep.open_target.emplace_back(nm, d["target_openness"].number() > 0);
        }
      }
      if (auto ap = e.find("agent_position")) {
        RobotPose pose;
        pose.position = unity_to_library(ap->xyz()).head<2>();
        if (auto ar = e.find("agent_rotation"))
          pose.yaw = unity_yaw_to_library(ar->is_object() ? (*ar)["y"].number() : ar->number());
        ep.agent = pose;
      }
      out.push_back(std::move(ep));
    }
  }
  return out;
}

Scene apply_rearrangement(const Scene& base, const RearrangementEpisode& ep, PoseSet which) {
  const bool start = which == PoseSet::start;
  Scene s = base;
  s.id = base.id + "/ep" + std::to_string(ep.index) + "/" + (start ? "start" : "target");
  s.source = "rearrangement";
  if (ep.agent) s.robot = ep.agent;

  std::unordered_map<std::string, std::size_t> by_name;
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    if (!s.objects[i].name.empty()) by_name.emplace(s.objects[i].name, i);
  const std::string where = ep.scene + "[" + std::to_string(ep.index) + "]";
  auto lookup = [&](const std::string& name, const std::string& field) -> Object& {
    const auto it = by_name.find(name);
    if (it == by_name.end())
      throw Error(ErrorCode::invalid, ep.file, field,
          "episode " + where + ": object '" + name + "' is not in the base scene '" + base.id + "'");
    return s.objects[it->second];
  };

  const auto& poses = start ? ep.start : ep.target;
  const std::string list = where + (start ? ".starting_poses" : ".target_poses");
  constexpr double quarter_turn = 0.5 * std::numbers::pi;
  constexpr double snap = std::numbers::pi / 180.0;  // 1°: physics jitter, not a real turn
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const ObjectPose& p = poses[k];
    Object& o = lookup(p.name, list + "[" + std::to_string(k) + "].name");
    const double delta = wrap(p.yaw - o.yaw.value_or(p.yaw));
    const double quarters = std::round(delta / quarter_turn);
    const bool snapped = std::abs(delta - quarters * quarter_turn) <= snap;
    double c = std::cos(snapped ? quarters * quarter_turn : delta);
    double sn = std::sin(snapped ? quarters * quarter_turn : delta);
    if (snapped) {  // exact 0 / ±1 so that a 90° turn swaps extents exactly
      c = std::round(c);
      sn = std::round(sn);
    }
    const Vec2 off = (o.box.center - o.position).head<2>();
    const Vec2 ext = o.box.size.head<2>();
    const double dz = o.box.center.z() - o.position.z();
    o.box.center = Vec3(
        p.position.x() + c * off.x() - sn * off.y(), p.position.y() + sn * off.x() + c * off.y(), p.position.z() + dz);
    o.box.size.head<2>() =
        Vec2(std::abs(c) * ext.x() + std::abs(sn) * ext.y(), std::abs(sn) * ext.x() + std::abs(c) * ext.y());
    o.position = p.position;
    o.yaw = p.yaw;
  }
  const auto& open = start ? ep.open_start : ep.open_target;
  for (std::size_t k = 0; k < open.size(); ++k) {
    Object& o = lookup(open[k].first, where + ".openable_data[" + std::to_string(k) + "].name");
    o.is_open = open[k].second;
  }
  infer_support(s);
  // With keep_structural the Floor is a stationary object; it still is never a receptacle (ithor.hpp).
  for (Object& o : s.objects) {
    if (o.role != Role::movable || o.parent.empty()) continue;
    const auto it = std::find_if(s.objects.begin(), s.objects.end(), [&](const Object& x) { return x.id == o.parent; });
    if (it != s.objects.end() && is_structural_type(it->category)) {
      o.parent.clear();
      o.relation = Relation::none;
    }
  }
  s.reindex();
  validate(s, ep.file);
  return s;
}

std::vector<std::string> changed_objects(
    const Scene& base, const RearrangementEpisode& ep, PoseSet which, double tol_m, double tol_rad) {
  std::unordered_map<std::string, const Object*> by_name;
  for (const Object& o : base.objects)
    if (!o.name.empty()) by_name.emplace(o.name, &o);
  std::vector<std::string> out;
  for (const ObjectPose& p : which == PoseSet::start ? ep.start : ep.target) {
    const auto it = by_name.find(p.name);
    if (it == by_name.end()) continue;
    const Object& o = *it->second;
    if ((o.position - p.position).norm() > tol_m || std::abs(wrap(p.yaw - o.yaw.value_or(p.yaw))) > tol_rad)
      out.push_back(p.name);
  }
  return out;
}

}  // namespace csg::io
