// evaluate_links(): groups, "all", scorers whose metrics are known in advance (an oracle and a
// constant), determinism across thread counts, and the errors it raises for bad scorers / cases.
#include <gtest/gtest.h>

#include <mutex>

#include "csg/edge_rule.hpp"
#include "csg/error.hpp"
#include "csg/eval/links.hpp"
#include "csg/eval/statistical.hpp"
#include "csg/io/load.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg;
using namespace csg::eval;
using csg::test::catch_error;

Object item(const std::string& id, const std::string& cat, Vec3 c, Role role = Role::stationary,
    const std::string& parent = {}) {
  Object o;
  o.id = id;
  o.category = cat;
  o.role = role;
  o.box = Box{c, Vec3(0.4, 0.4, 0.4)};
  o.position = c;
  if (!parent.empty()) {
    o.parent = parent;
    o.relation = Relation::on;
  }
  return o;
}

Room room(const std::string& id, const std::string& type, double x0) {
  Room r;
  r.id = id;
  r.type = type;
  r.polygon = Polygon{Vec2(x0, -5), Vec2(x0 + 10, -5), Vec2(x0 + 10, 5), Vec2(x0, 5)};
  return r;
}

// One room: `n_items` stationary items 3 m apart on a line, and a movable object on each of the
// first `n_targets`: every target is linked to exactly its own item (the others are >= 3 m away).
Scene line_scene(const std::string& id, std::vector<Room> rooms, int n_items, int n_targets) {
  Scene s;
  s.id = id;
  s.rooms = std::move(rooms);
  for (int i = 0; i < n_items; ++i) s.objects.push_back(item("s" + std::to_string(i), "Shelf", {3.0 * i, 0, 0.2}));
  for (int i = 0; i < n_targets; ++i)
    s.objects.push_back(
        item("m" + std::to_string(i), "Mug", {3.0 * i, 0, 0.5}, Role::movable, "s" + std::to_string(i)));
  s.reindex();
  return s;
}

/// p = GT: every metric is perfect.
class OracleScorer final : public ItemScorer {
 public:
  std::string name() const override { return "oracle"; }
  std::vector<double> score(const Scene& scene, const SceneGraph& graph, const TargetQuery& q) const override {
    // The request names the target's object: find it (Mug i is "m<i>" by construction of the query).
    const TargetLinks gt = ground_truth_links(scene, graph, static_cast<std::size_t>(scene.object_index(q.request)));
    std::vector<double> p;
    for (const std::uint8_t r : gt.reasons) p.push_back(r != kReasonNone ? 1.0 : 0.0);
    return p;
  }
};

/// A constant likelihood, or a broken scorer for the error tests.
class ConstScorer final : public ItemScorer {
 public:
  ConstScorer(std::string name, double v, int extra = 0) : name_(std::move(name)), v_(v), extra_(extra) {}
  std::string name() const override { return name_; }
  std::vector<double> score(const Scene&, const SceneGraph& graph, const TargetQuery&) const override {
    return std::vector<double>(graph.num_nodes() + static_cast<std::size_t>(extra_), v_);
  }

 private:
  std::string name_;
  double v_;
  int extra_;
};

LinkEvalOptions id_query_options() {
  LinkEvalOptions o;
  o.query = [](const Scene&, const Object& t) {
    TargetQuery q = plain_query(Scene{}, t);
    q.request = t.id;
    return q;
  };
  return o;
}

std::vector<LinkDataset> datasets() {
  LinkDataset rooms{"rooms", {}, {}};
  rooms.scenes.push_back(line_scene("K", {room("k", "Kitchen", 0)}, 4, 2));   // 2 graphs of 4 items
  rooms.scenes.push_back(line_scene("B", {room("b", "bathroom", 0)}, 5, 3));  // 3 graphs of 5 items
  rooms.scenes.push_back(line_scene("K2", {room("k", "kitchen", 0)}, 2, 1));  // 1 graph of 2 items
  LinkDataset houses{"houses", {}, {}};
  houses.scenes.push_back(line_scene("H", {room("a", "kitchen", 0), room("b", "bedroom", 10)}, 6, 2));
  return {rooms, houses};
}

