#include "csg/text/coverage.hpp"

#include <algorithm>

#include "csg/graph.hpp"
#include "csg/text/tokenize.hpp"

namespace csg::text {

std::pair<std::string, std::string> normalized_pair(std::string_view x, std::string_view y) {
  std::string a = normalize_name(x), b = normalize_name(y);
  if (b < a) std::swap(a, b);
  return {std::move(a), std::move(b)};
}

namespace {

using PairKey = std::pair<std::string, std::string>;

PairKey ordered(std::string a, std::string b) {
  if (b < a) std::swap(a, b);
  return {std::move(a), std::move(b)};
}

/// Calls edge(i, j) for every undirected S–S edge (node indices) and link(t, i) for every
/// ground-truth link (object index, node index) of one scene.
template <class EdgeFn, class LinkFn>
void for_each_eq1_pair(
    const Scene& scene, const EdgeRuleOptions& opts, const Limits& limits, EdgeFn&& edge, LinkFn&& link) {
  const SceneGraph g = build_graph(scene, opts, limits);
  for (const GraphEdge& e : g.edges())
    if (e.src < e.dst) edge(static_cast<std::size_t>(e.src), static_cast<std::size_t>(e.dst), g);
  for (const TargetLinks& tl : ground_truth_all(scene, g, opts))
    for (std::size_t i = 0; i < tl.reasons.size(); ++i)
      if (tl.reasons[i] != 0) link(tl.target, i, g);
}

/// Normalised category of every object of the scene (tokenising once per object, not per edge).
std::vector<std::string> normalized_categories(const Scene& scene) {
  std::vector<std::string> out;
  out.reserve(scene.objects.size());
  for (const Object& o : scene.objects) out.push_back(normalize_name(o.category));
  return out;
}

std::vector<Missing> sorted_missing(std::vector<Missing> v) {
  std::sort(v.begin(), v.end(), [](const Missing& x, const Missing& y) {
    if (x.count != y.count) return x.count > y.count;
    if (x.a != y.a) return x.a < y.a;
    return x.b < y.b;
  });
  return v;
}

}  // namespace

// --- PairCounter ---------------------------------------------------------------------------------

PairCounter::PairCounter(EdgeRuleOptions opts, Limits limits) : opts_(opts), limits_(std::move(limits)) {}

void PairCounter::add(const Scene& scene) {
  const std::vector<std::string> cat = normalized_categories(scene);
  auto bump = [&](std::size_t obj_a, std::size_t obj_b, bool stationary) {
    PairKey k = ordered(cat[obj_a], cat[obj_b]);
    auto it = counts_.find(k);
    if (it == counts_.end()) it = counts_.emplace(k, PairCount{k.first, k.second, 0, 0, 0}).first;
    ++it->second.count;
    ++(stationary ? it->second.stationary : it->second.target);
  };
  for_each_eq1_pair(
      scene, opts_, limits_,
      [&](std::size_t i, std::size_t j, const SceneGraph& g) { bump(g.nodes()[i].object, g.nodes()[j].object, true); },
      [&](std::size_t t, std::size_t i, const SceneGraph& g) { bump(t, g.nodes()[i].object, false); });
  ++scenes_;
}

void PairCounter::merge(const PairCounter& other) {
  for (const auto& [k, c] : other.counts_) {
    auto [it, inserted] = counts_.emplace(k, c);
    if (!inserted) {
      it->second.count += c.count;
      it->second.stationary += c.stationary;
      it->second.target += c.target;
    }
  }
  scenes_ += other.scenes_;
}

std::vector<PairCount> PairCounter::result() const {
  std::vector<PairCount> out;
  out.reserve(counts_.size());
  for (const auto& [k, c] : counts_) out.push_back(c);  // map order = (a, b) ascending
  std::stable_sort(out.begin(), out.end(), [](const PairCount& x, const PairCount& y) { return x.count > y.count; });
  return out;
}

std::vector<PairCount> count_pairs(std::span<const Scene> scenes, const EdgeRuleOptions& opts, const Limits& limits) {
  PairCounter c(opts, limits);
  for (const Scene& s : scenes) c.add(s);
  return c.result();
}

// --- CoverageCounter -----------------------------------------------------------------------------

CoverageCounter::CoverageCounter(const KnowledgeBase& kb, EdgeRuleOptions opts, Limits limits)
    : kb_(&kb), opts_(opts), limits_(std::move(limits)) {}

void CoverageCounter::add(const Scene& scene) {
  // A known category is keyed by its knowledge-base key, so aliases of one category count once.
  std::vector<std::string> key = normalized_categories(scene);
  std::vector<char> known(key.size(), 0);
  for (std::size_t i = 0; i < key.size(); ++i) {
    if (auto k = kb_->resolve(key[i])) {
      key[i] = std::move(*k);
      known[i] = 1;
    }
  }
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const bool movable = scene.objects[i].role == Role::movable;
    Share& s = movable ? r_.targets : r_.nodes;
    ++s.total;
    if (known[i]) ++s.covered;
    ++(movable ? target_cats_ : node_cats_)[key[i]];
  }
  auto tally = [&](std::size_t obj_a, std::size_t obj_b, Share& share, std::map<PairKey, std::size_t>& pairs) {
    ++share.total;
    if (known[obj_a] && known[obj_b] && kb_->find_pair(key[obj_a], key[obj_b]) != nullptr) ++share.covered;
    ++pairs[ordered(key[obj_a], key[obj_b])];
  };
  for_each_eq1_pair(
      scene, opts_, limits_,
      [&](std::size_t i, std::size_t j, const SceneGraph& g) {
        tally(g.nodes()[i].object, g.nodes()[j].object, r_.edges, edge_pairs_);
      },
      [&](std::size_t t, std::size_t i, const SceneGraph& g) { tally(t, g.nodes()[i].object, r_.links, link_pairs_); });
  ++r_.scenes;
}

