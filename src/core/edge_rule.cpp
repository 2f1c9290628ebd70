#include "csg/edge_rule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "csg/error.hpp"

namespace csg {

const char* to_string(DistanceMetric m) noexcept {
  switch (m) {
    case DistanceMetric::center_floor: return "center-floor";
    case DistanceMetric::box_gap: return "box-gap";
    case DistanceMetric::center_3d: break;
  }
  return "center-3d";
}

bool parse_distance_metric(std::string_view s, DistanceMetric& out) noexcept {
  if (s == "center-3d") {
    out = DistanceMetric::center_3d;
    return true;
  }
  if (s == "center-floor") {
    out = DistanceMetric::center_floor;
    return true;
  }
  if (s == "box-gap") {
    out = DistanceMetric::box_gap;
    return true;
  }
  return false;
}

double rule_distance(const Box& a, const Box& b, DistanceMetric metric) noexcept {
  switch (metric) {
    case DistanceMetric::center_floor: return (a.center.head<2>() - b.center.head<2>()).norm();
    case DistanceMetric::box_gap: return Box::gap(a, b);
    case DistanceMetric::center_3d: break;
  }
  return (a.center - b.center).norm();
}

std::ptrdiff_t supporting_item(const Scene& scene, std::size_t object) {
  // Bounded walk: validate() rejects cycles, but a scene edited after loading may not be valid.
  std::size_t cur = object;
  for (std::size_t steps = 0; steps <= scene.objects.size(); ++steps) {
    const Object& o = scene.objects[cur];
    if (o.parent.empty()) return -1;
    const std::ptrdiff_t p = scene.object_index(o.parent);
    if (p < 0) return -1;
    if (scene.objects[static_cast<std::size_t>(p)].role == Role::stationary) return p;
    cur = static_cast<std::size_t>(p);
  }
  return -1;
}

namespace {

/// Uniform grid over the floor-plane extents of the stationary items. An item is entered in
/// every cell its extent overlaps (a point for centre metrics, its footprint for box-gap), so a
/// query grown by d visits every item within d under any of the three metrics.
class SpatialIndex {
 public:
  SpatialIndex(const std::vector<Box>& boxes, DistanceMetric metric, double d) : boxes_(boxes), metric_(metric) {
    const std::size_t n = boxes.size();
    lo_.resize(n);
    hi_.resize(n);
    Vec2 bmin = Vec2::Constant(std::numeric_limits<double>::infinity());
    Vec2 bmax = -bmin;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 c = boxes[i].center.head<2>();
      const Vec2 h = metric == DistanceMetric::box_gap ? Vec2(0.5 * boxes[i].size.head<2>()) : Vec2::Zero();
      lo_[i] = c - h;
      hi_[i] = c + h;
      bmin = bmin.cwiseMin(lo_[i]);
      bmax = bmax.cwiseMax(hi_[i]);
    }
    if (n == 0) bmin = bmax = Vec2::Zero();
    origin_ = bmin;
    const Vec2 span = bmax - bmin;
    // Cells of about d, but never more than ~4M of them, whatever the scene's extent.
    cell_ = std::max({d, 1e-3, span.maxCoeff() / 2048.0});
    nx_ = static_cast<long>(span.x() / cell_) + 1;
    ny_ = static_cast<long>(span.y() / cell_) + 1;
    start_.assign(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::size_t> fill;
      if (pass == 1) {
        for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
        items_.resize(start_.back());
        fill.assign(start_.begin(), start_.end() - 1);
      }
      for (std::size_t i = 0; i < n; ++i) {
        long x0, y0, x1, y1;
        cell_range(lo_[i], hi_[i], 0.0, x0, y0, x1, y1);
        for (long y = y0; y <= y1; ++y)
          for (long x = x0; x <= x1; ++x) {
            const auto c = static_cast<std::size_t>(y * nx_ + x);
            if (pass == 0)
              ++start_[c + 1];
            else
              items_[fill[c]++] = static_cast<std::int32_t>(i);
          }
      }
    }
    stamp_.assign(n, 0);
  }

