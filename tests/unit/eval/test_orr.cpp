// Housekeep's ORR protocol (eval/orr.hpp): the votes file and its errors, the synthetic layout,
// hand-worked mAP and random mAP of a scorer with known scores, the vote threshold and splits, and
// the real votes file's pair counts against an independent loop (skipped without the data).
#include <gtest/gtest.h>

#include <iostream>
#include <map>

#include "csg/error.hpp"
#include "csg/eval/orr.hpp"
#include "csg/eval/ranking.hpp"
#include "csg/graph.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg;
using namespace csg::eval;
using csg::io::json;
using csg::test::catch_error;

json votes_doc() {
  return json::parse(R"({
    "annotators": 10,
    "room_receptacles": ["kitchen|counter", "kitchen|fridge", "kitchen|sink", "bathroom|sink", "bathroom|shelf"],
    "objects": {
      "milk": {"split": "val", "correct": [9, 10, 0, 0, 1], "misplaced": [1, 0, 3, 8, 2]},
      "soap": {"split": "val", "correct": [2, 0, 7, 8, 6], "misplaced": [5, 9, 1, 0, 1]},
      "towel": {"split": "train", "correct": [0, 0, 0, 9, 9], "misplaced": [3, 0, 4, 0, 0]}}})");
}

/// Likelihoods by (object name, receptacle category).
class TableScorer final : public ItemScorer {
 public:
  std::string name() const override { return "table"; }
  std::vector<double> score(const Scene& scene, const SceneGraph& graph, const TargetQuery& q) const override {
    static const std::map<std::string, std::map<std::string, double>> kScores = {
        {"milk", {{"fridge", 0.9}, {"counter", 0.5}, {"sink", 0.1}, {"shelf", 0.3}}},
        {"soap", {{"counter", 0.9}, {"sink", 0.5}, {"fridge", 0.1}, {"shelf", 0.6}}},
        {"towel", {{"counter", 0.2}, {"sink", 0.4}, {"fridge", 0.1}, {"shelf", 0.8}}},
    };
    std::vector<double> p;
    for (const GraphNode& n : graph.nodes()) p.push_back(kScores.at(q.request).at(scene.objects[n.object].category));
    return p;
  }
};

TEST(OrrVotes, ReadsAndIndexes) {
  const OrmVotes v = OrmVotes::from_json(votes_doc(), "votes.json");
  EXPECT_EQ(v.annotators, 10);
  ASSERT_EQ(v.objects.size(), 3u);
  EXPECT_EQ(v.objects[0].name, "milk");
  EXPECT_EQ(v.objects[1].correct, (std::vector<int>{2, 0, 7, 8, 6}));
  EXPECT_EQ(v.room_types(), (std::vector<std::string>{"kitchen", "bathroom"}));
  const auto bath = v.receptacles_of("bathroom");
  ASSERT_EQ(bath.size(), 2u);
  EXPECT_EQ(bath[0], (std::pair<std::string, std::size_t>{"sink", 3}));
  EXPECT_EQ(bath[1], (std::pair<std::string, std::size_t>{"shelf", 4}));
  EXPECT_TRUE(v.receptacles_of("bath").empty());
  EXPECT_EQ(v.splits(), (std::vector<std::string>{"train", "val"}));
}

void expect_votes_error(const json& doc, ErrorCode code, const std::string& field, const std::string& words) {
  const Error e = catch_error([&] { OrmVotes::from_json(doc, "votes.json"); });
  EXPECT_EQ(e.code(), code) << e.what();
  EXPECT_EQ(e.file(), "votes.json") << e.what();
  EXPECT_EQ(e.field(), field) << e.what();
  EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
}

TEST(OrrVotes, BadFieldsAreNamed) {
  json d = votes_doc();
  d["room_receptacles"][2] = "kitchen sink";
  expect_votes_error(d, ErrorCode::invalid, "room_receptacles[2]", "is not room|receptacle");
  d = votes_doc();
  d["room_receptacles"][2] = "kitchen|fridge";
  expect_votes_error(d, ErrorCode::invalid, "room_receptacles[2]", "listed twice");
  d = votes_doc();
  d["objects"]["soap"]["correct"].erase(4);
  expect_votes_error(d, ErrorCode::invalid, "objects.soap.correct", "has 4 counts; room_receptacles has 5 pairs");
  d = votes_doc();
  d["objects"]["soap"]["misplaced"][0] = 11;
  expect_votes_error(d, ErrorCode::invalid, "objects.soap.misplaced[0]", "not in [0, 10]");
  d = votes_doc();
  d["objects"]["soap"]["misplaced"][3] = 3;  // 8 + 3 > 10
  expect_votes_error(d, ErrorCode::invalid, "objects.soap.misplaced[3]", "exceeds the 10 annotators");
  d = votes_doc();
  d["objects"]["milk"]["correct"][1] = 1.5;
  expect_votes_error(d, ErrorCode::parse, "objects.milk.correct[1]", "integer");
  d = votes_doc();
  d["objects"]["milk"].erase("split");
  expect_votes_error(d, ErrorCode::parse, "objects.milk.split", "missing");
  d = votes_doc();
  d["annotators"] = 0;
  expect_votes_error(d, ErrorCode::invalid, "annotators", "1..");
}

