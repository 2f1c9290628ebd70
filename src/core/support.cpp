#include "csg/support.hpp"

#include <cmath>
#include <limits>
#include <unordered_map>

#include "csg/error.hpp"

namespace csg {

namespace {

double volume(const Box& b) { return b.size.x() * b.size.y() * b.size.z(); }
double footprint_area(const Box& b) { return b.size.x() * b.size.y(); }

bool footprint_inside(const Box& inner, const Box& outer, double margin) {
  const Vec2 lo_i = inner.min().head<2>(), hi_i = inner.max().head<2>();
  const Vec2 lo_o = outer.min().head<2>(), hi_o = outer.max().head<2>();
  return (lo_i.array() >= lo_o.array() - margin).all() && (hi_i.array() <= hi_o.array() + margin).all();
}

/// Area of the intersection of the two boxes' footprints.
double footprint_overlap(const Box& a, const Box& b) {
  const Vec2 lo = a.min().head<2>().cwiseMax(b.min().head<2>());
  const Vec2 hi = a.max().head<2>().cwiseMin(b.max().head<2>());
  const Vec2 d = (hi - lo).cwiseMax(0.0);
  return d.x() * d.y();
}

/// How `o` fits supporter `s` (Relation::none = not at all); see support.hpp.
Relation fit_of(const Box& o, const Box& s, const SupportOptions& opts) {
  const double bottom = o.min().z(), s_top = s.max().z();
  const bool centre_inside = s.contains(o.center, 1e-3);
  if (!opts.scan_noise) {
    if (centre_inside) return Relation::in;
    if (std::abs(bottom - s_top) <= opts.on_tolerance && footprint_inside(o, s, opts.footprint_margin))
      return Relation::on;
    return Relation::none;
  }
  const bool centre_high = o.center.z() >= s_top - opts.centre_margin * o.size.z();
  // With its centre in S's top band, O rises out of S: it stands on it; deeper, it is inside.
  if (centre_inside) return centre_high ? Relation::on : Relation::in;
  if (std::abs(bottom - s_top) <= opts.on_tolerance && footprint_inside(o, s, opts.footprint_margin))
    return Relation::on;
  if (bottom > s_top + opts.on_tolerance || !centre_high) return Relation::none;
  const double area = footprint_area(o);
  const bool over = area > 0.0 ? footprint_overlap(o, s) >= opts.min_footprint_overlap * area
                               : ((o.center.head<2>() - s.center.head<2>()).cwiseAbs().array() <=
                                     0.5 * s.size.head<2>().array() + opts.footprint_margin)
                                     .all();
  return over ? Relation::on : Relation::none;
}

}  // namespace

Relation box_relation(const Box& object, const Box& parent) {
  return parent.contains(object.center, 1e-3) ? Relation::in : Relation::on;
}

SupportChoice choose_support(const Box& object, std::span<const Box> boxes, std::span<const Relation> fits) {
  CSG_ASSERT(boxes.size() == fits.size());
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::ptrdiff_t best_in = -1, best_on = -1;
  double in_vol = inf, in_dist = inf;
  double on_gap = inf, on_area = inf, on_dist = inf;
  const double bottom = object.min().z();
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const Box& b = boxes[k];
    const double dist = (b.center - object.center).norm();
    if (fits[k] == Relation::in) {
      const double v = volume(b);
      // Strict comparisons keep the earliest candidate on an exact tie.
      if (v < in_vol || (v == in_vol && dist < in_dist)) {
        best_in = static_cast<std::ptrdiff_t>(k);
        in_vol = v;
        in_dist = dist;
      }
    } else if (fits[k] == Relation::on) {
      const double gap = std::abs(bottom - b.max().z());
      const double area = footprint_area(b);
      if (gap < on_gap || (gap == on_gap && (area < on_area || (area == on_area && dist < on_dist)))) {
        best_on = static_cast<std::ptrdiff_t>(k);
        on_gap = gap;
        on_area = area;
        on_dist = dist;
      }
    }
  }
  if (best_in >= 0 && best_on >= 0) {
    // A surface nested inside the container (shelf in a shelving unit) is the more specific support.
    if (boxes[static_cast<std::size_t>(best_in)].contains(boxes[static_cast<std::size_t>(best_on)].center))
      return {best_on, Relation::on};
    return {best_in, Relation::in};
  }
  if (best_in >= 0) return {best_in, Relation::in};
  if (best_on >= 0) return {best_on, Relation::on};
  return {};
}

void infer_support(Scene& scene, const SupportOptions& opts) {
  std::vector<std::size_t> supporters;
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].role == Role::stationary) supporters.push_back(i);

  std::unordered_map<std::string, std::size_t> index;
  index.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) index.emplace(scene.objects[i].id, i);

  // True if `from`'s parent chain reaches `target`: making `from` target's parent would close a
  // loop. Bounded by N steps even on a corrupt chain.
  auto chain_reaches = [&](std::size_t from, std::size_t target) {
    std::size_t cur = from;
    for (std::size_t steps = 0; steps <= scene.objects.size(); ++steps) {
      if (cur == target) return true;
      const std::string& p = scene.objects[cur].parent;
      if (p.empty()) return false;
      const auto it = index.find(p);
      if (it == index.end()) return false;
      cur = it->second;
    }
    return true;
  };

  std::vector<Box> boxes;
  std::vector<Relation> fits;
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    Object& o = scene.objects[i];
    if (opts.movable_only ? o.role != Role::movable : !o.parent.empty()) continue;
    boxes.clear();
    fits.clear();
    which.clear();
    for (std::size_t s : supporters) {
      if (s == i) continue;
      const Box& b = scene.objects[s].box;
      const Relation fit = fit_of(o.box, b, opts);
      if (fit == Relation::none || chain_reaches(s, i)) continue;
      boxes.push_back(b);
      fits.push_back(fit);
      which.push_back(s);
    }
    const SupportChoice c = choose_support(o.box, boxes, fits);
    if (c.index < 0) {
      o.parent.clear();
      o.relation = Relation::none;
    } else {
      o.parent = scene.objects[which[static_cast<std::size_t>(c.index)]].id;
      o.relation = c.relation;
    }
  }
}

}  // namespace csg