TEST(EvaluateLinks, GroupsAndKnownMetrics) {
  const OracleScorer oracle;
  const ConstScorer half("half", 0.5);
  const LinkEvaluation ev = evaluate_links(datasets(), {&oracle, &half}, id_query_options());
  ASSERT_EQ(ev.methods, (std::vector<std::string>{"oracle", "half"}));
  // rooms: bathroom, kitchen, all; houses: house only.
  ASSERT_EQ(ev.results.size(), 2u * 3u + 2u * 1u);
  EXPECT_EQ(ev.results[0].group, "bathroom");
  EXPECT_EQ(ev.results[2].group, "kitchen");
  EXPECT_EQ(ev.results[4].group, "all");
  EXPECT_EQ(ev.results[6].group, "house");

  const LinkGroupResult* k = ev.find("oracle", "rooms", "kitchen");
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->summary.graphs, 3u);
  EXPECT_DOUBLE_EQ(k->summary.recall.mean(), 1.0);
  EXPECT_DOUBLE_EQ(k->summary.precision.mean(), 1.0);
  EXPECT_DOUBLE_EQ(k->summary.auroc.mean(), 1.0);
  EXPECT_DOUBLE_EQ(k->summary.top1.mean(), 1.0);

  // The constant scorer predicts every item; one link per graph: precision 1/N, top-1 1/N,
  // top-3 min(3, N)/N, AUROC ½.
  const LinkGroupResult* all = ev.find("half", "rooms", "all");
  ASSERT_NE(all, nullptr);
  EXPECT_EQ(all->summary.graphs, 6u);
  EXPECT_DOUBLE_EQ(all->summary.recall.mean(), 1.0);
  EXPECT_NEAR(all->summary.precision.mean(), (2 * 0.25 + 3 * 0.2 + 0.5) / 6.0, 1e-12);
  EXPECT_NEAR(all->summary.top1.mean(), (2 * 0.25 + 3 * 0.2 + 0.5) / 6.0, 1e-12);
  EXPECT_NEAR(all->summary.top3.mean(), (2 * 0.75 + 3 * 0.6 + 1.0) / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(all->summary.auroc.mean(), 0.5);
  const LinkGroupResult* house = ev.find("half", "houses", "house");
  ASSERT_NE(house, nullptr);
  EXPECT_EQ(house->summary.graphs, 2u);
  EXPECT_NEAR(house->summary.precision.mean(), 1.0 / 6.0, 1e-12);
  EXPECT_EQ(ev.find("half", "houses", "all"), nullptr);

  const std::string md = ev.to_markdown();
  EXPECT_NE(md.find("| rooms | all | half | 6 | 1.000 |"), std::string::npos) << md;
  const auto j = ev.to_json();
  EXPECT_EQ(j["format"], "csg-eval-links");
  EXPECT_EQ(j["results"].size(), ev.results.size());
  EXPECT_EQ(j["results"][0]["method"], "oracle");
}

TEST(EvaluateLinks, ExplicitCases) {
  auto ds = datasets();
  ds.resize(1);
  ds[0].cases = {{1, 6}, {0, 4}};  // B's m1, K's m0
  const ConstScorer half("half", 0.5);
  const LinkEvaluation ev = evaluate_links(ds, {&half}, id_query_options());
  ASSERT_EQ(ev.find("half", "rooms", "all")->summary.graphs, 2u);
  EXPECT_EQ(ev.find("half", "rooms", "kitchen")->summary.graphs, 1u);

  ds[0].cases = {{0, 0}};  // a stationary item
  EXPECT_EQ(catch_error([&] { evaluate_links(ds, {&half}); }).code(), ErrorCode::invalid);
  ds[0].cases = {{7, 0}};
  EXPECT_EQ(catch_error([&] { evaluate_links(ds, {&half}); }).field(), "cases[0].scene");
}

