// Eq. 1 pair counts and knowledge-base coverage, checked against a brute-force Eq. 1 written
// out in the test (center-3d metric, strict d < d_thre, receptacle both ways, nearest fallback).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "csg/text/coverage.hpp"

namespace {

using namespace csg;
using Key = std::pair<std::string, std::string>;

Key key(std::string a, std::string b) {
  if (b < a) std::swap(a, b);
  return {a, b};
}

// Raw spellings -> the normalised names, written by hand (independent of normalize_name).
const std::map<std::string, std::string> kNorm = {{"CounterTop", "counter top"}, {"counter_top", "counter top"},
    {"KitchenCounter", "kitchen counter"}, {"Cabinet", "cabinet"}, {"Fridge", "fridge"}, {"SinkBasin", "sink basin"},
    {"Apple", "apple"}, {"Mug", "mug"}, {"Bowl", "bowl"}, {"CellPhone", "cell phone"}};
const std::vector<std::string> kStationary = {
    "CounterTop", "counter_top", "KitchenCounter", "Cabinet", "Fridge", "SinkBasin"};
const std::vector<std::string> kMovable = {"Apple", "Mug", "Bowl", "CellPhone"};

Object make(const std::string& id, const std::string& cat, Role role, Vec3 c) {
  Object o;
  o.id = id;
  o.category = cat;
  o.role = role;
  o.box = Box{c, Vec3(0.3, 0.3, 0.3)};
  o.position = c;
  return o;
}

/// A random kitchen: stationary items spread over 8 x 8 x 2 m, movable objects either free or
/// resting on a stationary item (or, sometimes, in a movable bowl that rests on one).
Scene random_scene(unsigned seed, int n_stat, int n_mov) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(0.0, 8.0), z(0.0, 2.0);
  std::uniform_int_distribution<int> coin(0, 2);
  Scene s;
  s.id = "rand" + std::to_string(seed);
  for (int i = 0; i < n_stat; ++i)
    s.objects.push_back(make("s" + std::to_string(i), kStationary[static_cast<std::size_t>(i) % kStationary.size()],
        Role::stationary, Vec3(xy(rng), xy(rng), z(rng))));
  for (int i = 0; i < n_mov; ++i) {
    Object o = make("m" + std::to_string(i), kMovable[static_cast<std::size_t>(i) % kMovable.size()], Role::movable,
        Vec3(xy(rng), xy(rng), z(rng)));
    const int c = coin(rng);
    if (c == 1) {
      o.parent = "s" + std::to_string(std::uniform_int_distribution<int>(0, n_stat - 1)(rng));
      o.relation = Relation::on;
    } else if (c == 2 && i > 0 && s.objects.back().role == Role::movable) {
      o.parent = s.objects.back().id;  // in the previous movable object
      o.relation = Relation::in;
    }
    s.objects.push_back(o);
  }
  s.reindex();
  return s;
}

double dist(const Object& a, const Object& b) { return (a.box.center - b.box.center).norm(); }

