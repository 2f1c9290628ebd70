// evaluate_placements(): which objects are evaluated, hand-worked top-1 / top-3 / AP of a scorer
// with known scores, the random row, groups and "all", the category filter, determinism across
// thread counts, the errors it raises, and the category-list reader.
#include <gtest/gtest.h>

#include <map>

#include "csg/error.hpp"
#include "csg/eval/placements.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg;
using namespace csg::eval;
using csg::test::catch_error;

Object item(const std::string& id, const std::string& cat, double x, Role role = Role::stationary) {
  Object o;
  o.id = id;
  o.category = cat;
  o.role = role;
  o.box = Box{Vec3(x, 0, 0.4), Vec3(0.5, 0.5, 0.8)};
  o.position = o.box.center;
  return o;
}

Room room(const std::string& id, const std::string& type, double x0) {
  return Room{id, type, Polygon{Vec2(x0, -5), Vec2(x0 + 20, -5), Vec2(x0 + 20, 5), Vec2(x0, 5)}};
}

// Five items 3 m apart; a mug (acceptable: s1, s3), a book (s0), an apple (none given) and a toy (s4).
Scene house(const std::string& id, std::vector<Room> rooms) {
  Scene s;
  s.id = id;
  s.rooms = std::move(rooms);
  const char* cats[] = {"Shelf", "Table", "Sink", "Bed", "Fridge"};
  for (int i = 0; i < 5; ++i) s.objects.push_back(item("s" + std::to_string(i), cats[i], 3.0 * i));
  Object mug = item("mug", "Mug", 3.0, Role::movable);
  mug.acceptable = {"s3", "s1"};
  Object book = item("book", "book", 0.0, Role::movable);
  book.acceptable = {"s0"};
  Object apple = item("apple", "apple", 6.0, Role::movable);
  Object toy = item("toy", "toy", 9.0, Role::movable);
  toy.acceptable = {"s4"};
  for (Object* o : {&mug, &book, &apple, &toy}) s.objects.push_back(*o);
  s.reindex();
  validate(s, id);
  return s;
}

/// Fixed likelihoods per target (its request: the category under plain_query), item by item.
class TableScorer final : public ItemScorer {
 public:
  explicit TableScorer(std::string name = "table", int extra = 0) : name_(std::move(name)), extra_(extra) {}
  std::string name() const override { return name_; }
  std::vector<double> score(const Scene&, const SceneGraph& graph, const TargetQuery& q) const override {
    static const std::map<std::string, std::vector<double>> kScores = {
        {"Mug", {0.9, 0.8, 0.1, 0.5, 0.2}},    // s0 s1 s3 s4 s2: acceptable at ranks 2, 3
        {"book", {0.3, 0.3, 0.3, 0.3, 0.3}},   // all tied: the random ranking
        {"toy", {0.1, 0.2, 0.3, 0.4, 0.9}},    // s4 first
        {"apple", {0.5, 0.5, 0.5, 0.5, 0.5}},  // not evaluated (no acceptable items)
    };
    std::vector<double> p = kScores.at(q.request);
    p.resize(graph.num_nodes() + static_cast<std::size_t>(extra_), 0.5);
    return p;
  }

 private:
  std::string name_;
  int extra_;
};

double h5() { return 1.0 + 1.0 / 2 + 1.0 / 3 + 1.0 / 4 + 1.0 / 5; }

TEST(Placements, TargetsAreMovableObjectsWithAcceptableItems) {
  const Scene s = house("h", {room("a", "kitchen", 0), room("b", "bedroom", 20)});
  EXPECT_EQ(placement_targets(s), (std::vector<std::size_t>{5, 6, 8}));  // mug, book, toy
  EXPECT_EQ(placement_targets(s, {"mug", "TOY"}), (std::vector<std::size_t>{5, 8}));
  EXPECT_TRUE(placement_targets(s, {"chair"}).empty());
}