TEST(EvaluateLinks, SameResultsOnAnyNumberOfThreads) {
  CSG_REQUIRE_DATA("ithor/rooms");
  std::vector<LinkDataset> ds(1);
  ds[0].name = "ithor";
  for (const char* room : {"FloorPlan1", "FloorPlan201", "FloorPlan301", "FloorPlan401", "FloorPlan2"})
    for (Scene& s :
        io::load_scenes((csg::test::data_dir() / "ithor/rooms" / (std::string(room) + "_physics.json")).string()))
      ds[0].scenes.push_back(std::move(s));
  model::CooccurrenceTable table;
  for (const Scene& s : ds[0].scenes) table.add_scene(s);
  const eval::StatisticalScorer stat(table);
  const ConstScorer half("half", 0.5);
  LinkEvalOptions one;
  one.threads = 1;
  LinkEvalOptions three;
  three.threads = 3;
  const auto a = evaluate_links(ds, {&stat, &half}, one).to_json().dump();
  const auto b = evaluate_links(ds, {&stat, &half}, three).to_json().dump();
  EXPECT_EQ(a, b);
  const auto ev = evaluate_links(ds, {&stat}, one);
  EXPECT_EQ(ev.find("statistical", "ithor", "kitchen")->summary.graphs,
      ds[0].scenes[0].count(Role::movable) + ds[0].scenes[4].count(Role::movable));
}

TEST(EvaluateLinks, RejectsBadScorers) {
  const auto ds = datasets();
  const ConstScorer longer("long", 0.5, 1);
  const ConstScorer high("high", 1.5);
  const ConstScorer nan("nan", std::nan(""));
  const ConstScorer half("half", 0.5);
  {
    const Error e = catch_error([&] { evaluate_links(ds, {&longer}); });
    EXPECT_EQ(e.code(), ErrorCode::invalid);
    EXPECT_EQ(e.file(), "long");
    EXPECT_EQ(e.field(), "K/m0");
  }
  EXPECT_EQ(catch_error([&] { evaluate_links(ds, {&high}); }).code(), ErrorCode::invalid);
  EXPECT_EQ(catch_error([&] { evaluate_links(ds, {&nan}); }).code(), ErrorCode::invalid);
  EXPECT_EQ(catch_error([&] { evaluate_links(ds, {&half, &half}); }).code(), ErrorCode::usage);
  EXPECT_EQ(catch_error([&] { evaluate_links(ds, {}); }).code(), ErrorCode::usage);
  LinkEvalOptions many;
  many.threads = 4;
  // The earliest failing scene is reported whatever the thread count.
  EXPECT_EQ(catch_error([&] { evaluate_links(ds, {&longer}, many); }).field(), "K/m0");
}

}  // namespace

TEST(EvaluateLinks, RefusesTestScenesThatWereCountedOn) {
  std::vector<eval::LinkDataset> tests(1);
  tests[0].name = "ithor-test";
  tests[0].scenes = {line_scene("FloorPlan26", {}, 2, 1), line_scene("FloorPlan27", {}, 2, 1)};
  std::vector<Scene> train = {line_scene("FloorPlan1", {}, 2, 1)};
  EXPECT_NO_THROW(eval::check_disjoint(train, tests, "--train"));
  Scene other_source = line_scene("FloorPlan27", {}, 2, 1);
  other_source.source = "rearrangement";  // the same id from another data set is another scene
  train.push_back(other_source);
  EXPECT_NO_THROW(eval::check_disjoint(train, tests, "--train"));
  train.push_back(line_scene("FloorPlan27", {}, 2, 1));
  try {
    eval::check_disjoint(train, tests, "--train");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::usage);
    EXPECT_EQ(e.file(), "FloorPlan27");
    EXPECT_EQ(e.field(), "--train");
    EXPECT_NE(std::string(e.what()).find("test set 'ithor-test'"), std::string::npos) << e.what();
  }
}

TEST(EvaluateLinks, TimedScorerForwardsAndCounts) {
  const Scene s = line_scene("FloorPlan26", {}, 3, 2);
  const SceneGraph g = build_graph(s, EdgeRuleOptions{});
  eval::TimedScorer timed(std::make_unique<ConstScorer>("const", 0.25));
  EXPECT_EQ(timed.name(), "const");
  EXPECT_EQ(timed.score(s, g, TargetQuery{}), std::vector<double>(3, 0.25));
  EXPECT_EQ(timed.score_many(s, g, std::vector<TargetQuery>(2)).size(), 2u);
  EXPECT_EQ(timed.graphs(), 3u);
  EXPECT_GE(timed.seconds(), 0.0);
  EXPECT_EQ(timed.report().rfind("const: 3 graphs scored in ", 0), 0u) << timed.report();
  EXPECT_THROW(eval::TimedScorer(nullptr), Error);
}