  /// Calls f(j, distance) for every item j != skip within distance < d of `q` (each once).
  template <class F>
  void for_each_within(const Box& q, double d, std::ptrdiff_t skip, F&& f) {
    Vec2 qlo, qhi;
    extent(q, qlo, qhi);
    long x0, y0, x1, y1;
    cell_range(qlo, qhi, d, x0, y0, x1, y1);
    ++epoch_;
    for (long y = y0; y <= y1; ++y)
      for (long x = x0; x <= x1; ++x) {
        visit_cell(x, y, q, skip, [&](std::size_t j, double dist) {
          if (dist < d) f(j, dist);
        });
      }
  }

  /// The item nearest to `q` (ties: lowest index), skipping `skip`; -1 if there is none.
  std::ptrdiff_t nearest(const Box& q, std::ptrdiff_t skip, double& best_dist) {
    Vec2 qlo, qhi;
    extent(q, qlo, qhi);
    long x0, y0, x1, y1;
    cell_range(qlo, qhi, 0.0, x0, y0, x1, y1);
    std::ptrdiff_t best = -1;
    best_dist = std::numeric_limits<double>::infinity();
    ++epoch_;
    const long max_ring = std::max(nx_, ny_) + 1;
    for (long ring = 0; ring <= max_ring; ++ring) {
      // Every item first met in this ring is at least (ring - 1) cells away on the floor plane,
      // and each metric is at least the floor-plane distance.
      if (best >= 0 && static_cast<double>(ring - 1) * cell_ > best_dist) break;
      const long ax = x0 - ring, bx = x1 + ring, ay = y0 - ring, by = y1 + ring;
      for (long y = ay; y <= by; ++y) {
        if (y < 0 || y >= ny_) continue;
        const bool edge_row = ring == 0 || y == ay || y == by;
        for (long x = ax; x <= bx; x += (edge_row ? 1 : std::max(1L, bx - ax))) {
          if (x < 0 || x >= nx_) continue;
          visit_cell(x, y, q, skip, [&](std::size_t j, double dist) {
            if (dist < best_dist || (dist == best_dist && static_cast<std::ptrdiff_t>(j) < best)) {
              best_dist = dist;
              best = static_cast<std::ptrdiff_t>(j);
            }
          });
        }
      }
    }
    return best;
  }

 private:
  /// Calls f(j, distance to q) for each item of cell (x, y) not yet seen in this query (epoch).
  template <class F>
  void visit_cell(long x, long y, const Box& q, std::ptrdiff_t skip, F&& f) {
    const auto c = static_cast<std::size_t>(y * nx_ + x);
    for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) {
      const auto j = static_cast<std::size_t>(items_[k]);
      if (stamp_[j] == epoch_ || static_cast<std::ptrdiff_t>(j) == skip) continue;
      stamp_[j] = epoch_;
      f(j, rule_distance(q, boxes_[j], metric_));
    }
  }

  void extent(const Box& q, Vec2& lo, Vec2& hi) const {
    const Vec2 c = q.center.head<2>();
    const Vec2 h = metric_ == DistanceMetric::box_gap ? Vec2(0.5 * q.size.head<2>()) : Vec2::Zero();
    lo = c - h;
    hi = c + h;
  }
  void cell_range(const Vec2& lo, const Vec2& hi, double grow, long& x0, long& y0, long& x1, long& y1) const {
    auto cx = [&](double v) {
      return std::clamp(static_cast<long>(std::floor((v - origin_.x()) / cell_)), 0L, nx_ - 1);
    };
    auto cy = [&](double v) {
      return std::clamp(static_cast<long>(std::floor((v - origin_.y()) / cell_)), 0L, ny_ - 1);
    };
    x0 = cx(lo.x() - grow);
    x1 = cx(hi.x() + grow);
    y0 = cy(lo.y() - grow);
    y1 = cy(hi.y() + grow);
  }

  const std::vector<Box>& boxes_;
  DistanceMetric metric_;
  std::vector<Vec2> lo_, hi_;
  Vec2 origin_ = Vec2::Zero();
  double cell_ = 1.0;
  long nx_ = 1, ny_ = 1;
  std::vector<std::size_t> start_;
  std::vector<std::int32_t> items_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
};

// The receptacle clause looks parents up by id; an unindexed scene would silently lose it.
void check_indexed(const Scene& scene) {
  if (!scene.objects.empty() && scene.object_index(scene.objects.front().id) != 0)
    throw Error(ErrorCode::invalid, scene.id, "objects",
        "the scene's id index is stale; call Scene::reindex() after editing its objects");
}