/// Brute-force Eq. 1 over one scene: S–S edges and target links as (object, object) index pairs.
void brute_eq1(const Scene& s, double d, std::vector<std::pair<std::size_t, std::size_t>>& ss,
    std::vector<std::pair<std::size_t, std::size_t>>& links) {
  const std::size_t n = s.objects.size();
  auto index_of = [&](const std::string& id) -> std::ptrdiff_t {
    for (std::size_t i = 0; i < n; ++i)
      if (s.objects[i].id == id) return static_cast<std::ptrdiff_t>(i);
    return -1;
  };
  auto support = [&](std::size_t i) -> std::ptrdiff_t {  // first stationary ancestor
    std::ptrdiff_t p = index_of(s.objects[i].parent);
    while (p >= 0 && s.objects[static_cast<std::size_t>(p)].role != Role::stationary)
      p = index_of(s.objects[static_cast<std::size_t>(p)].parent);
    return p;
  };
  std::vector<std::size_t> stat;
  for (std::size_t i = 0; i < n; ++i)
    if (s.objects[i].role == Role::stationary) stat.push_back(i);
  auto nearest = [&](std::size_t i) {
    std::ptrdiff_t best = -1;
    double bd = 1e300;
    for (std::size_t j : stat)
      if (j != i && dist(s.objects[i], s.objects[j]) < bd) {
        bd = dist(s.objects[i], s.objects[j]);
        best = static_cast<std::ptrdiff_t>(j);
      }
    return best;
  };
  auto related = [&](std::size_t i, std::size_t j) {
    return dist(s.objects[i], s.objects[j]) < d || support(i) == static_cast<std::ptrdiff_t>(j) ||
           support(j) == static_cast<std::ptrdiff_t>(i);
  };
  std::set<std::pair<std::size_t, std::size_t>> edges;
  for (std::size_t i : stat) {
    bool any = false;
    for (std::size_t j : stat)
      if (j != i && related(i, j)) {
        any = true;
        edges.insert({std::min(i, j), std::max(i, j)});
      }
    if (!any) {
      const auto j = static_cast<std::size_t>(nearest(i));
      edges.insert({std::min(i, j), std::max(i, j)});
    }
  }
  ss.assign(edges.begin(), edges.end());
  links.clear();
  for (std::size_t t = 0; t < n; ++t) {
    if (s.objects[t].role != Role::movable) continue;
    bool any = false;
    for (std::size_t j : stat)
      if (related(t, j)) {
        any = true;
        links.emplace_back(t, j);
      }
    if (!any) links.emplace_back(t, static_cast<std::size_t>(nearest(t)));
  }
}

std::string norm(const Scene& s, std::size_t i) { return kNorm.at(s.objects[i].category); }

TEST(PairCount, HandWorkedScene) {
  // A table and a chair 3 m apart (each other's nearest item) and an apple on the table: the
  // chair–table edge comes from clause 3, the apple–table link from clause 2.
  Scene s;
  s.id = "hand";
  s.objects = {make("t", "DiningTable", Role::stationary, Vec3(0, 0, 0.4)),
      make("c", "Chair", Role::stationary, Vec3(3, 0, 0.4)), make("a", "Apple", Role::movable, Vec3(0.1, 0, 0.9))};
  s.objects[2].parent = "t";
  s.objects[2].relation = Relation::on;
  s.reindex();
  const auto r = text::count_pairs(std::span<const Scene>(&s, 1));
  ASSERT_EQ(r.size(), 2u);
  // Equal counts: ordered by name, "apple" < "chair".
  EXPECT_EQ(r[0].a, "apple");
  EXPECT_EQ(r[0].b, "dining table");
  EXPECT_EQ(r[0].count, 1u);
  EXPECT_EQ(r[0].target, 1u);
  EXPECT_EQ(r[1].a, "chair");
  EXPECT_EQ(r[1].b, "dining table");
  EXPECT_EQ(r[1].stationary, 1u);
  EXPECT_EQ(r[1].target, 0u);
}

TEST(PairCount, MatchesBruteForce) {
  std::vector<Scene> scenes;
  for (unsigned seed = 1; seed <= 6; ++seed) scenes.push_back(random_scene(seed, 25, 20));
  std::map<Key, std::size_t> want_ss, want_t;
  for (const Scene& s : scenes) {
    std::vector<std::pair<std::size_t, std::size_t>> ss, links;
    brute_eq1(s, 1.0, ss, links);
    for (auto [i, j] : ss) ++want_ss[key(norm(s, i), norm(s, j))];
    for (auto [t, j] : links) ++want_t[key(norm(s, t), norm(s, j))];
  }
  const auto got = text::count_pairs(scenes);
  std::set<Key> all;
  for (const auto& [k, n] : want_ss) all.insert(k);
  for (const auto& [k, n] : want_t) all.insert(k);
  ASSERT_EQ(got.size(), all.size());
  std::size_t sum = 0;
  for (const auto& p : got) {
    EXPECT_LE(p.a, p.b);
    const Key k{p.a, p.b};
    EXPECT_EQ(p.stationary, want_ss.count(k) ? want_ss[k] : 0u) << p.a << " | " << p.b;
    EXPECT_EQ(p.target, want_t.count(k) ? want_t[k] : 0u) << p.a << " | " << p.b;
    EXPECT_EQ(p.count, p.stationary + p.target);
    sum += p.count;
  }
  EXPECT_GT(sum, 100u);  // the scene really exercises all three clauses
  for (std::size_t i = 1; i < got.size(); ++i) {
    const auto& x = got[i - 1];
    const auto& y = got[i];
    EXPECT_TRUE(x.count > y.count || (x.count == y.count && std::tie(x.a, x.b) < std::tie(y.a, y.b))) << i;
  }
  // "CounterTop" and "counter_top" are one category.
  for (const auto& p : got) EXPECT_TRUE(p.a != "counter_top" && p.b != "counter_top");
}

