// csg-localize and csg-train end to end: the main job on the shipped scene and model, batch
// output, determinism across --threads, and bad input with its exit code and message.
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include <fstream>
#include "csg/io/json.hpp"

#include "csg_test.hpp"

namespace {

using namespace csg::test;

const fs::path kScene = source_dir() / "data/scenes/apartment.json";

std::string loc(const std::string& args) { return quote(tool("csg-localize").string()) + " " + args; }

}  // namespace

TEST(CsgLocalize, MainJobOnTheShippedSceneAndModel) {
  TempDir tmp;
  const fs::path svg = tmp.path() / "a.svg", out = tmp.path() / "a.json";
  const RunResult r = run(loc(quote(kScene.string()) + " -t \"the mug I left in the kitchen\" --svg " +
                              quote(svg.string()) + " -o " + quote(out.string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = csg::io::parse_json(read_text(out), out.string());
  EXPECT_EQ(j["format"], "csg-localization");
  EXPECT_EQ(j["scene"], "apartment");
  EXPECT_EQ(j["target"]["category"], "mug");
  EXPECT_EQ(j["target"]["room_hints"][0], "kitchen");
  ASSERT_EQ(j["items"].size(), 5u);  // --top 5 by default
  for (std::size_t k = 1; k < j["items"].size(); ++k)
    EXPECT_GE(j["items"][k - 1]["likelihood"].get<double>(), j["items"][k]["likelihood"].get<double>());
  ASSERT_FALSE(j["goal"].is_null());
  EXPECT_EQ(j["goal"]["point"], j["regions"][0]["point"]);
  for (std::size_t k = 1; k < j["regions"].size(); ++k)
    EXPECT_LE(j["regions"][k - 1]["cost"].get<double>(), j["regions"][k]["cost"].get<double>());
  const std::string pic = read_text(svg);
  EXPECT_NE(pic.find("<svg"), std::string::npos);
  EXPECT_NE(pic.find("#ff00ff"), std::string::npos);
  EXPECT_NE(r.err.find("goal 1:"), std::string::npos);  // the text summary
  for (const auto& e : fs::directory_iterator(tmp.path()))
    EXPECT_TRUE(e.path() == svg || e.path() == out) << "left behind: " << e.path();
}

TEST(CsgLocalize, BatchIsJsonLinesAndIndependentOfThreads) {
  TempDir tmp;
  const fs::path list = tmp.path() / "list.jsonl";
  write_text(list, "{\"scene\": " + nlohmann::json(kScene.string()).dump() + ", \"targets\": [\"mug\", \"towel\"]}\n" +
                       "{\"scene\": " + nlohmann::json(kScene.string()).dump() +
                       ", \"targets\": [\"remote control\"], \"robot\": [1.0, 1.0]}\n");
  const RunResult a = run(loc(quote(list.string()) + " -q --threads 1"));
  const RunResult b = run(loc(quote(list.string()) + " -q --threads 2"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  std::istringstream in(a.out);
  std::string line;
  std::vector<std::string> cats;
  while (std::getline(in, line)) cats.push_back(csg::io::parse_json(line, "out")["target"]["category"]);
  EXPECT_EQ(cats, (std::vector<std::string>{"mug", "towel", "remote control"}));
}

// With the cacheable model several targets are scored together (Localizer::score_targets): the
// same items in the same order as each target asked alone, likelihoods within 1e-6.
TEST(CsgLocalize, SeveralTargetsWithTheCacheableModelMatchEachAlone) {
  const fs::path model = source_dir() / "data/models/csg-tl-cacheable.csgm";
  if (!fs::exists(model)) GTEST_SKIP() << "no " << model.string();
  const std::string common = quote(kScene.string()) + " -q --wordnet none --top 0 --model " + quote(model.string());
  const std::vector<std::string> targets = {"mug", "book", "pillow", "towel"};
  std::string all;
  for (const auto& t : targets) all += " -t " + t;
  const RunResult many = run(loc(common + all));
  ASSERT_EQ(many.exit_code, 0) << many.err;
  std::istringstream lines(many.out);
  std::string line;
  for (const auto& t : targets) {
    ASSERT_TRUE(static_cast<bool>(std::getline(lines, line))) << t;
    const auto got = csg::io::parse_json(line, "batch");
    const RunResult one = run(loc(common + " -t " + t));
    ASSERT_EQ(one.exit_code, 0) << one.err;
    const auto want = csg::io::parse_json(one.out, "one");
    ASSERT_EQ(got["items"].size(), want["items"].size()) << t;
    ASSERT_GT(want["items"].size(), 10u);
    for (std::size_t k = 0; k < want["items"].size(); ++k) {
      EXPECT_EQ(got["items"][k]["id"], want["items"][k]["id"]) << t << " rank " << k;
      const double a = want["items"][k]["likelihood"].get<double>(), b = got["items"][k]["likelihood"].get<double>();
      EXPECT_NEAR(b, a, 1e-6 * std::max(1.0, a)) << t << " rank " << k;
    }
    // The same goal; its Eq. 7 cost is a sum of the likelihoods, so it agrees as they do.
    EXPECT_EQ(got["goal"]["point"], want["goal"]["point"]) << t;
    EXPECT_EQ(got["goal"]["distance"], want["goal"]["distance"]) << t;
    const double ca = want["goal"]["cost"].get<double>(), cb = got["goal"]["cost"].get<double>();
    EXPECT_NEAR(cb, ca, 1e-6 * std::max(1.0, std::abs(ca))) << t;
  }
}

TEST(CsgLocalize, BadInputHasItsExitCodeAndNamesTheProblem) {
  TempDir tmp;
  {
    const RunResult r = run(loc(quote((tmp.path() / "missing.json").string()) + " -t mug"));
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
  }
  {
    const RunResult r = run(loc(quote(kScene.string())));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("--target"), std::string::npos) << r.err;
  }
  {
    const RunResult r = run(loc(quote(kScene.string()) + " -t mug --robot 1,nan"));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("--robot"), std::string::npos) << r.err;
  }
  {
    const fs::path list = tmp.path() / "bad.jsonl";
    write_text(list, "{\"scene\": 5}\n");
    const RunResult r = run(loc(quote(list.string()) + " -t mug"));
    EXPECT_EQ(r.exit_code, 4);
    EXPECT_NE(r.err.find("line 1.scene"), std::string::npos) << r.err;
  }
  {
    const fs::path model = tmp.path() / "model.csgm";
    write_text(model, "not a model");
    const fs::path out = tmp.path() / "out.json";
    const RunResult r =
        run(loc(quote(kScene.string()) + " -t mug --model " + quote(model.string()) + " -o " + quote(out.string())));
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find("model.csgm"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

// --known / --known-all: the objects join the graph as known movable nodes. The shipped model
// reads them (the likelihoods change); a model without the node-type input (the paper preset)
// gives the same output as without them. No movable object is ever an answer. An id the scene
// lacks, or a stationary item, is refused with exit code 2.
TEST(CsgLocalize, KnownObjectsJoinTheGraphButAreNeverAnswers) {
  const std::string common = quote(kScene.string()) + " -q --wordnet none --top 0 -t mug -t \"remote control\"";
  const RunResult plain = run(loc(common));
  const RunResult some = run(loc(common + " --known knife_1,bowl_1 --known apple_1"));
  const RunResult all = run(loc(common + " --known-all"));
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(some.exit_code, 0) << some.err;
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_NE(some.out, plain.out);  // context: the shipped model reads known nodes
  EXPECT_NE(all.out, plain.out);
  const std::string paper = " --model " + quote((source_dir() / "data/models/csg-tl-paper.csgm").string());
  const RunResult paper_plain = run(loc(common + paper)), paper_all = run(loc(common + paper + " --known-all"));
  ASSERT_EQ(paper_plain.exit_code, 0) << paper_plain.err;
  EXPECT_EQ(paper_all.out, paper_plain.out);  // bit for bit without the node-type input
  const auto scene = csg::io::parse_json(read_text(kScene), kScene.string());
  std::set<std::string> movable;
  for (const auto& o : scene["objects"])
    if (o["role"] == "movable") movable.insert(o["id"].get<std::string>());
  std::istringstream lines(all.out);
  std::string line;
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    const auto j = csg::io::parse_json(line, "out");
    ASSERT_FALSE(j["items"].empty());
    for (const auto& it : j["items"]) EXPECT_FALSE(movable.count(it["id"].get<std::string>())) << it["id"];
    ++n;
  }
  EXPECT_EQ(n, 2u);
  {
    const RunResult r = run(loc(common + " --known knife_1,nope"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("--known"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no object with id 'nope'"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  {
    const RunResult r = run(loc(common + " --known counter_1"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("'counter_1' is a stationary item"), std::string::npos) << r.err;
  }
  {
    const RunResult r = run(loc(common + " --known knife_1 --known-all"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
  }
}

// One target that names nothing must not cost the others their answers: it becomes an error
// record in its place, and the run exits with the batch code 1 at the end.
TEST(CsgLocalize, UnresolvableTargetIsAnErrorRecordAndTheOthersAreAnswered) {
  const std::string scene = quote(kScene.string());
  const RunResult r =
      run(loc(scene + " " + scene + " -t mug -t zorblax -t \"the remote in the living room\" --top 2 --threads 2"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  std::vector<csg::io::json> lines;
  std::istringstream in(r.out);
  for (std::string l; std::getline(in, l);) lines.push_back(csg::io::parse_json(l, "stdout"));
  ASSERT_EQ(lines.size(), 6u) << r.out;  // 2 scenes x 3 targets, in input order
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_EQ(lines[3 * s]["target"]["category"], "mug");
    EXPECT_FALSE(lines[3 * s]["items"].empty());
    const auto& e = lines[3 * s + 1];
    EXPECT_FALSE(e.contains("items"));
    EXPECT_EQ(e["scene"], "apartment");
    EXPECT_EQ(e["error"]["code"], 5);
    EXPECT_EQ(e["error"]["kind"], "invalid");
    EXPECT_EQ(e["error"]["field"], "target");
    EXPECT_EQ(e["error"]["request"], "zorblax");
    EXPECT_EQ(lines[3 * s + 2]["target"]["category"], "remote control");
  }
  EXPECT_NE(
      r.err.find("'zorblax' says nothing the knowledge base, WordNet or the word vectors know"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("2 targets said nothing"), std::string::npos) << r.err;
  // The same target alone is the scene's only query: its own exit code, no document.
  const RunResult one = run(loc(scene + " -t zorblax -q"));
  EXPECT_EQ(one.exit_code, 5);
  EXPECT_TRUE(one.out.empty()) << one.out;
  // --fail-fast stops at it.
  EXPECT_EQ(run(loc(scene + " -t zorblax -t mug -q --fail-fast")).exit_code, 5);
}

// The output says how the target was matched and with what confidence.
TEST(CsgLocalize, ReportsHowTheTargetWasMatched) {
  const RunResult r = run(loc(quote(kScene.string()) + " -t \"my bottom cabinet\" -t mugs -q --wordnet none --top 1"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  std::string a, b;
  std::getline(in, a);
  std::getline(in, b);
  const auto ja = csg::io::parse_json(a, "a"), jb = csg::io::parse_json(b, "b");
  // "bottom cabinet" is a category of the knowledge base for homes (stationary, but a name is a
  // name whatever the role: the request says what it is).
  EXPECT_EQ(ja["target"]["matched_by"], "category");
  EXPECT_EQ(ja["target"]["relation"], "same");
  EXPECT_EQ(ja["target"]["category"], "bottom cabinet");
  EXPECT_FALSE(ja["target"].contains("name"));
  EXPECT_EQ(jb["target"]["matched_by"], "category");
  EXPECT_EQ(jb["target"]["category"], "mug");
  EXPECT_EQ(jb["target"]["confidence"], 1.0);
  EXPECT_EQ(jb["target"]["low_confidence"], false);
  EXPECT_FALSE(jb["target"].contains("wordnet_sense"));
}

// A name the knowledge base lacks keeps its own name and is localized, with how it relates to the
// category it was matched to (docs/knowledge-format.md, "The target's own commonsense").
TEST(CsgLocalize, UnknownNamesKeepTheirOwnName) {
  // Near a category by its word vectors only (WordNet off): nothing stands in for it.
  RunResult r = run(loc(quote(kScene.string()) + " -t \"snack dispenser\" -q --top 1 --wordnet none"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = csg::io::parse_json(r.out, "stdout");
  EXPECT_EQ(j["target"]["name"], "snack dispenser");
  EXPECT_EQ(j["target"]["category"], "snack dispenser");
  EXPECT_EQ(j["target"]["matched_by"], "embedding");
  EXPECT_EQ(j["target"]["relation"], "near");
  EXPECT_EQ(j["target"]["known"], false);
  EXPECT_FALSE(j["items"].empty());
  // A kind of a category (the compound's head is one): the category stands in, the name stays.
  r = run(loc(quote(kScene.string()) + " -t \"red pressure cooker\" -q --top 1 --wordnet none"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = csg::io::parse_json(r.out, "stdout");
  EXPECT_EQ(j["target"]["name"], "red pressure cooker");
  EXPECT_EQ(j["target"]["category"], "pressure cooker");
  EXPECT_EQ(j["target"]["relation"], "kind_of");
  EXPECT_EQ(j["target"]["known"], true);
}

TEST(CsgTrain, TrainsAModelThatCsgLocalizeLoads) {
  TempDir tmp;
  const fs::path model = tmp.path() / "m.csgm";
  const RunResult t = run(quote(tool("csg-train").string()) + " " + quote(kScene.string()) + " --val " +
                          quote(kScene.string()) + " --epochs 2 --heads 2 --channels 8 -o " + quote(model.string()));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.err.find("epoch   2/2"), std::string::npos) << t.err;
  const RunResult r = run(loc(quote(kScene.string()) + " -t mug -q --model " + quote(model.string())));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const RunResult bad = run(quote(tool("csg-train").string()) + " " + quote(kScene.string()) +
                            " --features telepathy -o " + quote(model.string()));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--features"), std::string::npos) << bad.err;
}

// Every option beyond the paper in one run: map attributes, pair priors, a bilinear term, the
// listwise loss, context dropout, the moving average; the log, the learning curve and --plot.
TEST(CsgTrain, ExtendedModelWithLogAndLearningCurve) {
  TempDir tmp;
  const fs::path model = tmp.path() / "m.csgm", log = tmp.path() / "log.jsonl", svg = tmp.path() / "curve.svg",
                 svg2 = tmp.path() / "again.svg";
  const std::string common = quote(tool("csg-train").string()) + " --train rooms=" + quote(kScene.string()) +
                             " --val rooms=" + quote(kScene.string());
  const RunResult t = run(common +
                          " --epochs 3 --heads 2 --channels 8 --attributes map --priors --prior-use "
                          "target_edge+head+logit --bilinear 4 --listwise 1 --context-dropout 0.5 --ema 0.5 "
                          "--select top1 --log " +
                          quote(log.string()) + " --curve " + quote(svg.string()) + " -o " + quote(model.string()));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  // One JSON line per epoch with train and validation figures.
  std::ifstream f(log);
  std::string line;
  int lines = 0;
  while (std::getline(f, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["epoch"], ++lines);
    EXPECT_TRUE(j["train"].contains("top3"));
    EXPECT_TRUE(j["val"].contains("auroc"));
    EXPECT_GT(j["graphs_per_second"].get<double>(), 0.0);
  }
  EXPECT_EQ(lines, 3);
  const std::string picture = read_text(svg);
  EXPECT_NE(picture.find("<svg"), std::string::npos);
  EXPECT_NE(picture.find("val top-3"), std::string::npos);
  // The same picture from the log alone.
  const RunResult p =
      run(quote(tool("csg-train").string()) + " --plot " + quote(log.string()) + " --curve " + quote(svg2.string()));
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(read_text(svg2).find("val top-3"), std::string::npos);
  // The model loads with its priors and attributes, and localizes.
  const RunResult r = run(loc(quote(kScene.string()) + " -t mug -q --model " + quote(model.string())));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // --priors without --prior-use is a usage error naming the option.
  const RunResult bad = run(common + " --priors -o " + quote(model.string()));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--prior-use"), std::string::npos) << bad.err;
}
