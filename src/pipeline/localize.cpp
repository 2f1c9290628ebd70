#include "csg/pipeline/localize.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "csg/error.hpp"

namespace csg {

nav::Hyperparameters preset_for(std::string_view preset, const Scene& scene, const std::string& field) {
  if (preset == "auto")
    return scene.rooms.size() > 1 ? nav::Hyperparameters(nav::ProcthorMultiRoomPreset{})
                                  : nav::Hyperparameters(nav::Ai2thorPreset{});
  if (auto h = nav::preset_by_name(preset)) return *h;
  throw Error(ErrorCode::usage, "", field, "unknown preset '" + std::string(preset) + "'");
}

bool is_preset_name(std::string_view preset) { return preset == "auto" || nav::preset_by_name(preset).has_value(); }

void check_localize_options(
    const LocalizeOptions& opts, const std::string& radius_field, const std::string& hint_field) {
  const double r = opts.params.radius;
  if (!(r >= 0.05 && r <= 100.0))
    throw Error(ErrorCode::usage, "", radius_field, "must be in [0.05, 100] m, got " + std::to_string(r));
  const double f = opts.room_hint_factor;
  if (!(f >= 0.0 && f <= 1.0))
    throw Error(ErrorCode::usage, "", hint_field,
        "must be in [0, 1] (a factor on the likelihood of items outside the named rooms), got " + std::to_string(f));
}

PreparedScene PreparedScene::make(const Scene& scene, const LocalizeOptions& opts, const Limits& limits) {
  PreparedScene p;
  p.scene = std::make_shared<const Scene>(scene);
  p.rebuild_graph(opts.edges, limits);
  p.grid = nav::OccupancyGrid::from_scene(scene, opts.grid, scene.id);
  return p;
}

PreparedScene PreparedScene::make(
    std::shared_ptr<const Scene> scene, nav::OccupancyGrid grid, const LocalizeOptions& opts, const Limits& limits) {
  if (!scene) throw Error(ErrorCode::usage, "", "scene", "no scene to prepare");
  PreparedScene p;
  p.scene = std::move(scene);
  p.rebuild_graph(opts.edges, limits);
  p.grid = std::move(grid);
  return p;
}

void PreparedScene::rebuild_graph(const EdgeRuleOptions& edges, const Limits& limits) {
  if (!scene) throw Error(ErrorCode::usage, "", "scene", "no scene to prepare");
  graph = build_graph_with_known(*scene, edges, limits);
  stationary = graph.stationary_part();
}

namespace {

// Without a pose, the robot stands at the free cell nearest the middle of the free space:
// a neutral start that favours no item.
Vec2 default_robot(const nav::OccupancyGrid& grid) {
  Vec2 sum = Vec2::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const nav::Cell c = grid.cell_of_index(i);
    if (!grid.free(c)) continue;
    sum += grid.cell_center(c);
    ++n;
  }
  if (n == 0) return grid.origin();
  const Vec2 mid = sum / static_cast<double>(n);
  if (auto c = grid.nearest_free(mid)) return grid.cell_center(*c);
  return mid;
}

// A robot that stands far outside the map is a wrong pose (swapped axes, another scene, mm
// instead of m), not one to snap silently to the nearest free cell.
void check_robot_in_map(const nav::OccupancyGrid& grid, const Vec2& robot, const std::string& scene, bool from_scene) {
  constexpr double kMargin = 1.0;  // m beyond the map's edge still accepted (a robot at a door)
  if (grid.size() == 0) return;
  const Vec2 lo = grid.origin();
  const Vec2 hi = lo + Vec2(grid.width() * grid.cell_size(), grid.height() * grid.cell_size());
  const double dx = std::max({lo.x() - robot.x(), robot.x() - hi.x(), 0.0});
  const double dy = std::max({lo.y() - robot.y(), robot.y() - hi.y(), 0.0});
  const double d = std::hypot(dx, dy);
  if (!(d <= kMargin)) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "(%g, %g) is %.3g m outside the map, which spans x %.3g..%.3g and y %.3g..%.3g m",
        robot.x(), robot.y(), d, lo.x(), hi.x(), lo.y(), hi.y());
    throw Error(ErrorCode::invalid, scene, from_scene ? "robot.position" : "robot", buf);
  }
}

}  // namespace

LocalizeResult localize(const PreparedScene& ps, const ItemScorer& scorer, const TargetQuery& target,
    const std::optional<Vec2>& robot, const LocalizeOptions& opts) {
  if (!ps.scene) throw Error(ErrorCode::usage, "", "scene", "PreparedScene without a scene");
  const std::vector<double> p = scorer.score(*ps.scene, ps.scoring_graph(scorer), target);
  if (p.size() != ps.graph.num_stationary())
    throw Error(ErrorCode::invalid, ps.scene->id, "scores",
        "scorer '" + scorer.name() + "' returned " + std::to_string(p.size()) + " scores for " +
            std::to_string(ps.graph.num_stationary()) + " items");
  return localize_scored(ps, p, target, robot, opts);
}

