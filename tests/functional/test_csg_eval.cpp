// csg-eval links end to end: the Markdown table and JSON file, the co-occurrence file round trip,
// identical results on any number of threads, and bad input rejected with its exit code.
#include <gtest/gtest.h>

#include <filesystem>

#include "csg/io/json.hpp"
#include "csg/model/weights_file.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg::test;

std::string eval_cmd(const std::string& args) { return quote(tool("csg-eval").string()) + " links " + args; }

// A kitchen: table, chair, counter; a mug on the table (0.45 m from it, 0.89 m from the chair,
// 3 m from the counter) and a knife on the counter.
std::string kitchen(const std::string& id, double mug_x) {
  return R"({"header": {"format": "csg-scene", "version": 1}, "scene": {"id": ")" + id + R"("},
  "rooms": [{"id": "k", "type": "kitchen", "polygon": [[-5, -5], [5, -5], [5, 5], [-5, 5]]}],
  "objects": [
    {"id": "t", "category": "DiningTable", "role": "stationary", "room": "k", "box": {"center": [0, 0, 0.4], "size": [1, 1, 0.8]}},
    {"id": "c", "category": "Chair", "role": "stationary", "room": "k", "box": {"center": [0.8, 0, 0.45], "size": [0.4, 0.4, 0.9]}},
    {"id": "k1", "category": "CounterTop", "role": "stationary", "room": "k", "box": {"center": [3, 0, 0.45], "size": [1, 0.6, 0.9]}},
    {"id": "m", "category": "Mug", "role": "movable", "room": "k", "parent": "t", "relation": "on",
     "box": {"center": [)" +
         std::to_string(mug_x) + R"(, 0, 0.85], "size": [0.1, 0.1, 0.1]}},
    {"id": "n", "category": "Knife", "role": "movable", "room": "k", "parent": "k1", "relation": "on",
     "box": {"center": [3, 0, 0.92], "size": [0.3, 0.05, 0.02]}}]})";
}

struct Files {
  TempDir tmp;
  std::string train, test;
  Files() {
    fs::create_directories(tmp / "train");
    write_text(tmp / "train/a.json", kitchen("train-a", 0.0));
    write_text(tmp / "train/b.json", kitchen("train-b", 0.1));
    write_text(tmp / "test.json", kitchen("test-a", 0.05));
    train = quote((tmp / "train").string());
    test = quote((tmp / "test.json").string());
  }
};

TEST(CsgEval, PrintsTableAndWritesJson) {
  Files f;
  const std::string json = (f.tmp / "out.json").string();
  const RunResult r = run(eval_cmd("--train " + f.train + " --test k=" + f.test + " --json " + quote(json)));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| dataset | group | method | graphs | recall@0.5 | precision | F1 | AUROC | top-1 | top-3 |"),
      std::string::npos)
      << r.out;
  // In training the mug was linked to table and chair (2 of 2 scenes), never to the counter; the
  // knife only to the counter: the co-occurrence scorer is perfect on the test scene.
  EXPECT_NE(r.out.find("| k | kitchen | statistical | 2 | 1.000 | 1.000 | 1.000 | 1.000 | 1.000 | 1.000 |"),
      std::string::npos)
      << r.out;
  const auto doc = csg::io::read_json_file(json);
  EXPECT_EQ(doc["format"], "csg-eval-links");
  ASSERT_EQ(doc["results"].size(), 1u);
  EXPECT_EQ(doc["results"][0]["graphs"], 2);
  EXPECT_EQ(doc["results"][0]["counts"]["positives"], 3);
}

