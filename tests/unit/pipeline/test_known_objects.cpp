// Known movable objects (docs/method.md "Known movable objects"): they join the
// prepared graph as known movable nodes, results rank stationary items only, a model without a
// node-type input scores exactly as without them, and Localizer::update() adds and checks them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "csg/edge_rule.hpp"
#include "csg/error.hpp"
#include "csg/io/scene_json.hpp"
#include "csg/localizer.hpp"
#include "pipeline_fixture.hpp"

using namespace csg;

namespace {

// A scorer of the future kind (reads_known_nodes): 0.9 for a stationary item with a known
// movable neighbour in the graph, 0.1 for the others; one score per stationary node.
class NeighbourScorer final : public ItemScorer {
 public:
  std::string name() const override { return "neighbour"; }
  bool reads_known_nodes() const noexcept override { return true; }
  std::vector<double> score(const Scene&, const SceneGraph& g, const TargetQuery&) const override {
    ++calls;
    std::vector<double> p(g.num_stationary(), 0.1);
    for (const GraphEdge& e : g.edges())
      if (g.nodes()[static_cast<std::size_t>(e.src)].type == NodeType::known_movable &&
          static_cast<std::size_t>(e.dst) < g.num_stationary())
        p[static_cast<std::size_t>(e.dst)] = 0.9;
    return p;
  }
  mutable int calls = 0;
};

// A scorer of today's kind: it sees the stationary part only, and says how many nodes it saw.
class SeenNodesScorer final : public ItemScorer {
 public:
  std::string name() const override { return "seen"; }
  std::vector<double> score(const Scene&, const SceneGraph& g, const TargetQuery&) const override {
    seen_known = g.num_known();
    return std::vector<double>(g.num_nodes(), 0.5);  // would be the wrong count with known nodes
  }
  mutable std::size_t seen_known = 99;
};

TargetQuery query(const std::string& c) {
  TargetQuery t;
  t.request = t.category = c;
  return t;
}

Scene apartment() { return io::load_scene(std::string(CSG_SOURCE_DIR) + "/data/scenes/apartment.json"); }

bool shipped_model_present() {
  return std::filesystem::exists(std::string(CSG_SOURCE_DIR) + "/data/models/csg-tl.csgm");
}

// What the robot saw: a cup on the apartment's dining table (a point detection, no id).
Observations cup_on_the_dining_table(const Localizer& loc) {
  Observations seen;
  Object cup;
  cup.category = "Cup";
  cup.role = Role::movable;
  cup.position = loc.scene().scene->get_object("dining_table_1").box.center + Vec3(0, 0, 0.45);
  seen.objects.push_back(cup);
  return seen;
}

Localizer shipped_localizer() {
  LocalizerFiles files = LocalizerFiles::in_share(std::string(CSG_SOURCE_DIR) + "/data");
  files.wordnet.clear();  // the test must not depend on an installed WordNet
  return Localizer::load(files);
}

}  // namespace

TEST(KnownObjects, PreparedGraphHasThemAndResultsNeverDo) {
  Scene s = test::tiny_scene();
  mark_known(s, {"remote"});
  auto scorer = std::make_shared<NeighbourScorer>();
  Localizer loc(scorer);
  loc.prepare(s);
  const SceneGraph& g = loc.scene().graph;
  ASSERT_EQ(g.num_stationary(), 2u);
  ASSERT_EQ(g.num_known(), 1u);
  EXPECT_EQ(g.nodes()[2].id, "remote");
  EXPECT_EQ(g.nodes()[2].type, NodeType::known_movable);
  EXPECT_EQ(loc.scene().stationary.num_nodes(), 2u);
  const LocalizeResult r = loc.localize(query("mug"), Vec2(2.0, 1.5));
  ASSERT_EQ(r.items.size(), 2u);  // counter and sofa; never the remote
  for (const ScoredItem& it : r.items) {
    EXPECT_LT(it.node, g.num_stationary());
    EXPECT_NE(it.id, "remote");
  }
  // The remote (on the sofa) is evidence for the sofa, through the graph.
  EXPECT_EQ(r.items.front().id, "sofa");
  EXPECT_DOUBLE_EQ(r.items.front().likelihood, 0.9);
  const auto j = to_json(r, loc.scene(), loc.options());
  for (const auto& item : j["items"]) EXPECT_NE(item["id"], "remote");
  // The one-shot pipeline agrees.
  const PreparedScene ps = PreparedScene::make(s, loc.options());
  EXPECT_EQ(
      to_json(localize(ps, *scorer, query("mug"), Vec2(2.0, 1.5), loc.options()), ps, loc.options()).dump(), j.dump());
}