void check_options(const EdgeRuleOptions& opts) {
  if (!std::isfinite(opts.d_thre) || opts.d_thre < 0)
    throw Error(ErrorCode::usage, "", "d_thre", "the distance threshold must be a finite number >= 0");
}

struct NodeSet {
  std::vector<std::size_t> object_of;   // node -> object index
  std::vector<std::ptrdiff_t> node_of;  // object index -> node or -1
  std::vector<Box> boxes;
};

NodeSet stationary_nodes(const Scene& scene) {
  NodeSet s;
  s.node_of.assign(scene.objects.size(), -1);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (scene.objects[i].role != Role::stationary) continue;
    s.node_of[i] = static_cast<std::ptrdiff_t>(s.object_of.size());
    s.object_of.push_back(i);
    s.boxes.push_back(scene.objects[i].box);
  }
  return s;
}

EdgeRelation relation_of(Relation r) { return r == Relation::in ? EdgeRelation::in : EdgeRelation::on; }
EdgeRelation reverse(EdgeRelation r) {
  switch (r) {
    case EdgeRelation::on: return EdgeRelation::supports;
    case EdgeRelation::in: return EdgeRelation::contains;
    case EdgeRelation::supports: return EdgeRelation::on;
    case EdgeRelation::contains: return EdgeRelation::in;
    case EdgeRelation::none: break;
  }
  return EdgeRelation::none;
}

}  // namespace

std::size_t TargetLinks::num_linked() const noexcept {
  return static_cast<std::size_t>(std::count_if(reasons.begin(), reasons.end(), [](std::uint8_t r) { return r != 0; }));
}

SceneGraph build_graph(const Scene& scene, const EdgeRuleOptions& opts, const Limits& limits) {
  check_options(opts);
  check_indexed(scene);
  const NodeSet ns = stationary_nodes(scene);
  const std::size_t n = ns.object_of.size();
  SpatialIndex index(ns.boxes, opts.metric, opts.d_thre);

  // Undirected pairs (a < b) with their reasons, collected per node then merged.
  struct Pair {
    std::int32_t a, b;
    std::uint8_t reasons;
    EdgeRelation rel_ab;  // relation of a to b
    float distance;
  };
  std::vector<Pair> pairs;
  auto add_pair = [&](std::size_t i, std::size_t j, std::uint8_t reason, EdgeRelation rel_ij, double dist) {
    if (i > j) {
      std::swap(i, j);
      rel_ij = reverse(rel_ij);
    }
    pairs.push_back(
        {static_cast<std::int32_t>(i), static_cast<std::int32_t>(j), reason, rel_ij, static_cast<float>(dist)});
    if (2 * pairs.size() > limits.max_edges)
      throw Error(ErrorCode::limit, scene.id, "edges",
          "the graph exceeds the limit of " + std::to_string(limits.max_edges) + " directed edges");
  };

  std::vector<bool> linked(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    index.for_each_within(ns.boxes[i], opts.d_thre, static_cast<std::ptrdiff_t>(i), [&](std::size_t j, double dist) {
      linked[i] = true;
      if (i < j) add_pair(i, j, kReasonDistance, EdgeRelation::none, dist);
    });
    const std::ptrdiff_t sup = supporting_item(scene, ns.object_of[i]);
    if (sup >= 0) {
      const auto j = static_cast<std::size_t>(ns.node_of[static_cast<std::size_t>(sup)]);
      if (j != i) {
        linked[i] = linked[j] = true;
        add_pair(i, j, kReasonReceptacle, relation_of(scene.objects[ns.object_of[i]].relation),
            rule_distance(ns.boxes[i], ns.boxes[j], opts.metric));
      }
    }
  }
  if (opts.nearest_fallback) {
    for (std::size_t i = 0; i < n; ++i) {
      if (linked[i]) continue;
      double dist = 0;
      const std::ptrdiff_t j = index.nearest(ns.boxes[i], static_cast<std::ptrdiff_t>(i), dist);
      if (j >= 0) add_pair(i, static_cast<std::size_t>(j), kReasonNearest, EdgeRelation::none, dist);
    }
  }

  std::sort(
      pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  std::vector<GraphEdge> edges;
  edges.reserve(2 * pairs.size());
  for (std::size_t k = 0; k < pairs.size();) {
    Pair p = pairs[k++];
    while (k < pairs.size() && pairs[k].a == p.a && pairs[k].b == p.b) {
      p.reasons |= pairs[k].reasons;
      if (pairs[k].rel_ab != EdgeRelation::none) p.rel_ab = pairs[k].rel_ab;
      ++k;
    }
    const auto& ca = ns.boxes[static_cast<std::size_t>(p.a)].center;
    const auto& cb = ns.boxes[static_cast<std::size_t>(p.b)].center;
    const auto dz = static_cast<float>(cb.z() - ca.z());
    edges.push_back({p.a, p.b, p.reasons, p.rel_ab, p.distance, dz});
    edges.push_back({p.b, p.a, p.reasons, reverse(p.rel_ab), p.distance, -dz});
  }

  std::vector<GraphNode> nodes;
  nodes.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Object& o = scene.objects[ns.object_of[i]];
    nodes.push_back({ns.object_of[i], o.id, o.category, o.box.center});
  }
  return SceneGraph(std::move(nodes), std::move(edges));
}