TEST(CsgEval, CooccurrenceFileRoundTripAndThreads) {
  Files f;
  const std::string co = (f.tmp / "co.json").string();
  const std::string rec = (f.tmp / "rec.json").string();
  write_text(rec, R"({"DiningTable": {"Mug": {"count": 3, "p": 1}}, "CounterTop": {"Knife": {"count": 1, "p": 1}}})");
  const std::string test2 = quote((f.tmp / "test2.json").string());
  write_text(f.tmp / "test2.json", kitchen("test-b", 2.5));
  const RunResult a = run(eval_cmd("--train " + f.train + " --save-cooccurrence " + quote(co) + " --receptacles " +
                                   quote(rec) + " --test " + f.test + " --test " + test2 + " --threads 1"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.out.find("| test2 | kitchen | receptacles | 2 |"), std::string::npos) << a.out;
  const RunResult b = run(eval_cmd("--cooccurrence " + quote(co) + " --receptacles " + quote(rec) + " --test " +
                                   f.test + " --test " + test2 + " --threads 2"));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(csg::io::read_json_file(co)["format"], "csg-cooccurrence");
}

TEST(CsgEval, RejectsBadInput) {
  Files f;
  {
    const RunResult r = run(eval_cmd("--test " + f.test));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("no method"), std::string::npos) << r.err;
  }
  {
    const RunResult r = run(eval_cmd("--train " + f.train + " --test " + quote((f.tmp / "train/a.json").string())));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("both the training set and test set"), std::string::npos) << r.err;
  }
  {
    const std::string co = (f.tmp / "bad.json").string();
    write_text(co, R"({"format": "csg-cooccurrence", "version": 1, "overall": [1, 1],
                       "targets": {"mug": {"all": [1, 1], "items": {"table": [2, 1]}}}})");
    const RunResult r = run(eval_cmd("--cooccurrence " + quote(co) + " --test " + f.test));
    EXPECT_EQ(r.exit_code, 5) << r.err;
    EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("targets.mug.items.table"), std::string::npos) << r.err;
  }
  {
    const std::string co = (f.tmp / "v2.json").string();
    write_text(co, R"({"format": "csg-cooccurrence", "version": 2})");
    EXPECT_EQ(run(eval_cmd("--cooccurrence " + quote(co) + " --test " + f.test)).exit_code, 6);
  }
  EXPECT_EQ(run(eval_cmd("--train " + f.train + " --test " + f.test + " --test-rooms 9-3")).exit_code, 2);
  EXPECT_EQ(run(eval_cmd("--train " + f.train + " --test " + quote((f.tmp / "missing.json").string()))).exit_code, 3);
  EXPECT_EQ(run(eval_cmd("--train " + f.train + " --test a=" + f.test + " --test a=" + f.test)).exit_code, 2);
}

// Random-init weights of both feature modes run through the CSG-TL methods (plumbing only: the
// numbers of an untrained model mean nothing, but every likelihood must be valid).
TEST(CsgEval, RunsCsgTlWeights) {
  Files f;
  const fs::path vectors = source_dir() / "data/vectors/glove-wink-100d-q8.csgv";
  const fs::path cats = source_dir() / "data/knowledge/categories.json";
  const fs::path pairs = source_dir() / "data/knowledge/pairs.json";
  const auto kb = csg::text::KnowledgeBundle::load(vectors.string(), {cats.string(), pairs.string()});
  for (const auto mode : {csg::model::FeatureMode::commonsense, csg::model::FeatureMode::category_only}) {
    csg::model::FeatureOptions fo;
    fo.mode = mode;
    const csg::model::FeatureBuilder fb(kb->kb, *kb->encoder, fo);
    csg::model::Model m(fb.model_config());
    m.init_random(mode == csg::model::FeatureMode::commonsense ? 1 : 2);
    csg::model::save_model((f.tmp / (std::string(csg::model::to_string(mode)) + ".csgm")).string(), m, fo.to_json(),
        {csg::model::random_graph_input(m.config(), {}, 3)});
  }
  const std::string common = " --vectors " + quote(vectors.string()) + " --knowledge " + quote(cats.string()) + " " +
                             quote(pairs.string()) + " --test " + f.test;
  const std::string json = (f.tmp / "out.json").string();
  const RunResult r = run(eval_cmd("--model " + quote((f.tmp / "commonsense.csgm").string()) + " --model-nocs " +
                                   quote((f.tmp / "category_only.csgm").string()) + common + " --json " + quote(json)));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| test | kitchen | csg-tl-nocs | 2 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| test | kitchen | csg-tl | 2 |"), std::string::npos) << r.out;
  EXPECT_EQ(csg::io::read_json_file(json)["methods"], (std::vector<std::string>{"csg-tl-nocs", "csg-tl"}));
  EXPECT_EQ(run(eval_cmd("--model " + quote((f.tmp / "missing.csgm").string()) + common)).exit_code, 3);
}