TEST(Placements, HandWorkedMetricsAndRandomRow) {
  const TableScorer table;
  const std::vector<LinkDataset> data = {{"d", {house("h", {room("a", "kitchen", 0), room("b", "bedroom", 20)})}, {}}};
  const PlacementEvaluation ev = evaluate_placements(data, {&table});
  ASSERT_EQ(ev.results.size(), 2u);  // one group ("house"): the method, then random
  const PlacementGroupResult* r = ev.find("table", "d", "house");
  ASSERT_NE(r, nullptr);
  const RankingSummary& s = r->summary;
  EXPECT_EQ(s.cases, 3u);
  EXPECT_EQ(s.items, 15u);
  EXPECT_EQ(s.relevant, 4u);
  // mug: top-1 0, top-3 1, AP (1/2 + 2/3) / 2; book (tied): 1/5, 3/5, H_5 / 5; toy: 1, 1, 1.
  EXPECT_NEAR(s.top1.mean(), (0.0 + 0.2 + 1.0) / 3, 1e-12);
  EXPECT_NEAR(s.top3.mean(), (1.0 + 0.6 + 1.0) / 3, 1e-12);
  EXPECT_NEAR(s.ap.mean(), (7.0 / 12 + h5() / 5 + 1.0) / 3, 1e-12);
  const PlacementGroupResult* rnd = ev.find(kRandomMethod, "d", "house");
  ASSERT_NE(rnd, nullptr);
  EXPECT_EQ(&ev.results.back(), rnd);
  // Random: mug (n 5, R 2): 2/5, 1 - C(3,3)/C(5,3) = 9/10, (H_5 + (5 - H_5)/4) / 5; book, toy: 1/5, 3/5, H_5 / 5.
  EXPECT_EQ(rnd->summary.cases, 3u);
  EXPECT_NEAR(rnd->summary.top1.mean(), (0.4 + 0.2 + 0.2) / 3, 1e-12);
  EXPECT_NEAR(rnd->summary.top3.mean(), (0.9 + 0.6 + 0.6) / 3, 1e-12);
  EXPECT_NEAR(rnd->summary.ap.mean(), ((h5() + (5 - h5()) / 4) / 5 + 2 * h5() / 5) / 3, 1e-12);

  const std::string md = ev.to_markdown();
  EXPECT_NE(
      md.find("| dataset | group | method | objects | top-1 | top-3 | AP | items / object | acceptable / object |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| d | house | table | 3 | 0.400 | 0.867 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| d | house | random | 3 | 0.267 | 0.700 |"), std::string::npos) << md;
  const auto doc = ev.to_json();
  EXPECT_EQ(doc["format"], "csg-eval-placements");
  EXPECT_EQ(doc["version"], 1);
  EXPECT_EQ(doc["methods"], nlohmann::ordered_json::array({"table"}));
  EXPECT_EQ(doc["results"][0]["objects"], 3);
  EXPECT_NEAR(doc["results"][0]["items_per_case"].get<double>(), 5.0, 1e-12);
  EXPECT_EQ(doc["results"][1]["method"], "random");
}

TEST(Placements, GroupsAllCategoriesAndThreads) {
  const TableScorer a("a"), b("b");
  Scene kitchen = house("k", {room("k", "kitchen", 0)});
  const std::vector<LinkDataset> data = {
      {"d", {house("h1", {room("a", "kitchen", 0), room("b", "bedroom", 20)}), kitchen, house("h2", {})}, {}}};
  const PlacementEvaluation one = evaluate_placements(data, {&a, &b});
  // Groups sorted: house, kitchen, scene (no rooms), then all; each a, b, random.
  ASSERT_EQ(one.results.size(), 12u);
  EXPECT_EQ(one.results[0].group, "house");
  EXPECT_EQ(one.results[3].group, "kitchen");
  EXPECT_EQ(one.results[6].group, "scene");
  EXPECT_EQ(one.results[9].group, "all");
  EXPECT_EQ(one.results[11].method, kRandomMethod);
  EXPECT_EQ(one.find("a", "d", "all")->summary.cases, 9u);
  PlacementEvalOptions opts;
  opts.threads = 3;
  EXPECT_EQ(evaluate_placements(data, {&a, &b}, opts).to_json().dump(), one.to_json().dump());
  opts.categories = {"mug"};
  const PlacementEvaluation mugs = evaluate_placements(data, {&a}, opts);
  EXPECT_EQ(mugs.find("a", "d", "all")->summary.cases, 3u);
  EXPECT_NEAR(mugs.find("a", "d", "all")->summary.ap.mean(), 7.0 / 12, 1e-12);
  EXPECT_EQ(mugs.to_json()["categories"], nlohmann::ordered_json::array({"mug"}));
}

TEST(Placements, Errors) {
  const std::vector<LinkDataset> data = {{"d", {house("h", {})}, {}}};
  const TableScorer bad("bad", 1), random("random"), t1("t"), t2("t");
  Error e = catch_error([&] { evaluate_placements(data, {&bad}); });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.file(), "bad");
  EXPECT_NE(std::string(e.what()).find("h/mug"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("6 likelihoods for 5 items"), std::string::npos) << e.what();
  EXPECT_EQ(catch_error([&] { evaluate_placements(data, {&random}); }).code(), ErrorCode::usage);
  EXPECT_EQ(catch_error([&] { evaluate_placements(data, {&t1, &t2}); }).code(), ErrorCode::usage);
  EXPECT_EQ(catch_error([&] { evaluate_placements(data, {}); }).code(), ErrorCode::usage);
  std::vector<LinkDataset> with_cases = data;
  with_cases[0].cases = {{0, 5}};
  EXPECT_EQ(catch_error([&] { evaluate_placements(with_cases, {&t1}); }).code(), ErrorCode::usage);
}

TEST(Placements, CategoryList) {
  csg::test::TempDir tmp;
  csg::test::write_text(tmp / "c.txt", "# the val objects\r\nbath_sheet\r\n\r\n  towel  \nsoap dish\n");
  EXPECT_EQ(
      load_category_list((tmp / "c.txt").string()), (std::vector<std::string>{"bath_sheet", "towel", "soap dish"}));
  csg::test::write_text(tmp / "empty.txt", "# nothing\n\n");
  const Error e = catch_error([&] { load_category_list((tmp / "empty.txt").string()); });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_NE(std::string(e.what()).find("lists no category name"), std::string::npos);
  EXPECT_EQ(catch_error([&] { load_category_list((tmp / "missing.txt").string()); }).code(), ErrorCode::io);
}

}  // namespace