namespace {

TargetLinks links_with_index(
    const Scene& scene, const SceneGraph& graph, std::size_t target, const EdgeRuleOptions& opts, SpatialIndex& index) {
  if (target >= scene.objects.size())
    throw Error(ErrorCode::invalid, scene.id, "target", "target index " + std::to_string(target) + " out of range");
  const Object& t = scene.objects[target];
  TargetLinks links;
  links.target = target;
  links.reasons.assign(graph.num_nodes(), 0);
  bool any = false;
  const auto self = graph.node_index(t.id);  // a stationary "target" must not link to itself
  index.for_each_within(t.box, opts.d_thre, self, [&](std::size_t j, double) {
    links.reasons[j] |= kReasonDistance;
    any = true;
  });
  const std::ptrdiff_t sup = supporting_item(scene, target);
  if (sup >= 0) {
    const auto j = graph.node_index(scene.objects[static_cast<std::size_t>(sup)].id);
    if (j >= 0 && j != self) {
      links.reasons[static_cast<std::size_t>(j)] |= kReasonReceptacle;
      any = true;
    }
  }
  // The other direction of clause (2): an item resting on / in the target itself.
  for (std::size_t j = 0; j < graph.num_nodes(); ++j) {
    if (scene.objects[graph.nodes()[j].object].parent == t.id) {
      links.reasons[j] |= kReasonReceptacle;
      any = true;
    }
  }
  if (!any && opts.nearest_fallback) {
    double dist = 0;
    const std::ptrdiff_t j = index.nearest(t.box, self, dist);
    if (j >= 0) links.reasons[static_cast<std::size_t>(j)] |= kReasonNearest;
  }
  return links;
}

std::vector<Box> node_boxes(const Scene& scene, const SceneGraph& graph) {
  std::vector<Box> boxes;
  boxes.reserve(graph.num_nodes());
  for (const GraphNode& nd : graph.nodes()) boxes.push_back(scene.objects[nd.object].box);
  return boxes;
}

// `fn(graph, index)` on the stationary part of `full` (a graph with known movable nodes is read as
// its stationary part) and a spatial index of its boxes: what the ground truth is computed on.
template <class F>
auto on_stationary_index(const Scene& scene, const SceneGraph& full, const EdgeRuleOptions& opts, F&& fn) {
  check_options(opts);
  check_indexed(scene);
  const SceneGraph stationary = full.num_known() ? full.stationary_part() : SceneGraph();
  const SceneGraph& graph = full.num_known() ? stationary : full;
  const std::vector<Box> boxes = node_boxes(scene, graph);
  SpatialIndex index(boxes, opts.metric, opts.d_thre);
  return fn(graph, index);
}

}  // namespace

TargetLinks ground_truth_links(
    const Scene& scene, const SceneGraph& full, std::size_t target, const EdgeRuleOptions& opts) {
  return on_stationary_index(scene, full, opts, [&](const SceneGraph& graph, SpatialIndex& index) {
    return links_with_index(scene, graph, target, opts, index);
  });
}

std::vector<TargetLinks> ground_truth_all(const Scene& scene, const SceneGraph& full, const EdgeRuleOptions& opts) {
  return on_stationary_index(scene, full, opts, [&](const SceneGraph& graph, SpatialIndex& index) {
    std::vector<TargetLinks> out;
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
      if (scene.objects[i].role == Role::movable) out.push_back(links_with_index(scene, graph, i, opts, index));
    return out;
  });
}