TEST(CsgEval, IthorSplitsAndHouses) {
  CSG_REQUIRE_DATA("ithor/rooms");
  CSG_REQUIRE_DATA("procthor/houses");
  const fs::path d = data_dir();
  const RunResult r = run(eval_cmd("--train " + quote((d / "ithor/rooms").string()) +
                                   " --test ithor=" + quote((d / "ithor/rooms").string()) +
                                   " --test houses=" + quote((d / "procthor/houses").string()) + " --receptacles " +
                                   quote((d / "procthor/receptacles.json").string()) + " --threads 2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("test 'ithor': 20 scenes"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("test 'houses': 27 scenes"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("counted on 80 training scenes"), std::string::npos) << r.err;
  for (const char* row : {"| ithor | bathroom | statistical |", "| ithor | bedroom | receptacles |",
           "| ithor | all | statistical |", "| houses | house | receptacles |"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
}

}  // namespace

// ---- csg-eval placements and csg-eval orr ------------------------------------------------------

namespace {

std::string csg_eval(const std::string& args) { return quote(tool("csg-eval").string()) + " " + args; }

const std::string kHousekeepFixture = (source_dir() / "tests/data/housekeep/val_Tiny_0_int.json").string();

// The fixture's objects with acceptable items: the mug of episode 0 (counter or cabinet: 2 of 7
// items), the apple (the fridge: 1 of 7), the mug of episode 7 (2 of 3); the book has none.
TEST(CsgEvalPlacements, ShippedMethodsOnTheFixture) {
  TempDir tmp;
  const std::string json = (tmp / "p.json").string();
  const RunResult r = run(csg_eval("placements " + quote(kHousekeepFixture) + " --json " + quote(json)));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(
      r.out.find("| dataset | group | method | objects | top-1 | top-3 | AP | items / object | acceptable / object |"),
      std::string::npos)
      << r.out;
  for (const char* method : {"statistical", "csg-tl-nocs", "csg-tl"})
    EXPECT_NE(r.out.find(std::string("| val_Tiny_0_int | house | ") + method + " | 3 |"), std::string::npos)
        << method << "\n"
        << r.out;
  // Random: top-1 (2/7 + 1/7 + 2/3) / 3, top-3 (1 - C(5,3)/C(7,3) = 5/7, 3/7, 1) / 3.
  EXPECT_NE(r.out.find("| val_Tiny_0_int | house | random | 3 | 0.365 | 0.714 |"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("placements 'val_Tiny_0_int': 2 scenes"), std::string::npos) << r.err;
  const auto doc = csg::io::read_json_file(json);
  EXPECT_EQ(doc["format"], "csg-eval-placements");
  EXPECT_EQ(doc["methods"], (std::vector<std::string>{"statistical", "csg-tl-nocs", "csg-tl"}));
  // --categories, NAME=PATH pooling and --threads.
  write_text(tmp / "cats.txt", "# mugs only\nmug\n");
  const RunResult m =
      run(csg_eval("placements a=" + quote(kHousekeepFixture) + " a=" + quote(kHousekeepFixture) +
                   " --methods statistical --categories " + quote((tmp / "cats.txt").string()) + " --threads 2"));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("| a | house | statistical | 4 |"), std::string::npos) << m.out;
  EXPECT_EQ(m.out.find("csg-tl"), std::string::npos) << m.out;
}

TEST(CsgEvalPlacements, RejectsBadInput) {
  {
    const RunResult r = run(csg_eval("placements " + quote(kHousekeepFixture) + " --methods receptacles"));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("receptacles needs --receptacles"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run(csg_eval("placements " + quote(kHousekeepFixture) + " --methods magic")).exit_code, 2);
  EXPECT_EQ(run(csg_eval("placements --methods statistical")).exit_code, 2);  // no scenes
  EXPECT_EQ(run(csg_eval("placements missing.json --methods statistical")).exit_code, 3);
  TempDir tmp;
  write_text(tmp / "empty.txt", "\n");
  const RunResult r = run(csg_eval("placements " + quote(kHousekeepFixture) + " --methods statistical --categories " +
                                   quote((tmp / "empty.txt").string())));
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_NE(r.err.find("lists no category name"), std::string::npos) << r.err;
}

const char* kVotes = R"({"annotators": 10,
  "room_receptacles": ["kitchen|counter", "kitchen|fridge", "kitchen|sink", "bathroom|sink", "bathroom|shelf"],
  "objects": {
    "milk": {"split": "val", "correct": [9, 10, 0, 0, 1], "misplaced": [1, 0, 3, 8, 2]},
    "soap": {"split": "val", "correct": [2, 0, 7, 8, 6], "misplaced": [5, 9, 1, 0, 1]},
    "towel": {"split": "train", "correct": [0, 0, 0, 9, 9], "misplaced": [3, 0, 4, 0, 0]}}})";

TEST(CsgEvalOrr, TableJsonAndErrors) {
  TempDir tmp;
  write_text(tmp / "votes.json", kVotes);
  const std::string votes = quote((tmp / "votes.json").string());
  const std::string json = (tmp / "orr.json").string();
  const RunResult r = run(csg_eval("orr --votes " + votes + " --methods statistical,csg-tl --json " + quote(json)));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| split | method | objects | pairs | mAP | top-1 | top-3 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| val | statistical | 2 | 3 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| val | csg-tl | 2 | 3 |"), std::string::npos) << r.out;
  // Random: (29/36 + 11/18 + 1) / 3 (docs/eval.md, tests/unit/eval/test_orr.cpp).
  EXPECT_NE(r.out.find("| val | random | 2 | 3 | 0.806 |"), std::string::npos) << r.out;
  EXPECT_EQ(csg::io::read_json_file(json)["format"], "csg-eval-orr");
  const RunResult t =
      run(csg_eval("orr --votes " + votes + " --split train --votes-threshold 9 --methods statistical"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("| train | random | 1 | 1 | 1.000 |"), std::string::npos) << t.out;
  {
    const RunResult e = run(csg_eval("orr --votes " + votes + " --split test --methods statistical"));
    EXPECT_EQ(e.exit_code, 2);
    EXPECT_NE(e.err.find("no object of split 'test'"), std::string::npos) << e.err;
  }
  EXPECT_EQ(run(csg_eval("orr --votes " + votes + " --votes-threshold 0 --methods statistical")).exit_code, 2);
  EXPECT_EQ(run(csg_eval("orr --methods statistical")).exit_code, 2);  // no --votes
  write_text(tmp / "bad.json", std::string(kVotes).replace(std::string(kVotes).find("[9, 10"), 6, "[9, 11"));
  const RunResult b = run(csg_eval("orr --votes " + quote((tmp / "bad.json").string()) + " --methods statistical"));
  EXPECT_EQ(b.exit_code, 5);
  EXPECT_NE(b.err.find("bad.json: objects.milk.correct[1]: count 11 is not in [0, 10]"), std::string::npos) << b.err;
}

TEST(CsgEvalOrr, PublicVotes) {
  CSG_REQUIRE_DATA("housekeep/human/orm_votes_trainval.json");
  const std::string votes = quote((data_dir() / "housekeep/human/orm_votes_trainval.json").string());
  const RunResult val = run(csg_eval("orr --votes " + votes + " --methods statistical"));
  ASSERT_EQ(val.exit_code, 0) << val.err;
  EXPECT_NE(val.out.find("| val | random | 27 | 202 | 0.459 |"), std::string::npos) << val.out;
  const RunResult train = run(csg_eval("orr --votes " + votes + " --split train --methods statistical"));
  ASSERT_EQ(train.exit_code, 0) << train.err;
  EXPECT_NE(train.out.find("| train | random | 110 | 945 | 0.468 |"), std::string::npos) << train.out;
}

TEST(CsgEvalPlacements, PublicValHouse) {
  CSG_REQUIRE_DATA("housekeep/episodes/val_Merom_1_int.json.gz");
  const fs::path in = data_dir() / "housekeep/episodes/val_Merom_1_int.json.gz";
  // The random ranking's top-1 is R / n per object: counted here straight from the raw JSON.
  const auto raw = csg::io::read_json_file(in.string());
  double sum = 0;
  std::size_t objects = 0;
  for (const auto& e : raw["episodes"]) {
    const std::size_t n = e["recs_keys"].size();
    for (std::size_t j = 0; j < e["objs_keys"].size(); ++j) {
      std::size_t r = 0;
      for (const auto& row : e["end_matrix"]) r += row[j].get<double>() == 1.0;
      if (r == 0) continue;
      ++objects;
      sum += static_cast<double>(r) / static_cast<double>(n);
    }
  }
  const RunResult r = run(csg_eval("placements " + quote(in.string()) + " --methods statistical --json -"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = csg::io::json::parse(r.out.substr(0, r.out.find("| dataset")));
  ASSERT_EQ(doc["results"].size(), 2u);
  EXPECT_EQ(doc["results"][1]["method"], "random");
  EXPECT_EQ(doc["results"][1]["objects"], objects);
  EXPECT_NEAR(doc["results"][1]["top1"].get<double>(), sum / static_cast<double>(objects), 1e-12);
}

}  // namespace
