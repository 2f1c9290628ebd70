#include "csg/search/episodes.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "csg/io/ithor.hpp"
#include "csg/nav/planner.hpp"
#include "csg/viz/svg.hpp"

namespace csg::search {

std::string room_type_of(const Scene& scene) {
  if (std::string t = io::ithor_room_type(std::string_view(scene.id)); !t.empty()) return t;
  if (scene.source == "procthor" || scene.rooms.size() > 1) return "house";
  if (scene.rooms.size() == 1 && !scene.rooms.front().type.empty())
    return canonical_room_type(scene.rooms.front().type);
  return "other";
}

std::vector<std::size_t> detection_cells(const Visibility& vis, std::string_view category, double max_distance) {
  const Scene& scene = vis.scene();
  const nav::OccupancyGrid& g = vis.grid();
  std::vector<std::uint8_t> mark(g.size(), 0);
  const int reach = static_cast<int>(std::ceil(max_distance / g.cell_size())) + 1;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    if (o.role != Role::movable || !same_category(o.category, category) || vis.hidden(i)) continue;
    const nav::Cell oc = g.world_to_cell(vis.floor_point(i));
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const nav::Cell c{oc.x + dx, oc.y + dy};
        if (!g.free(c) || mark[g.index(c)]) continue;
        if (vis.detectable_from(c, i, max_distance)) mark[g.index(c)] = 1;
      }
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < mark.size(); ++i)
    if (mark[i]) out.push_back(i);
  return out;
}

std::optional<double> shortest_path_to(
    const nav::OccupancyGrid& grid, nav::Cell start, const std::vector<std::size_t>& cells) {
  if (!grid.free(start) || cells.empty()) return std::nullopt;
  const nav::DistanceField df = nav::dijkstra(grid, start);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i : cells) best = std::min(best, df.distance(grid.cell_of_index(i)));
  if (!std::isfinite(best)) return std::nullopt;
  return best;
}

std::vector<Episode> make_episodes(
    const Scene& scene, const Visibility& vis, const EpisodeOptions& options, std::uint64_t seed) {
  const nav::OccupancyGrid& g = vis.grid();
  // Detectable target categories, each with the first instance (scene order) and its cells.
  struct Target {
    std::string category, id;
    std::vector<std::size_t> cells;
  };
  std::vector<Target> targets;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    if (o.role != Role::movable || vis.hidden(i)) continue;
    if (std::any_of(
            targets.begin(), targets.end(), [&](const Target& t) { return same_category(t.category, o.category); }))
      continue;
    std::vector<std::size_t> cells = detection_cells(vis, o.category, options.success_distance);
    if (cells.empty()) continue;
    targets.push_back(Target{o.category, o.id, std::move(cells)});
  }
  std::vector<Episode> out;
  if (targets.empty() || options.per_scene <= 0) return out;
  std::vector<std::size_t> free_cells;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g.free(g.cell_of_index(i))) free_cells.push_back(i);
  if (free_cells.empty()) return out;

  Rng rng(mix_seed(seed, hash_string(scene.id)));
  std::vector<std::size_t> order(targets.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);

  const std::string room_type = room_type_of(scene);
  for (int k = 0; k < options.per_scene; ++k) {
    const Target& t = targets[order[static_cast<std::size_t>(k) % order.size()]];
    // Rejection sampling: a draw is kept when a detection cell is reachable from it (one
    // Dijkstra sweep per draw gives ℓ at the same time).
    for (int attempt = 0; attempt < options.max_start_attempts; ++attempt) {
      const nav::Cell c = g.cell_of_index(free_cells[rng.below(free_cells.size())]);
      const int heading = static_cast<int>(rng.below(kHeadings));
      if (std::binary_search(t.cells.begin(), t.cells.end(), g.index(c))) continue;
      const std::optional<double> l = shortest_path_to(g, c, t.cells);
      if (!l || !(*l > 0.0)) continue;
      Episode e;
      e.scene = scene.id;
      e.room_type = room_type;
      e.index = k;
      e.target = t.category;
      e.target_id = t.id;
      e.start = GridPose{c, heading};
      e.shortest_path = *l;
      e.seed = mix_seed(mix_seed(seed, hash_string(scene.id)), static_cast<std::uint64_t>(k) + 1);
      out.push_back(std::move(e));
      break;
    }
  }
  return out;
}