namespace {
// Sees known movable nodes (reads_known_nodes) and records how many each graph had.
class KnownCountScorer final : public ItemScorer {
 public:
  std::string name() const override { return "context"; }
  bool reads_known_nodes() const noexcept override { return true; }
  std::vector<double> score(const Scene&, const SceneGraph& graph, const TargetQuery&) const override {
    std::lock_guard lock(mutex);
    seen.push_back(graph.num_known());
    return std::vector<double>(graph.num_stationary(), 0.5);
  }
  mutable std::mutex mutex;
  mutable std::vector<std::size_t> seen;
};
}  // namespace

// Evaluation with context: a row per known fraction; a scorer that reads known nodes gets
// round(f · M) of the M other movables; one that does not scores as at 0.
TEST(EvaluateLinks, KnownFractionsGiveARowEach) {
  LinkDataset ds{"k", {line_scene("K", {room("k", "kitchen", 0)}, 4, 4)}, {}};  // 4 targets, M = 3 others each
  const OracleScorer oracle;
  const KnownCountScorer context;
  LinkEvalOptions o = id_query_options();
  o.known_fractions = {0, 0.25, 0.5, 1};
  const LinkEvaluation ev = evaluate_links({ds}, {&oracle, &context}, o);
  ASSERT_EQ(ev.results.size(), 4u * 2u);
  ASSERT_EQ(context.seen.size(), 16u);
  const std::size_t want[4] = {0, 1, 2, 3};  // llround(0.75) = 1, llround(1.5) = 2
  for (std::size_t f = 0; f < 4; ++f)
    for (std::size_t t = 0; t < 4; ++t) EXPECT_EQ(context.seen[f * 4 + t], want[f]) << "fraction " << f;
  for (const double f : o.known_fractions) {
    const LinkGroupResult* r = ev.find("oracle", "k", "kitchen", f);
    ASSERT_NE(r, nullptr) << f;
    EXPECT_DOUBLE_EQ(r->summary.top1.mean(), 1.0) << f;  // the ground truth does not change
  }
  const std::string md = ev.to_markdown();
  EXPECT_NE(md.find("| dataset | group | known | method |"), std::string::npos) << md;
  EXPECT_NE(md.find("| k | kitchen | 0.50 | oracle | 4 |"), std::string::npos) << md;
  EXPECT_EQ(ev.to_json()["results"][2]["known"], 0.25);
  o.known_fractions = {1.5};
  EXPECT_THROW(evaluate_links({ds}, {&oracle}, o), Error);
  // csg-eval times its scorers through TimedScorer, which must say what the scorer reads.
  EXPECT_TRUE(TimedScorer(std::make_unique<KnownCountScorer>()).reads_known_nodes());
  EXPECT_FALSE(TimedScorer(std::make_unique<OracleScorer>()).reads_known_nodes());
}

TEST(EvaluateLinks, AStreamedDatasetGivesTheResultsOfTheSameScenesInMemory) {
  const std::vector<LinkDataset> in_memory = datasets();
  const OracleScorer oracle;
  const ConstScorer half("half", 0.5);
  LinkEvalOptions opts = id_query_options();
  opts.known_fractions = {0.0, 0.5};
  const std::string want = evaluate_links(in_memory, {&oracle, &half}, opts).to_json().dump();
  for (const std::size_t batch : {1, 2, 256}) {
    std::vector<LinkDataset> streamed;
    std::size_t delivered = 0;
    for (const LinkDataset& d : in_memory) {
      LinkDataset s{d.name, {}, {}, {}};
      s.source = [scenes = d.scenes, &delivered](const std::function<void(Scene &&)>& deliver) {
        for (Scene sc : scenes) {
          ++delivered;
          deliver(std::move(sc));
        }
      };
      streamed.push_back(std::move(s));
    }
    opts.stream_batch = batch;
    opts.threads = batch == 2 ? 3 : 1;
    EXPECT_EQ(evaluate_links(streamed, {&oracle, &half}, opts).to_json().dump(), want) << "batch " << batch;
    EXPECT_EQ(delivered, 4u);  // read once, for every known fraction
  }
  // A source takes no explicit cases.
  std::vector<LinkDataset> bad(1);
  bad[0].name = "bad";
  bad[0].cases = {{0, 0}};
  bad[0].source = [](const std::function<void(Scene &&)>&) {};
  EXPECT_EQ(catch_error([&] { evaluate_links(bad, {&half}); }).code(), ErrorCode::usage);
}
