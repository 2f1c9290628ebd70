// The statistical baselines: co-occurrence counts on hand-made scenes whose Eq. (1) links are
// worked out by hand, the csg-cooccurrence file (round trip, atomic write, bad documents), and
// ProcTHOR's receptacle prior.
#include <gtest/gtest.h>

#include <filesystem>

#include "csg/edge_rule.hpp"
#include "csg/error.hpp"
#include "csg/eval/statistical.hpp"
#include "csg/io/json.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg;
using csg::test::catch_error;

Object item(const std::string& id, const std::string& cat, Vec3 c, Vec3 size, Role role = Role::stationary,
    const std::string& parent = {}) {
  Object o;
  o.id = id;
  o.category = cat;
  o.role = role;
  o.box = Box{c, size};
  o.position = c;
  if (!parent.empty()) {
    o.parent = parent;
    o.relation = Relation::on;
  }
  return o;
}

Scene scene_of(const std::string& id, std::vector<Object> objs) {
  Scene s;
  s.id = id;
  s.objects = std::move(objs);
  s.reindex();
  return s;
}

// Table at the origin, chair 0.8 m away, sofa 5 m away.
std::vector<Object> furniture() {
  return {item("t", "DiningTable", {0, 0, 0.4}, {1, 1, 0.8}), item("c", "Chair", {0.8, 0, 0.45}, {0.4, 0.4, 0.9}),
      item("s", "Sofa", {5, 0, 0.4}, {2, 1, 0.8})};
}

// Scene A: a mug on the table. Its centre (0, 0, 0.85) is 0.45 m from the table, 0.894 m from
// the chair, ~5 m from the sofa: linked to table and chair.
Scene scene_a() {
  auto o = furniture();
  o.push_back(item("m", "Mug", {0, 0, 0.85}, {0.1, 0.1, 0.1}, Role::movable, "t"));
  return scene_of("A", o);
}

// Scene B: a mug on the sofa (linked to the sofa only) and a book on the table (table, chair).
Scene scene_b() {
  auto o = furniture();
  o.push_back(item("m", "Mug", {5, 0, 0.85}, {0.1, 0.1, 0.1}, Role::movable, "s"));
  o.push_back(item("b", "Book", {0, 0, 0.85}, {0.2, 0.1, 0.05}, Role::movable, "t"));
  return scene_of("B", o);
}

model::CooccurrenceTable trained() {
  model::CooccurrenceTable t;
  t.add_scene(scene_a());
  t.add_scene(scene_b());
  return t;
}