LocalizeResult localize_scored(const PreparedScene& ps, std::span<const double> p, const TargetQuery& target,
    const std::optional<Vec2>& robot, const LocalizeOptions& opts) {
  if (!ps.scene) throw Error(ErrorCode::usage, "", "scene", "PreparedScene without a scene");
  const Scene& scene = *ps.scene;
  // One value per stationary node: the known movable nodes (after them) are never ranked.
  if (p.size() != ps.graph.num_stationary())
    throw Error(ErrorCode::invalid, scene.id, "scores",
        std::to_string(p.size()) + " likelihoods for " + std::to_string(ps.graph.num_stationary()) + " items");
  LocalizeResult r;
  r.target = target;
  // Room hints: a user who says where the object was expects the search to start there.
  std::vector<double> factor(p.size(), 1.0);
  if (!target.room_hints.empty() && opts.room_hint_factor != 1.0) {
    auto hinted = [&](const Room* room) {
      return room && std::find(target.room_hints.begin(), target.room_hints.end(), canonical_room_type(room->type)) !=
                         target.room_hints.end();
    };
    bool any = false;
    for (const auto& room : scene.rooms) any = any || hinted(&room);
    if (any)
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Object& o = scene.objects[ps.graph.nodes()[i].object];
        if (!hinted(scene.room_at(Vec2(o.box.center.x(), o.box.center.y())))) factor[i] = opts.room_hint_factor;
      }
  }
  std::vector<nav::ItemLikelihood> items(p.size());
  r.items.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const GraphNode& n = ps.graph.nodes()[i];
    const Object& o = scene.objects[n.object];
    items[i] = {n.id, Vec2(o.box.center.x(), o.box.center.y()), std::clamp(p[i] * factor[i], 0.0, 1.0)};
    r.items[i] = {i, n.id, n.category, o.box.center, items[i].likelihood};
  }
  std::stable_sort(r.items.begin(), r.items.end(),
      [](const ScoredItem& a, const ScoredItem& b) { return a.likelihood > b.likelihood; });
  if (opts.top_items && r.items.size() > opts.top_items) r.items.resize(opts.top_items);

  if (robot) {
    r.robot = *robot;
    r.robot_given = true;
  } else if (scene.robot) {
    r.robot = scene.robot->position;
    r.robot_given = true;
  } else {
    r.robot = default_robot(ps.grid);
  }
  if (r.robot_given) check_robot_in_map(ps.grid, r.robot, scene.id, !robot);
  if (!items.empty()) r.localization = nav::localize_regions(items, ps.grid, r.robot, opts.params);
  return r;
}

nlohmann::ordered_json to_json(const LocalizeResult& r, const PreparedScene& ps, const LocalizeOptions& opts) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["format"] = "csg-localization";
  j["version"] = 1;
  j["scene"] = ps.scene ? ps.scene->id : "";
  ordered_json t;
  t["request"] = r.target.request;
  t["category"] = r.target.category;
  if (!r.target.name.empty()) t["name"] = r.target.name;
  t["matched_by"] = text::to_string(r.target.matched_by);
  t["relation"] = text::to_string(r.target.relation);
  t["confidence"] = r.target.confidence;
  t["low_confidence"] = r.target.low_confidence;
  if (!r.target.sense.empty()) t["wordnet_sense"] = r.target.sense;
  t["known"] = r.target.known;
  t["room_hints"] = r.target.room_hints;
  j["target"] = t;
  j["robot"] = {{"position", {r.robot.x(), r.robot.y()}}, {"given", r.robot_given}};
  ordered_json items = ordered_json::array();
  for (const auto& it : r.items)
    items.push_back({{"id", it.id}, {"category", it.category},
        {"position", {it.position.x(), it.position.y(), it.position.z()}}, {"likelihood", it.likelihood}});
  j["items"] = std::move(items);
  const auto& loc = r.localization;
  ordered_json regions = ordered_json::array();
  const std::size_t nr = opts.top_regions ? std::min(opts.top_regions, loc.regions.size()) : loc.regions.size();
  for (std::size_t k = 0; k < nr; ++k) {
    const auto& g = loc.regions[k];
    regions.push_back(
        {{"rank", k + 1}, {"center", {g.center.x(), g.center.y()}}, {"point", {g.point_world.x(), g.point_world.y()}},
            {"weight", g.weight}, {"weight_rank", g.weight_rank}, {"distance", g.distance}, {"cost", g.cost}});
  }
  j["regions"] = std::move(regions);
  j["fallback"] = loc.map.fallback;
  if (auto g = loc.goal())
    j["goal"] = {{"point", {g->point_world.x(), g->point_world.y()}}, {"cost", g->cost}, {"distance", g->distance}};
  else
    j["goal"] = nullptr;
  return j;
}

}  // namespace csg