TEST(KnownObjects, TodaysScorersSeeTheStationaryPart) {
  Scene s = test::tiny_scene();
  mark_known(s, {}, /*all=*/true);
  auto scorer = std::make_shared<SeenNodesScorer>();
  const PreparedScene ps = PreparedScene::make(s, LocalizeOptions{});
  ASSERT_EQ(ps.graph.num_known(), 2u);
  EXPECT_EQ(&ps.scoring_graph(*scorer), &ps.stationary);
  const LocalizeResult r = localize(ps, *scorer, query("mug"), std::nullopt, LocalizeOptions{});
  EXPECT_EQ(scorer->seen_known, 0u);
  EXPECT_EQ(r.items.size(), 2u);
  Localizer loc(scorer);
  loc.prepare(s);
  scorer->seen_known = 99;
  EXPECT_EQ(loc.localize(query("mug")).items.size(), 2u);
  EXPECT_EQ(scorer->seen_known, 0u);
}

// A model without the node-type input (the shipped paper preset): known objects leave every
// score as it is, bit for bit, whether marked in the scene or added by update().
TEST(KnownObjects, ModelWithoutNodeTypesScoresEqualWithAndWithoutKnownObjects) {
  const std::string paper = std::string(CSG_SOURCE_DIR) + "/data/models/csg-tl-paper.csgm";
  if (!shipped_model_present() || !std::filesystem::exists(paper)) GTEST_SKIP() << "no shipped model";
  LocalizerFiles files = LocalizerFiles::in_share(std::string(CSG_SOURCE_DIR) + "/data");
  files.wordnet.clear();
  files.model = paper;
  Localizer loc = Localizer::load(files);
  EXPECT_FALSE(loc.scorer().reads_known_nodes());
  const Scene plain = apartment();
  Scene known = plain;
  mark_known(known, {}, /*all=*/true);
  Localizer a = loc.fork(), b = loc.fork();
  a.prepare(plain);
  b.prepare(known);
  ASSERT_EQ(a.scene().graph.num_known(), 0u);
  ASSERT_GT(b.scene().graph.num_known(), 10u);
  ASSERT_EQ(a.scene().graph.num_stationary(), b.scene().graph.num_stationary());
  for (const char* request : {"mug", "remote control", "towel", "book", "apple"}) {
    const TargetQuery q = loc.resolve(request);
    const auto pa = a.likelihoods(q);
    const std::vector<double> va(pa.begin(), pa.end());
    const auto pb = b.likelihoods(q);
    ASSERT_EQ(va.size(), pb.size());
    for (std::size_t i = 0; i < va.size(); ++i) EXPECT_EQ(va[i], pb[i]) << request << " item " << i;
    // The scorer called directly with the whole graph takes its stationary part too.
    const auto direct = loc.scorer().score(*b.scene().scene, b.scene().graph, q);
    ASSERT_EQ(direct.size(), va.size());
    for (std::size_t i = 0; i < va.size(); ++i) EXPECT_EQ(va[i], direct[i]) << request << " item " << i;
    const LocalizeResult ra = a.localize(q), rb = b.localize(q);
    EXPECT_EQ(to_json(ra, a.scene(), a.options()).dump(), to_json(rb, b.scene(), b.options()).dump()) << request;
  }
  // update(): a cup seen on the dining table joins the graph; the likelihoods stay, unscored.
  const TargetQuery mug = loc.resolve("mug");
  const auto before = a.likelihoods(mug);
  const std::vector<double> vb(before.begin(), before.end());
  const std::size_t calls = a.scorer_calls();
  const std::uint64_t version = a.scene_version();
  a.update(cup_on_the_dining_table(a));
  EXPECT_EQ(a.scene().graph.num_known(), 1u);
  EXPECT_EQ(a.scene_version(), version);
  const auto after = a.likelihoods(mug);
  EXPECT_EQ(a.scorer_calls(), calls);
  ASSERT_EQ(after.size(), vb.size());
  for (std::size_t i = 0; i < vb.size(); ++i) EXPECT_EQ(vb[i], after[i]) << i;
}

// The shipped model reads known nodes: a seen object is a new scene state, the target is scored
// again on the grown graph (one score per stationary item, the same as scoring that graph
// directly), and the scores change.
TEST(KnownObjects, ShippedModelRescoresWithWhatWasSeen) {
  if (!shipped_model_present()) GTEST_SKIP() << "no shipped model";
  Localizer loc = shipped_localizer();
  ASSERT_TRUE(loc.scorer().reads_known_nodes());
  Localizer a = loc.fork();
  a.prepare(apartment());
  const TargetQuery mug = loc.resolve("mug");
  const auto before = a.likelihoods(mug);
  const std::vector<double> vb(before.begin(), before.end());
  const std::size_t calls = a.scorer_calls();
  const std::uint64_t version = a.scene_version();
  a.update(cup_on_the_dining_table(a));
  EXPECT_EQ(a.scene().graph.num_known(), 1u);
  EXPECT_GT(a.scene_version(), version);
  const auto after = a.likelihoods(mug);
  EXPECT_EQ(a.scorer_calls(), calls + 1);
  ASSERT_EQ(after.size(), vb.size());
  ASSERT_EQ(after.size(), a.scene().graph.num_stationary());
  const auto direct = loc.scorer().score(*a.scene().scene, a.scene().graph, mug);
  bool changed = false;
  for (std::size_t i = 0; i < vb.size(); ++i) {
    EXPECT_EQ(after[i], direct[i]) << i;
    changed = changed || after[i] != vb[i];
  }
  EXPECT_TRUE(changed);
}