TEST(Cooccurrence, CountsPairsOfTrainingScenes) {
  const model::CooccurrenceTable t = trained();
  EXPECT_EQ(t.scenes(), 2u);
  ASSERT_EQ(t.targets().size(), 2u);
  const model::TargetCounts& mug = t.targets().at("mug");
  EXPECT_EQ(mug.all.linked, 3u);  // A: table, chair; B: sofa
  EXPECT_EQ(mug.all.total, 6u);
  EXPECT_EQ(mug.items.at("dining table").linked, 1u);
  EXPECT_EQ(mug.items.at("dining table").total, 2u);
  EXPECT_EQ(mug.items.at("sofa").linked, 1u);
  const model::TargetCounts& book = t.targets().at("book");
  EXPECT_EQ(book.all.linked, 2u);
  EXPECT_EQ(book.all.total, 3u);
  EXPECT_EQ(t.overall().linked, 5u);
  EXPECT_EQ(t.overall().total, 9u);

  EXPECT_DOUBLE_EQ(t.probability("Mug", "DiningTable"), 0.5);
  EXPECT_DOUBLE_EQ(t.probability("book", "chair"), 1.0);
  EXPECT_DOUBLE_EQ(t.probability("Book", "Sofa"), 0.0);
  // Unseen pair: the target's marginal rate; unseen target: the overall rate.
  EXPECT_DOUBLE_EQ(t.probability("Book", "Bed"), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(t.probability("Pen", "Chair"), 5.0 / 9.0);
  EXPECT_DOUBLE_EQ(t.probability("Book", "Bed", model::Unseen::zero), 0.0);
  EXPECT_DOUBLE_EQ(t.probability("Pen", "Chair", model::Unseen::zero), 0.0);
}

TEST(Cooccurrence, ScorerScoresNodesInGraphOrder) {
  const eval::StatisticalScorer scorer(trained());
  EXPECT_EQ(scorer.name(), "statistical");
  const Scene s = scene_a();
  const SceneGraph g = build_graph(s);
  TargetQuery q;
  q.request = "Book";
  q.category = "book";
  const std::vector<double> p = scorer.score(s, g, q);
  ASSERT_EQ(p.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string& cat = g.nodes()[i].category;
    EXPECT_DOUBLE_EQ(p[i], cat == "Sofa" ? 0.0 : 1.0) << cat;
  }
  // A KB key the table does not know falls back to the request's own name, and vice versa.
  q.category = "novel";
  EXPECT_EQ(scorer.score(s, g, q), p);
  q.request = "the book please";
  q.category = "Book";
  EXPECT_EQ(scorer.score(s, g, q), p);
}

TEST(Cooccurrence, SavesAndLoadsTheSameTable) {
  csg::test::TempDir tmp;
  const std::string path = (tmp / "co.json").string();
  model::CooccurrenceTable t = trained();
  EdgeRuleOptions rule;
  rule.d_thre = 1.5;
  rule.metric = DistanceMetric::box_gap;
  t.set_edge_rule(rule);
  t.save(path);
  for (const auto& e : std::filesystem::directory_iterator(tmp.path()))
    EXPECT_EQ(e.path().filename(), "co.json");  // no temporary left behind
  const model::CooccurrenceTable back = model::CooccurrenceTable::load(path);
  EXPECT_EQ(back.to_json(), t.to_json());
  EXPECT_EQ(back.edge_rule().metric, DistanceMetric::box_gap);
  EXPECT_DOUBLE_EQ(back.edge_rule().d_thre, 1.5);
  EXPECT_DOUBLE_EQ(back.probability("mug", "sofa"), 0.5);
  const auto doc = io::read_json_file(path);
  EXPECT_EQ(doc["format"], "csg-cooccurrence");
  EXPECT_EQ(doc["version"], 1);

  const auto loaded = eval::StatisticalScorer::load(path, model::Unseen::zero);
  EXPECT_FALSE(loaded->uses_receptacles());
  EXPECT_EQ(loaded->name(), "statistical");
}

TEST(Cooccurrence, RejectsBadDocuments) {
  const std::string good = trained().to_json();
  auto parse_err = [](const std::string& text) {
    return catch_error([&] { model::CooccurrenceTable::parse(text, "co.json"); });
  };
  auto edited = [&](const std::function<void(io::json&)>& edit) {
    io::json j = io::json::parse(good);
    edit(j);
    return j.dump();
  };
  {
    const Error e = parse_err(edited([](io::json& j) { j["format"] = "csg-knowledge"; }));
    EXPECT_EQ(e.code(), ErrorCode::version);
    EXPECT_EQ(e.file(), "co.json");
  }
  EXPECT_EQ(parse_err(edited([](io::json& j) { j["version"] = 2; })).code(), ErrorCode::version);
  EXPECT_EQ(parse_err(edited([](io::json& j) { j.erase("format"); })).code(), ErrorCode::version);
  {
    const Error e = parse_err(edited([](io::json& j) { j["targets"]["mug"]["items"]["sofa"] = {7, 2}; }));
    EXPECT_EQ(e.code(), ErrorCode::invalid);
    EXPECT_EQ(e.field(), "targets.mug.items.sofa");
    EXPECT_NE(std::string(e.what()).find("exceeds"), std::string::npos) << e.what();
  }
  {
    const Error e = parse_err(edited([](io::json& j) { j["targets"]["mug"]["all"] = {3, 7}; }));
    EXPECT_EQ(e.code(), ErrorCode::invalid);
    EXPECT_EQ(e.field(), "targets.mug.all");
  }
  EXPECT_EQ(parse_err(edited([](io::json& j) { j["overall"] = {5, 10}; })).code(), ErrorCode::invalid);
  EXPECT_EQ(
      parse_err(edited([](io::json& j) { j["targets"]["mug"]["items"]["sofa"] = "x"; })).code(), ErrorCode::parse);
  EXPECT_EQ(parse_err(edited([](io::json& j) {
    j["targets"]["mug"]["items"]["sofa"] = {-1, 2};
  })).code(),
      ErrorCode::invalid);
  EXPECT_EQ(parse_err(edited([](io::json& j) { j["targets"]["Mug"] = j["targets"]["mug"]; })).code(),
      ErrorCode::invalid);  // not a normalised name
  EXPECT_EQ(parse_err(edited([](io::json& j) { j["extra"] = 1; })).code(), ErrorCode::parse);
  EXPECT_EQ(parse_err(edited([](io::json& j) { j["edge_rule"]["metric"] = "manhattan"; })).code(), ErrorCode::invalid);
  EXPECT_EQ(parse_err("{\"format\": ").code(), ErrorCode::parse);
  EXPECT_EQ(parse_err("[]").code(), ErrorCode::parse);
  EXPECT_EQ(catch_error([] { model::CooccurrenceTable::load("/nonexistent/co.json"); }).code(), ErrorCode::io);
}

const char* kReceptacles = R"({
  "DiningTable": {"Mug": {"count": 4, "p": 0.2}, "Book": {"count": 1, "p": 0.05}},
  "CounterTop": {"Mug": {"count": 8, "p": 0.4}},
  "Sofa": {"Book": {"count": 2, "p": 0.5}, "Pillow": {"count": 0, "p": 0}}
})";