SceneGraph build_graph_with_known(const Scene& scene, const EdgeRuleOptions& opts, const Limits& limits) {
  SceneGraph base = build_graph(scene, opts, limits);  // checks the options and the index
  std::vector<std::size_t> known;
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].known && scene.objects[i].role == Role::movable) known.push_back(i);
  if (known.empty()) return base;

  const std::size_t ns = base.num_nodes();
  std::vector<GraphNode> nodes = base.nodes();
  std::vector<GraphEdge> edges = base.edges();
  for (std::size_t k = 0; k < known.size(); ++k) {
    const Object& o = scene.objects[known[k]];
    nodes.push_back({known[k], o.id, o.category, o.box.center, NodeType::known_movable});
  }
  auto center = [&](std::int32_t node) -> const Vec3& { return nodes[static_cast<std::size_t>(node)].center; };
  auto add = [&](std::int32_t a, std::int32_t b, std::uint8_t reasons, EdgeRelation rel_ab, double dist) {
    const auto dz = static_cast<float>(center(b).z() - center(a).z());
    edges.push_back({a, b, reasons, rel_ab, static_cast<float>(dist), dz});
    edges.push_back({b, a, reasons, reverse(rel_ab), static_cast<float>(dist), -dz});
    if (edges.size() > limits.max_edges)
      throw Error(ErrorCode::limit, scene.id, "edges",
          "the graph exceeds the limit of " + std::to_string(limits.max_edges) + " directed edges");
  };

  // Known movable -> stationary: the target rule (ground_truth_links) against the stationary part.
  const std::vector<Box> boxes = node_boxes(scene, base);
  SpatialIndex index(boxes, opts.metric, opts.d_thre);
  for (std::size_t k = 0; k < known.size(); ++k) {
    const std::size_t m = known[k];
    const auto node = static_cast<std::int32_t>(ns + k);
    const TargetLinks links = links_with_index(scene, base, m, opts, index);
    // The relation along the receptacle chain: the link of the chain that rests on the item.
    const std::ptrdiff_t sup = supporting_item(scene, m);
    EdgeRelation sup_rel = EdgeRelation::none;
    if (sup >= 0) {
      std::size_t cur = m;
      while (scene.objects[cur].parent != scene.objects[static_cast<std::size_t>(sup)].id)
        cur = static_cast<std::size_t>(scene.object_index(scene.objects[cur].parent));
      sup_rel = relation_of(scene.objects[cur].relation);
    }
    for (std::size_t j = 0; j < ns; ++j) {
      if (!links.reasons[j]) continue;
      EdgeRelation rel = EdgeRelation::none;
      if (links.reasons[j] & kReasonReceptacle) {
        const Object& item = scene.objects[base.nodes()[j].object];
        if (sup >= 0 && static_cast<std::size_t>(sup) == base.nodes()[j].object)
          rel = sup_rel;
        else if (item.parent == scene.objects[m].id)
          rel = reverse(relation_of(item.relation));  // the item rests on / in the movable object
      }
      add(node, static_cast<std::int32_t>(j), links.reasons[j], rel,
          rule_distance(scene.objects[m].box, boxes[j], opts.metric));
    }
  }
  // Known movable -- known movable: clause (1) and a direct parent (clause (2)); no fallback.
  for (std::size_t a = 0; a < known.size(); ++a) {
    const Object& oa = scene.objects[known[a]];
    for (std::size_t b = a + 1; b < known.size(); ++b) {
      const Object& ob = scene.objects[known[b]];
      const double dist = rule_distance(oa.box, ob.box, opts.metric);
      std::uint8_t reasons = dist < opts.d_thre ? kReasonDistance : kReasonNone;
      EdgeRelation rel = EdgeRelation::none;
      if (oa.parent == ob.id) {
        reasons |= kReasonReceptacle;
        rel = relation_of(oa.relation);
      } else if (ob.parent == oa.id) {
        reasons |= kReasonReceptacle;
        rel = reverse(relation_of(ob.relation));
      }
      if (reasons) add(static_cast<std::int32_t>(ns + a), static_cast<std::int32_t>(ns + b), reasons, rel, dist);
    }
  }
  return SceneGraph(std::move(nodes), std::move(edges));
}

}  // namespace csg