TEST(OrrScene, GridLayout) {
  const Scene s = orr_scene("kitchen", {"counter", "fridge", "sink", "top_cabinet", "mystery"});
  EXPECT_EQ(s.id, "orr/kitchen");
  ASSERT_EQ(s.rooms.size(), 1u);
  EXPECT_EQ(s.rooms[0].type, "kitchen");
  // Five items: three columns, two rows, 2.5 m apart.
  const Polygon want = {{0, 0}, {7.5, 0}, {7.5, 5}, {0, 5}};
  EXPECT_EQ(s.rooms[0].polygon, want);
  ASSERT_EQ(s.objects.size(), 5u);
  EXPECT_EQ(s.objects[0].id, "counter");
  EXPECT_EQ(s.objects[0].category, "counter");
  EXPECT_EQ(s.objects[0].room, "kitchen");
  EXPECT_EQ(s.objects[0].box.center, Vec3(1.25, 1.25, 0.45));
  EXPECT_EQ(s.objects[0].box.size, Vec3(1.5, 0.6, 0.9));
  EXPECT_EQ(s.objects[1].box.center, Vec3(3.75, 1.25, 0.9));
  EXPECT_TRUE(s.objects[1].openable);  // fridge
  EXPECT_FALSE(s.objects[2].openable);
  EXPECT_EQ(s.objects[3].box.center, Vec3(1.25, 3.75, 1.75));  // top cabinet: 1.4 m up, 0.7 m tall
  EXPECT_EQ(s.objects[4].box.size, Vec3(0.6, 0.6, 0.6));       // not in the table
  EXPECT_EQ(build_graph(s).num_nodes(), 5u);
}

TEST(Orr, HandWorkedMap) {
  const OrmVotes v = OrmVotes::from_json(votes_doc(), "votes.json");
  const TableScorer table;
  const OrrEvaluation ev = evaluate_orr(v, {&table});
  EXPECT_EQ(ev.objects, 2u);  // milk, soap
  // (milk, kitchen): correct counter + fridge, ranked fridge, counter, sink: AP 1.
  // (milk, bathroom): nothing correct: left out. (soap, kitchen): sink, ranked second: AP 1/2.
  // (soap, bathroom): sink and shelf both correct: AP 1.
  const OrrGroupResult* all = ev.find("table", "all");
  ASSERT_NE(all, nullptr);
  EXPECT_EQ(all->summary.cases, 3u);
  EXPECT_EQ(all->summary.skipped, 1u);
  EXPECT_NEAR(all->summary.ap.mean(), 2.5 / 3, 1e-12);
  // Random: n 3, R 2: 29/36; n 3, R 1: 11/18; n 2, R 2: 1.
  const OrrGroupResult* rnd = ev.find(kRandomMethod, "all");
  ASSERT_NE(rnd, nullptr);
  EXPECT_NEAR(rnd->summary.ap.mean(), (29.0 / 36 + 11.0 / 18 + 1.0) / 3, 1e-12);
  EXPECT_NEAR(*random_average_precision(3, 2), 29.0 / 36, 1e-12);
  EXPECT_NEAR(ev.find("table", "kitchen")->summary.ap.mean(), 0.75, 1e-12);
  EXPECT_EQ(ev.find("table", "bathroom")->summary.cases, 1u);
  // Rows: kitchen (table, random), bathroom (table, random), all (table, random).
  ASSERT_EQ(ev.results.size(), 6u);
  const std::string md = ev.to_markdown();
  EXPECT_NE(md.find("| split | method | objects | pairs | mAP | top-1 | top-3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| val | table | 2 | 3 | 0.833 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| val | random | 2 | 3 | 0.806 |"), std::string::npos) << md;
  const auto doc = ev.to_json();
  EXPECT_EQ(doc["format"], "csg-eval-orr");
  EXPECT_EQ(doc["votes_threshold"], 6);
  EXPECT_EQ(doc["results"].back()["method"], "random");
  EXPECT_EQ(doc["results"].back()["pairs"], 3);
  OrrOptions threads;
  threads.threads = 2;
  EXPECT_EQ(evaluate_orr(v, {&table}, threads).to_json().dump(), doc.dump());
}