void CoverageCounter::merge(const CoverageCounter& other) {
  auto add_share = [](Share& x, const Share& y) {
    x.covered += y.covered;
    x.total += y.total;
  };
  add_share(r_.nodes, other.r_.nodes);
  add_share(r_.targets, other.r_.targets);
  add_share(r_.edges, other.r_.edges);
  add_share(r_.links, other.r_.links);
  r_.scenes += other.r_.scenes;
  for (const auto& [k, n] : other.node_cats_) node_cats_[k] += n;
  for (const auto& [k, n] : other.target_cats_) target_cats_[k] += n;
  for (const auto& [k, n] : other.edge_pairs_) edge_pairs_[k] += n;
  for (const auto& [k, n] : other.link_pairs_) link_pairs_[k] += n;
}

CoverageReport CoverageCounter::report() const {
  CoverageReport r = r_;
  std::map<std::string, std::size_t> missing_cats;
  auto cats = [&](const std::map<std::string, std::size_t>& m, Share& share) {
    for (const auto& [k, n] : m) {
      ++share.total;
      if (kb_->has_category(k)) {
        ++share.covered;
      } else {
        missing_cats[k] += n;
      }
    }
  };
  cats(node_cats_, r.node_categories);
  cats(target_cats_, r.target_categories);
  std::map<PairKey, std::size_t> missing_pairs;
  auto pairs = [&](const std::map<PairKey, std::size_t>& m, Share& share) {
    for (const auto& [k, n] : m) {
      ++share.total;
      if (kb_->find_pair(k.first, k.second) != nullptr) {
        ++share.covered;
      } else {
        missing_pairs[k] += n;
      }
    }
  };
  pairs(edge_pairs_, r.edge_pairs);
  pairs(link_pairs_, r.link_pairs);
  std::vector<Missing> mc, mp;
  for (const auto& [k, n] : missing_cats) mc.push_back({k, {}, n});
  for (const auto& [k, n] : missing_pairs) mp.push_back({k.first, k.second, n});
  r.missing_categories = sorted_missing(std::move(mc));
  r.missing_pairs = sorted_missing(std::move(mp));
  return r;
}

CoverageReport coverage(
    std::span<const Scene> scenes, const KnowledgeBase& kb, const EdgeRuleOptions& opts, const Limits& limits) {
  CoverageCounter c(kb, opts, limits);
  for (const Scene& s : scenes) c.add(s);
  return c.report();
}

}  // namespace csg::text