double spl_term(bool success, double shortest, double path) noexcept {
  if (!success) return 0.0;
  const double m = std::max(path, shortest);
  return m > 0.0 ? shortest / m : 1.0;
}

void MetricsAccumulator::add(bool success, double shortest, double path) noexcept {
  ++n_;
  if (success) ++s_;
  spl_sum_ += spl_term(success, shortest, path);
}

Metrics MetricsAccumulator::result() const noexcept {
  Metrics m;
  m.episodes = n_;
  m.successes = s_;
  if (n_) {
    m.sr = double(s_) / double(n_);
    m.spl = spl_sum_ / double(n_);
  }
  return m;
}

nlohmann::ordered_json episode_json(const Episode& e, const std::string& policy, const SearchResult& r) {
  nlohmann::ordered_json j;
  j["scene"] = e.scene;
  j["room_type"] = e.room_type;
  j["episode"] = e.index;
  j["target"] = e.target;
  j["target_id"] = e.target_id;
  j["policy"] = policy;
  j["success"] = r.success;
  j["steps"] = r.steps;
  j["path_length"] = std::round(r.path_length * 1e4) / 1e4;
  j["shortest_path_length"] = std::round(e.shortest_path * 1e4) / 1e4;
  j["spl"] = std::round(spl_term(r.success, e.shortest_path, r.path_length) * 1e6) / 1e6;
  j["start"] = {{"cell", {e.start.cell.x, e.start.cell.y}}, {"heading_deg", e.start.heading * 45}};
  j["end"] = to_string(r.end);
  if (!r.found_id.empty()) j["found"] = r.found_id;
  return j;
}

// --- SVG --------------------------------------------------------------------------------------