TEST(PairCount, MergeEqualsOneCounter) {
  const Scene a = random_scene(11, 20, 10), b = random_scene(12, 15, 12);
  text::PairCounter one, x, y;
  one.add(a);
  one.add(b);
  y.add(b);  // the other order
  x.add(a);
  y.merge(x);
  const auto r1 = one.result(), r2 = y.result();
  ASSERT_EQ(r1.size(), r2.size());
  for (std::size_t i = 0; i < r1.size(); ++i) {
    EXPECT_EQ(r1[i].a, r2[i].a);
    EXPECT_EQ(r1[i].b, r2[i].b);
    EXPECT_EQ(r1[i].count, r2[i].count);
  }
  EXPECT_EQ(y.scenes(), 2u);
}

TEST(PairCount, DistanceThresholdIsUsed) {
  const Scene s = random_scene(5, 25, 15);
  std::vector<std::pair<std::size_t, std::size_t>> ss, links;
  brute_eq1(s, 2.5, ss, links);
  EdgeRuleOptions o;
  o.d_thre = 2.5;
  std::size_t total = 0;
  for (const auto& p : text::count_pairs(std::span<const Scene>(&s, 1), o)) total += p.count;
  EXPECT_EQ(total, ss.size() + links.size());
}

constexpr const char* kKb = R"({
  "format": "csg-knowledge", "version": 1,
  "categories": {
    "counter top": {"aliases": ["kitchen counter"], "location": "Kitchens.", "usage": "Preparing food."},
    "cabinet": {"location": "Kitchens, on walls.", "usage": "Storage."},
    "fridge": {"location": "Kitchens.", "usage": "Keeps food cold."},
    "apple": {"location": "Kitchens, in bowls.", "usage": "Eaten."},
    "mug": {"location": "Kitchens, on counters.", "usage": "Drinking."}
  },
  "pairs": [
    {"a": "apple", "b": "counter top", "geometric": "On it.", "functional": "Cut on it."},
    {"a": "cabinet", "b": "kitchen counter", "geometric": "Above and below it.", "functional": "Storage by the work surface."},
    {"a": "cabinet", "b": "cabinet", "geometric": "Side by side.", "functional": "Together they store things."},
    {"a": "mug", "b": "cabinet", "geometric": "Inside it.", "functional": "Stored in it."}
  ]
})";

