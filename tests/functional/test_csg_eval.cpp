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