TEST(Orr, ThresholdAndSplits) {
  const OrmVotes v = OrmVotes::from_json(votes_doc(), "votes.json");
  const TableScorer table;
  OrrOptions opts;
  opts.votes_threshold = 9;  // only milk's counter (9) and fridge (10) remain correct
  EXPECT_EQ(evaluate_orr(v, {&table}, opts).find("table", "all")->summary.cases, 1u);
  opts.votes_threshold = 6;
  opts.split = "train";  // towel: bathroom sink and shelf (9 each), ranked shelf, sink: AP 1
  const OrrEvaluation train = evaluate_orr(v, {&table}, opts);
  EXPECT_EQ(train.objects, 1u);
  EXPECT_EQ(train.find("table", "all")->summary.cases, 1u);
  EXPECT_NEAR(train.find("table", "all")->summary.ap.mean(), 1.0, 1e-12);
  opts.split = "all";
  EXPECT_EQ(evaluate_orr(v, {&table}, opts).objects, 3u);
  opts.split = "test";
  const Error e = catch_error([&] { evaluate_orr(v, {&table}, opts); });
  EXPECT_EQ(e.code(), ErrorCode::usage);
  EXPECT_NE(std::string(e.what()).find("the votes have: train, val, or all"), std::string::npos) << e.what();
  opts.split = "val";
  opts.votes_threshold = 11;
  EXPECT_EQ(catch_error([&] { evaluate_orr(v, {&table}, opts); }).code(), ErrorCode::usage);
}

TEST(OrrData, PairsMatchAnIndependentCount) {
  CSG_REQUIRE_DATA("housekeep/human/orm_votes_trainval.json");
  const std::string path = (csg::test::data_dir() / "housekeep/human/orm_votes_trainval.json").string();
  const OrmVotes v = OrmVotes::load(path);
  EXPECT_EQ(v.room_receptacles.size(), 128u);
  EXPECT_EQ(v.room_types().size(), 17u);
  EXPECT_EQ(v.annotators, 10);
  // Straight from the raw JSON: pairs with a receptacle of >= 6 correct votes, and the random AP.
  const json raw = csg::io::read_json_file(path);
  for (const std::string split : {"val", "train"}) {
    std::size_t objects = 0, pairs = 0;
    double random_sum = 0;
    for (const auto& [name, o] : raw["objects"].items()) {
      if (o["split"] != split) continue;
      ++objects;
      std::map<std::string, std::pair<std::size_t, std::size_t>> rooms;  // room -> (receptacles, correct)
      for (std::size_t i = 0; i < raw["room_receptacles"].size(); ++i) {
        const std::string rr = raw["room_receptacles"][i];
        auto& [n, r] = rooms[rr.substr(0, rr.find('|'))];
        ++n;
        r += o["correct"][i].get<int>() >= 6;
      }
      for (const auto& [room, nr] : rooms)
        if (nr.second > 0) {
          ++pairs;
          random_sum += *random_average_precision(nr.first, nr.second);
        }
    }
    OrrOptions opts;
    opts.split = split;
    class Flat final : public ItemScorer {
     public:
      std::string name() const override { return "flat"; }
      std::vector<double> score(const Scene&, const SceneGraph& g, const TargetQuery&) const override {
        return std::vector<double>(g.num_nodes(), 0.5);
      }
    } flat;
    const OrrEvaluation ev = evaluate_orr(v, {&flat}, opts);
    EXPECT_EQ(ev.objects, objects) << split;
    const RankingSummary& s = ev.find("flat", "all")->summary;
    EXPECT_EQ(s.cases, pairs) << split;
    // A constant scorer is the random ranking.
    EXPECT_NEAR(s.ap.mean(), random_sum / static_cast<double>(pairs), 1e-12) << split;
    EXPECT_NEAR(ev.find(kRandomMethod, "all")->summary.ap.mean(), random_sum / static_cast<double>(pairs), 1e-12);
    std::cout << split << ": " << objects << " objects, " << pairs << " pairs, random mAP "
              << random_sum / static_cast<double>(pairs) << "\n";
  }
}

}  // namespace