std::string trajectory_svg(const Scene& truth, const nav::OccupancyGrid& grid, const Episode& e,
    const std::string& policy, const SearchResult& r) {
  const double c = grid.cell_size();
  const double wm = grid.width() * c, hm = grid.height() * c;
  const double scale = std::clamp(1400.0 / std::max(wm, hm), 10.0, 120.0);  // px per metre
  const double margin = 30.0;
  const double W = std::max(wm * scale + 2 * margin, 520.0), H = hm * scale + 2 * margin + 30;
  const Vec2 lo = grid.origin(), hi = grid.origin() + Vec2(wm, hm);
  viz::SvgCanvas cv(lo, hi, scale, Vec2(margin, margin + 30), /*decimals=*/2);
  auto X = [&](double x) { return cv.x(x); };
  auto Y = [&](double y) { return cv.y(y); };
  auto fmt = [&](double v) { return cv.num(v); };
  using viz::xml_escape;
  std::ostringstream s;
  s << "<text x=\"" << margin << "\" y=\"16\" font-size=\"13\">"
    << xml_escape(
           e.scene + " · " + policy + " · target " + e.target + " · " + (r.success ? "success" : to_string(r.end)))
    << "</text>\n<text x=\"" << margin << "\" y=\"34\" font-size=\"12\">"
    << xml_escape(std::to_string(r.steps) + " steps, path " + fmt(r.path_length) + " m, shortest " +
                  fmt(e.shortest_path) + " m; green start, blue path, magenta goals, red target")
    << "</text>\n";
  // Cells, run-length encoded per row: 0 free, 1 inflated margin, 2 obstacle.
  const char* fills[3] = {"#f4f4f4", "#d9d9d9", "#7f7f7f"};
  for (int iy = 0; iy < grid.height(); ++iy) {
    int ix = 0;
    while (ix < grid.width()) {
      auto kind = [&](int x) {
        const nav::Cell cc{x, iy};
        return grid.obstacle(cc) ? 2 : (grid.free(cc) ? 0 : 1);
      };
      const int k = kind(ix);
      int end = ix + 1;
      while (end < grid.width() && kind(end) == k) ++end;
      const double x0 = grid.origin().x() + ix * c, y1 = grid.origin().y() + (iy + 1) * c;
      s << "<rect x=\"" << fmt(X(x0)) << "\" y=\"" << fmt(Y(y1)) << "\" width=\"" << fmt((end - ix) * c * scale)
        << "\" height=\"" << fmt(c * scale + 0.3) << "\" fill=\"" << fills[k] << "\"/>\n";
      ix = end;
    }
  }
  for (const Object& o : truth.objects) {
    if (o.role != Role::stationary) continue;
    const Vec3 bmin = o.box.min(), bmax = o.box.max();
    s << "<rect x=\"" << fmt(X(bmin.x())) << "\" y=\"" << fmt(Y(bmax.y())) << "\" width=\""
      << fmt((bmax.x() - bmin.x()) * scale) << "\" height=\"" << fmt((bmax.y() - bmin.y()) * scale)
      << "\" fill=\"none\" stroke=\"#8c6d46\" stroke-width=\"1\"><title>" << xml_escape(o.category)
      << "</title></rect>\n";
  }
  for (const Object& o : truth.objects) {
    if (o.role != Role::movable || !same_category(o.category, e.target)) continue;
    s << "<circle cx=\"" << fmt(X(o.box.center.x())) << "\" cy=\"" << fmt(Y(o.box.center.y()))
      << "\" r=\"7\" fill=\"#e31a1c\" stroke=\"black\"><title>" << xml_escape(o.id) << "</title></circle>\n";
  }
  for (std::size_t k = 0; k < r.goals.size(); ++k) {
    const Vec2 p = grid.cell_center(r.goals[k]);
    s << "<rect x=\"" << fmt(X(p.x()) - 5) << "\" y=\"" << fmt(Y(p.y()) - 5)
      << "\" width=\"10\" height=\"10\" fill=\"#ff00ff\" opacity=\"0.8\"/>"
      << "<text x=\"" << fmt(X(p.x()) + 7) << "\" y=\"" << fmt(Y(p.y()) - 6)
      << "\" font-family=\"sans-serif\" font-size=\"11\" fill=\"#a000a0\">" << (k + 1) << "</text>\n";
  }
  if (!r.trajectory.empty()) {
    s << "<polyline fill=\"none\" stroke=\"#1f78b4\" stroke-width=\"2.5\" points=\"";
    for (const GridPose& p : r.trajectory) {
      const Vec2 w = grid.cell_center(p.cell);
      s << fmt(X(w.x())) << "," << fmt(Y(w.y())) << " ";
    }
    s << "\"/>\n";
    const Vec2 a = grid.cell_center(r.trajectory.front().cell);
    s << "<circle cx=\"" << fmt(X(a.x())) << "\" cy=\"" << fmt(Y(a.y())) << "\" r=\"7\" fill=\"#33a02c\"/>\n";
    const GridPose& last = r.trajectory.back();
    const Vec2 b = grid.cell_center(last.cell);
    const double yaw = heading_yaw(last.heading);
    s << "<line x1=\"" << fmt(X(b.x())) << "\" y1=\"" << fmt(Y(b.y())) << "\" x2=\""
      << fmt(X(b.x() + 0.3 * std::cos(yaw))) << "\" y2=\"" << fmt(Y(b.y() + 0.3 * std::sin(yaw)))
      << "\" stroke=\"black\" stroke-width=\"2\"/>\n";
    s << "<circle cx=\"" << fmt(X(b.x())) << "\" cy=\"" << fmt(Y(b.y())) << "\" r=\"5\" fill=\"#1f78b4\"/>\n";
  }
  cv += s.str();
  return cv.finish(W, H);
}

}  // namespace csg::search