TEST(KnownObjects, UpdateAddsSeenObjectsAsKnownNodes) {
  auto scorer = std::make_shared<NeighbourScorer>();
  Localizer loc(scorer);
  loc.prepare(test::tiny_scene());
  const std::uint64_t v0 = loc.scene_version();
  EXPECT_EQ(loc.scene().graph.num_known(), 0u);
  EXPECT_EQ(loc.localize(query("mug"), Vec2(2.0, 1.5)).items.front().likelihood, 0.1);
  Observations seen;
  Object cup = test::make_object("", "Cup", Role::movable, Vec3(0.5, 1.2, 0.95), Vec3::Zero());  // no id, a point
  cup.box.center = Vec3::Zero();  // a point detection: the box is put at the position
  seen.objects.push_back(cup);
  seen.objects.push_back(test::make_object("mug", "Mug", Role::movable, Vec3(0.5, 1.5, 0.95)));  // in the scene
  loc.update(seen);
  const Scene& s = *loc.scene().scene;
  ASSERT_TRUE(s.has_object("Cup#seen1"));
  EXPECT_TRUE(s.get_object("Cup#seen1").known);
  EXPECT_EQ(s.get_object("Cup#seen1").box.center, Vec3(0.5, 1.2, 0.95));
  EXPECT_TRUE(s.get_object("mug").known);  // the scene's own mug, now known
  EXPECT_FALSE(s.get_object("remote").known);
  const SceneGraph& g = loc.scene().graph;
  EXPECT_EQ(g.num_stationary(), 2u);
  EXPECT_EQ(g.num_known(), 2u);
  EXPECT_TRUE(g.has_node("Cup#seen1"));
  EXPECT_TRUE(g.has_node("mug"));
  // This scorer reads the known nodes: a new scene state, scored again; the counter now leads.
  EXPECT_GT(loc.scene_version(), v0);
  const int calls = scorer->calls;
  const LocalizeResult r = loc.localize(query("mug"), Vec2(2.0, 1.5));
  EXPECT_EQ(scorer->calls, calls + 1);
  ASSERT_EQ(r.items.size(), 2u);
  EXPECT_EQ(r.items.front().id, "counter");
  EXPECT_DOUBLE_EQ(r.items.front().likelihood, 0.9);
  // Seen again: the mug is known already; an object without an id cannot be recognised, so the
  // cup is a new one.
  loc.update(seen);
  EXPECT_EQ(loc.scene().graph.num_known(), 3u);
  EXPECT_TRUE(loc.scene().scene->has_object("Cup#seen2"));
}

TEST(KnownObjects, UpdateRejectsBadObservationsNamingTheField) {
  Localizer loc(std::make_shared<NeighbourScorer>());
  loc.prepare(test::tiny_scene());
  const double nan = std::nan("");
  struct Case {
    Object o;
    std::string field, words;
  };
  std::vector<Case> cases;
  cases.push_back(
      {test::make_object("c1", "", Role::movable, {1, 1, 1}), "observations.objects[1].category", "category"});
  cases.push_back(
      {test::make_object("c2", "Cup", Role::movable, {nan, 1, 1}), "observations.objects[1].position", "NaN"});
  Object inf_box = test::make_object("c3", "Cup", Role::movable, {1, 1, 1});
  inf_box.box.center.y() = INFINITY;
  cases.push_back({inf_box, "observations.objects[1].box.center", "NaN or infinite"});
  Object neg = test::make_object("c4", "Cup", Role::movable, {1, 1, 1});
  neg.box.size.x() = -1;
  cases.push_back({neg, "observations.objects[1].box.size", ">= 0"});
  cases.push_back(
      {test::make_object("", "Table", Role::stationary, {1, 1, 0.4}), "observations.objects[1].id", "needs an id"});
  Object rel = test::make_object("c5", "Cup", Role::movable, {1, 1, 1});
  rel.relation = Relation::on;
  cases.push_back({rel, "observations.objects[1].relation", "relation"});
  for (const Case& c : cases) {
    Observations bad;
    bad.objects.push_back(test::make_object("fine", "Cup", Role::movable, {1, 1, 1}));
    bad.objects.push_back(c.o);
    try {
      loc.update(bad);
      ADD_FAILURE() << "accepted a bad observation at " << c.field;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::invalid) << e.what();
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.words), std::string::npos) << e.what();
    }
    // Checked before anything changes: the good first object was not added either.
    EXPECT_FALSE(loc.scene().scene->has_object("fine")) << c.field;
    EXPECT_EQ(loc.scene().graph.num_known(), 0u) << c.field;
  }
}