TEST(ReceptaclePrior, ListedReceptaclesScoreAboveHalfByFrequency) {
  const model::ReceptaclePrior prior = model::ReceptaclePrior::parse(kReceptacles, "rec.json");
  // Mug: counter top 8 (the most), dining table 4 -> 0.5 + 0.5 * 4 / 8.
  EXPECT_DOUBLE_EQ(prior.probability("Mug", "CounterTop"), 1.0);
  EXPECT_DOUBLE_EQ(prior.probability("mug", "dining_table"), 0.75);
  EXPECT_DOUBLE_EQ(prior.probability("Mug", "Sofa"), 0.0);
  EXPECT_DOUBLE_EQ(prior.probability("Book", "Sofa"), 1.0);
  EXPECT_DOUBLE_EQ(prior.probability("Book", "DiningTable"), 0.75);
  EXPECT_DOUBLE_EQ(prior.probability("Pillow", "Sofa"), 0.0);  // count 0 is not listed
  EXPECT_DOUBLE_EQ(prior.probability("Pen", "Sofa"), 0.0);

  const eval::StatisticalScorer scorer(prior);
  EXPECT_EQ(scorer.name(), "receptacles");
  const Scene s = scene_a();
  const SceneGraph g = build_graph(s);
  TargetQuery q;
  q.request = "Mug";
  q.category = "mug";
  const auto p = scorer.score(s, g, q);
  ASSERT_EQ(p.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_DOUBLE_EQ(p[i], g.nodes()[i].category == "DiningTable" ? 0.75 : 0.0) << g.nodes()[i].category;
}

TEST(ReceptaclePrior, RejectsBadDocuments) {
  auto err = [](const std::string& text) {
    return catch_error([&] { model::ReceptaclePrior::parse(text, "rec.json"); });
  };
  {
    const Error e = err(R"({"Sofa": {"Book": {"count": -2}}})");
    EXPECT_EQ(e.code(), ErrorCode::invalid);
    EXPECT_EQ(e.field(), "Sofa.Book.count");
  }
  EXPECT_EQ(err(R"({"Sofa": {"Book": {"p": 0.5}}})").code(), ErrorCode::parse);
  EXPECT_EQ(err(R"({"Sofa": {"Book": {"count": 1.5}}})").code(), ErrorCode::parse);
  EXPECT_EQ(err(R"({"Sofa": [1]})").code(), ErrorCode::parse);
  EXPECT_EQ(err(R"([1, 2])").code(), ErrorCode::parse);
}

TEST(ReceptaclePrior, ReadsProcthorReceptacles) {
  CSG_REQUIRE_DATA("procthor/receptacles.json");
  const std::string path = (csg::test::data_dir() / "procthor/receptacles.json").string();
  const model::ReceptaclePrior prior = model::ReceptaclePrior::load(path);
  EXPECT_GT(prior.num_object_types(), 20u);
  const io::json raw = io::read_json_file(path);
  // Every listed pair with a positive count scores in [0.5, 1], and 1 for its most frequent one.
  for (const auto& [rec, objs] : raw.items())
    for (const auto& [obj, e] : objs.items())
      if (e["count"].get<long long>() > 0) {
        const double p = prior.probability(obj, rec);
        EXPECT_GE(p, 0.5) << obj << " on " << rec;
        EXPECT_LE(p, 1.0) << obj << " on " << rec;
      }
  const auto scorer = eval::StatisticalScorer::load(path);
  EXPECT_TRUE(scorer->uses_receptacles());
}

}  // namespace