TEST(Coverage, MatchesBruteForce) {
  const text::KnowledgeBase kb = text::KnowledgeBase::parse(kKb, "kb.json");
  // The knowledge base as the test sees it: names after alias resolution.
  const std::map<std::string, std::string> resolve = {{"counter top", "counter top"},
      {"kitchen counter", "counter top"}, {"cabinet", "cabinet"}, {"fridge", "fridge"}, {"apple", "apple"},
      {"mug", "mug"}};
  const std::set<Key> kb_pairs = {
      key("apple", "counter top"), key("cabinet", "counter top"), key("cabinet", "cabinet"), key("cabinet", "mug")};
  auto canon = [&](const std::string& n) { return resolve.count(n) ? resolve.at(n) : n; };

  std::vector<Scene> scenes;
  for (unsigned seed = 21; seed <= 25; ++seed) scenes.push_back(random_scene(seed, 24, 18));
  std::size_t nodes = 0, nodes_cov = 0, targets = 0, targets_cov = 0, edges = 0, edges_cov = 0, links_n = 0,
              links_cov = 0;
  std::map<std::string, std::size_t> missing_cats;
  std::map<Key, std::size_t> missing_pairs;
  std::set<std::string> node_cats, target_cats;
  std::set<Key> edge_pairs, link_pairs;
  for (const Scene& s : scenes) {
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const bool known = resolve.count(norm(s, i)) > 0;
      if (s.objects[i].role == Role::movable) {
        ++targets;
        targets_cov += known;
        target_cats.insert(canon(norm(s, i)));
      } else {
        ++nodes;
        nodes_cov += known;
        node_cats.insert(canon(norm(s, i)));
      }
      if (!known) ++missing_cats[norm(s, i)];
    }
    std::vector<std::pair<std::size_t, std::size_t>> ss, links;
    brute_eq1(s, 1.0, ss, links);
    for (auto [i, j] : ss) {
      const Key k = key(canon(norm(s, i)), canon(norm(s, j)));
      ++edges;
      edge_pairs.insert(k);
      if (kb_pairs.count(k))
        ++edges_cov;
      else
        ++missing_pairs[k];
    }
    for (auto [t, j] : links) {
      const Key k = key(canon(norm(s, t)), canon(norm(s, j)));
      ++links_n;
      link_pairs.insert(k);
      if (kb_pairs.count(k))
        ++links_cov;
      else
        ++missing_pairs[k];
    }
  }
  const text::CoverageReport r = text::coverage(scenes, kb);
  EXPECT_EQ(r.scenes, scenes.size());
  EXPECT_EQ(r.nodes.total, nodes);
  EXPECT_EQ(r.nodes.covered, nodes_cov);
  EXPECT_EQ(r.targets.total, targets);
  EXPECT_EQ(r.targets.covered, targets_cov);
  EXPECT_EQ(r.edges.total, edges);
  EXPECT_EQ(r.edges.covered, edges_cov);
  EXPECT_EQ(r.links.total, links_n);
  EXPECT_EQ(r.links.covered, links_cov);
  EXPECT_GT(edges_cov, 0u);
  EXPECT_LT(edges_cov, edges);
  EXPECT_NEAR(r.nodes.percent(), 100.0 * static_cast<double>(nodes_cov) / static_cast<double>(nodes), 1e-9);
  // Distinct categories: "counter top" and its alias "kitchen counter" are one category.
  EXPECT_EQ(r.node_categories.total, node_cats.size());
  EXPECT_EQ(r.node_categories.total, 4u);  // counter top, cabinet, fridge, sink basin
  EXPECT_EQ(r.node_categories.covered, 3u);
  EXPECT_EQ(r.target_categories.total, target_cats.size());
  EXPECT_EQ(r.edge_pairs.total, edge_pairs.size());
  EXPECT_EQ(r.link_pairs.total, link_pairs.size());

  ASSERT_EQ(r.missing_categories.size(), missing_cats.size());
  for (const auto& m : r.missing_categories) {
    EXPECT_TRUE(m.b.empty());
    EXPECT_EQ(m.count, missing_cats.at(m.a)) << m.a;
  }
  ASSERT_EQ(r.missing_pairs.size(), missing_pairs.size());
  for (std::size_t i = 0; i < r.missing_pairs.size(); ++i) {
    const auto& m = r.missing_pairs[i];
    EXPECT_EQ(m.count, missing_pairs.at({m.a, m.b})) << m.a << " | " << m.b;
    if (i > 0) {
      EXPECT_GE(r.missing_pairs[i - 1].count, m.count);
    }
  }
}

TEST(Coverage, EmptyIsFull) {
  const text::KnowledgeBase kb = text::KnowledgeBase::parse(kKb, "kb.json");
  const text::CoverageReport r = text::coverage(std::span<const Scene>(), kb);
  EXPECT_EQ(r.nodes.total, 0u);
  EXPECT_DOUBLE_EQ(r.nodes.percent(), 100.0);
  EXPECT_TRUE(r.missing_pairs.empty());
}

TEST(Coverage, NormalizedPair) {
  EXPECT_EQ(
      text::normalized_pair("TVStand", "CounterTop"), (std::pair<std::string, std::string>("counter top", "tv stand")));
}

}  // namespace
