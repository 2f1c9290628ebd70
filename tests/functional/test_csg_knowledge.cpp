// csg-knowledge end to end on a hand-worked scene: pair counts, the coverage report, show, fill
// against a loopback chat-completions server (then again from the cache alone), and bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../unit/llm/fake_llm_server.hpp"  // no Eigen header may follow: <resolv.h> defines _res
#include "csg/text/knowledge.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg::test;
using nlohmann::json;

std::string kn(const std::string& args) { return quote(tool("csg-knowledge").string()) + " " + args; }

// A table, a chair 0.8 m away (a distance edge) and a mug on the table, 0.45 m above the table's
// centre and sqrt(0.8^2 + 0.4^2) = 0.89 m from the chair's: linked to both (d_thre = 1 m).
// Eq. 1 pairs: chair|dining table (S-S), dining table|mug and chair|mug (target links).
const std::string kScene = R"({"header": {"format": "csg-scene", "version": 1},
  "objects": [
    {"id": "t", "category": "DiningTable", "role": "stationary", "box": {"center": [0, 0, 0.4], "size": [1, 1, 0.8]}},
    {"id": "c", "category": "Chair", "role": "stationary", "box": {"center": [0.8, 0, 0.45], "size": [0.4, 0.4, 0.9]}},
    {"id": "m", "category": "Mug", "role": "movable", "parent": "t", "relation": "on",
     "box": {"center": [0, 0, 0.85], "size": [0.1, 0.1, 0.1]}}]})";

// Knows the two furniture categories and their pair, not the mug.
const std::string kKb = R"({"format": "csg-knowledge", "version": 1,
  "categories": {
    "chair": {"location": "Dining rooms and kitchens, at tables.", "usage": "Sitting."},
    "dining table": {"aliases": ["table"], "location": "Dining rooms and kitchens.", "usage": "Eating meals at."}},
  "pairs": [{"a": "chair", "b": "dining table", "geometric": "Chairs stand around the table.",
             "functional": "People sit on the chairs to eat at the table."}]})";

struct Files {
  TempDir dir;
  std::string scene = (dir / "scene.json").string();
  std::string kb = (dir / "kb.json").string();
  Files() {
    write_text(scene, kScene);
    write_text(kb, kKb);
  }
};

TEST(CsgKnowledge, PairsCountsTheHandWorkedScene) {
  Files f;
  const RunResult r = run(kn("pairs " + quote(f.scene) + " --knowledge " + quote(f.kb) + " --json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["scenes"], 1);
  EXPECT_EQ(j["distinct_pairs"], 3);
  EXPECT_EQ(j["covered"], 1);
  ASSERT_EQ(j["pairs"].size(), 3u);
  // All counts are 1, so the order is by name.
  EXPECT_EQ(j["pairs"][0]["a"], "chair");
  EXPECT_EQ(j["pairs"][0]["b"], "dining table");
  EXPECT_EQ(j["pairs"][0]["stationary"], 1);
  EXPECT_EQ(j["pairs"][0]["in_kb"], true);
  EXPECT_EQ(j["pairs"][1]["a"], "chair");
  EXPECT_EQ(j["pairs"][1]["b"], "mug");
  EXPECT_EQ(j["pairs"][1]["target"], 1);
  EXPECT_EQ(j["pairs"][2]["a"], "dining table");
  EXPECT_EQ(j["pairs"][2]["b"], "mug");
  EXPECT_EQ(j["pairs"][2]["in_kb"], false);

  const RunResult top = run(kn("pairs " + quote(f.scene) + " --knowledge " + quote(f.kb) + " --top 1"));
  ASSERT_EQ(top.exit_code, 0) << top.err;
  EXPECT_NE(top.out.find("1\t1\t1\t0\tyes\tchair\tdining table"), std::string::npos) << top.out;
  EXPECT_EQ(top.out.find("mug"), std::string::npos) << top.out;
  EXPECT_NE(top.out.find("top 1 with pair texts: 1 / 1"), std::string::npos) << top.out;
}

TEST(CsgKnowledge, CheckReportsCoverage) {
  Files f;
  const RunResult r = run(kn("check " + quote(f.scene) + " --knowledge " + quote(f.kb) + " --json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["nodes"]["covered"], 2);
  EXPECT_EQ(j["nodes"]["total"], 2);
  EXPECT_EQ(j["targets"]["covered"], 0);
  EXPECT_EQ(j["targets"]["total"], 1);
  EXPECT_EQ(j["edges"]["covered"], 1);
  EXPECT_EQ(j["edges"]["total"], 1);
  EXPECT_EQ(j["links"]["covered"], 0);
  EXPECT_EQ(j["links"]["total"], 2);
  EXPECT_DOUBLE_EQ(j["nodes"]["percent"].get<double>(), 100.0);
  ASSERT_EQ(j["missing_categories"].size(), 1u);
  EXPECT_EQ(j["missing_categories"][0]["category"], "mug");
  EXPECT_EQ(j["missing_pairs_total"], 2);

  const RunResult text = run(kn("check " + quote(f.scene) + " --knowledge " + quote(f.kb)));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("missing categories: 1"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("1  chair | mug"), std::string::npos) << text.out;
}

TEST(CsgKnowledge, CheckWithTheShippedKnowledgeBase) {
  Files f;
  const RunResult r = run(kn("check " + quote(f.scene) + " --json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["nodes"]["covered"], j["nodes"]["total"]);
  EXPECT_EQ(j["targets"]["covered"], j["targets"]["total"]);
}

// Every node and every target of the public iTHOR rooms and ProcTHOR houses has real
// location and usage texts in the shipped knowledge base.
TEST(CsgKnowledge, ShippedKnowledgeCoversThePublicScenes) {
  CSG_REQUIRE_DATA("ithor/rooms");
  CSG_REQUIRE_DATA("procthor/houses");
  for (const char* sub : {"ithor/rooms", "procthor/houses"}) {
    const RunResult r = run(kn("check " + quote((data_dir() / sub).string()) + " --json --threads 2"));
    ASSERT_EQ(r.exit_code, 0) << sub << ": " << r.err;
    const json j = json::parse(r.out);
    EXPECT_GT(j["nodes"]["total"].get<int>(), 800) << sub;  // 3,657 iTHOR items, 868 house items
    EXPECT_EQ(j["nodes"]["covered"], j["nodes"]["total"]) << sub;
    EXPECT_EQ(j["targets"]["covered"], j["targets"]["total"]) << sub;
    EXPECT_EQ(j["missing_categories_total"], 0) << sub;
  }
}

TEST(CsgKnowledge, ShowPrintsEntriesAndFallbacks) {
  Files f;
  const std::string k = " --knowledge " + quote(f.kb);
  RunResult r = run(kn("show Table" + k));  // an alias
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("category: dining table"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("usage: Eating meals at."), std::string::npos) << r.out;

  r = run(kn("show DiningTable chair --json" + k));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["fallback"], false);
  EXPECT_EQ(j["functional"], "People sit on the chairs to eat at the table.");

  r = run(kn("show mug chair" + k));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("fallback"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'mug' is not in the knowledge base"), std::string::npos) << r.out;

  r = run(kn("show CoffeeMug --json" + k));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_EQ(j["fallback"], true);
  EXPECT_EQ(j["location"], "coffee mug");  // the documented fallback: the name itself
}

// Per data set: how many categories are entries, and how every other one resolves.
TEST(CsgKnowledge, CheckReportsEveryDataSetsCategories) {
  Files f;
  const std::string list = (f.dir / "names.txt").string();
  write_text(list, "# a hand-made list\nDiningTable\nchairs\nbottom table\nzorblax\nchairs\n");
  const RunResult r = run(kn("check scenes=" + quote(f.scene) + " --names mine=" + quote(list) + " --knowledge " +
                             quote(f.kb) + " --wordnet none --vectors none --json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["datasets"].size(), 2u);
  const json& scenes = j["datasets"][0];
  EXPECT_EQ(scenes["dataset"], "scenes");
  EXPECT_EQ(scenes["categories"], 3);  // Chair, DiningTable, Mug
  EXPECT_EQ(scenes["entry"], 2);
  EXPECT_EQ(scenes["fallback"]["unknown"], 1);
  EXPECT_EQ(scenes["fallbacks"][0]["name"], "Mug");
  const json& mine = j["datasets"][1];
  EXPECT_EQ(mine["dataset"], "mine");
  EXPECT_EQ(mine["categories"], 4);  // the repeated "chairs" once
  EXPECT_EQ(mine["entry"], 2);       // "DiningTable", and "chairs" as the plural of a key
  EXPECT_EQ(mine["fallback"]["head_noun"], 1);
  EXPECT_EQ(mine["fallback"]["unknown"], 1);
  bool head = false;
  for (const auto& fb : mine["fallbacks"])
    if (fb["name"] == "bottom table") {
      head = true;
      EXPECT_EQ(fb["category"], "dining table");  // its head noun "table" is an alias
      EXPECT_EQ(fb["matched_by"], "head_noun");
    }
  EXPECT_TRUE(head);
  // The text report has a row per data set.
  const RunResult t = run(kn("check scenes=" + quote(f.scene) + " --names mine=" + quote(list) + " --knowledge " +
                             quote(f.kb) + " --wordnet none --vectors none"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("categories per data set"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("bottom table -> dining table (head_noun"), std::string::npos) << t.out;
  EXPECT_EQ(run(kn("check --wordnet none")).exit_code, 2);  // neither scenes nor names
}

// Every category of every shared data set has an entry (a key or an alias) in the shipped
// knowledge base: nothing falls back.
TEST(CsgKnowledge, EverySharedDataSetCategoryHasAnEntry) {
  for (const char* sub : {"ithor/rooms", "procthor/houses", "procthor/asset-database.json", "procthor_more",
           "scannet_meta/scanrefer/scannetv2-labels.combined.tsv", "spark_dsg/label_spaces"})
    CSG_REQUIRE_DATA(sub);
  const fs::path d = data_dir();
  std::string names = " --names assets=" + quote((d / "procthor/asset-database.json").string()) +
                      " --names procthor_more=" + quote((d / "procthor_more").string()) + " --names scannet=" +
                      quote((d / "scannet_meta/scanrefer/scannetv2-labels.combined.tsv").string());
  for (const auto& e : fs::directory_iterator(d / "spark_dsg/label_spaces"))
    if (e.path().extension() == ".yaml") names += " --names spark_dsg=" + quote(e.path().string());
  const RunResult r = run(kn("check ithor=" + quote((d / "ithor/rooms").string()) +
                             " procthor=" + quote((d / "procthor/houses").string()) + names + " --json --threads 2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["datasets"].size(), 6u);
  std::map<std::string, int> want = {
      {"ithor", 118}, {"procthor", 50}, {"assets", 109}, {"procthor_more", 659}, {"scannet", 200}, {"spark_dsg", 19}};
  for (const auto& ds : j["datasets"]) {
    const std::string name = ds["dataset"];
    EXPECT_EQ(ds["entry"], ds["categories"]) << name << ": " << ds["fallbacks"].dump();
    if (name != "procthor" && name != "ithor") {
      EXPECT_EQ(ds["categories"], want[name]) << name;
    }
  }
}

// csg-knowledge show and csg-localize use the one resolver: the same name (as a movable target,
// which is what csg-localize resolves), the same category.
TEST(CsgKnowledge, ShowAgreesWithCsgLocalize) {
  for (const char* name : {"pressure cooker", "bottom cabinet", "ramekin", "mugs"}) {
    const RunResult s = run(kn(std::string("show ") + quote(name) + " --role movable --json"));
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const json js = json::parse(s.out);
    const std::string shown =
        js["fallback"] == false ? js["category"].get<std::string>() : js["resolves_to"]["category"].get<std::string>();
    const RunResult l =
        run(quote(tool("csg-localize").string()) + " " + quote((source_dir() / "data/scenes/apartment.json").string()) +
            " -t " + quote(name) + " -q --top 1");
    if (shown.empty()) {  // nothing named: csg-localize refuses the target
      EXPECT_EQ(l.exit_code, 5) << name;
      continue;
    }
    ASSERT_EQ(l.exit_code, 0) << name << ": " << l.err;
    EXPECT_EQ(json::parse(l.out)["target"]["category"], shown) << name;
  }
}

#if CSG_WITH_LLM
/// Answers node and pair prompts with texts that name what was asked.
void answer(int, const httplib::Request& req, httplib::Response& res) {
  const json body = json::parse(req.body);
  const std::string user = body["messages"][1]["content"];
  const bool pair = user.find("Two object categories") != std::string::npos;
  const auto q1 = user.find('"'), q2 = user.find('"', q1 + 1);
  const std::string first = user.substr(q1 + 1, q2 - q1 - 1);
  const json reply = pair ? json{{"geometric", "near " + first}, {"functional", "used with " + first}}
                          : json{{"location", "where a " + first + " is"}, {"usage", "what a " + first + " does"}};
  res.set_content(chat_body(reply.dump()), "application/json");
}

TEST(CsgKnowledge, FillAsksForWhatIsMissing) {
  Files f;
  FakeLlmServer server(answer);
  const std::string out = (f.dir / "filled.json").string(), cache = (f.dir / "cache").string();
  const std::string args = "fill " + quote(f.scene) + " --knowledge " + quote(f.kb) + " --out " + quote(out) +
                           " --llm-base-url " + server.base_url() + " --llm-cache-dir " + quote(cache) +
                           " --llm-max-attempts 1 --llm-timeout 10";
  const RunResult dry = run(kn(args + " --dry-run"));
  ASSERT_EQ(dry.exit_code, 0) << dry.err;
  EXPECT_NE(dry.out.find("would ask 1 categories and 2 pairs"), std::string::npos) << dry.out;
  EXPECT_EQ(server.calls(), 0);
  EXPECT_FALSE(std::filesystem::exists(out));

  const RunResult r = run(kn(args));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(server.calls(), 3);  // mug; chair|mug; dining table|mug
  const auto kb = csg::text::KnowledgeBase::load(out);
  ASSERT_TRUE(kb.has_category("mug"));
  EXPECT_EQ(kb.get_category("mug").location, "where a mug is");
  EXPECT_EQ(kb.get_category("chair").usage, "Sitting.");  // the input's entries are kept
  ASSERT_NE(kb.find_pair("mug", "dining table"), nullptr);
  EXPECT_EQ(kb.find_pair("mug", "dining table")->geometric, "near dining table");
  EXPECT_EQ(kb.pairs().size(), 3u);

  // The filled file covers the scene completely.
  const RunResult c = run(kn("check " + quote(f.scene) + " --knowledge " + quote(out) + " --json"));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(json::parse(c.out)["links"]["covered"], 2);

  // A second run needs no server: every reply is in the cache.
  server.stop();
  const std::string out2 = (f.dir / "filled2.json").string();
  const RunResult again =
      run(kn("fill " + quote(f.scene) + " --knowledge " + quote(f.kb) + " --out " + quote(out2) + " --llm-base-url " +
             server.base_url() + " --llm-cache-dir " + quote(cache) + " --llm-offline"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("3 from the cache"), std::string::npos) << again.out;
  EXPECT_EQ(read_text(out2), read_text(out));
}

TEST(CsgKnowledge, FillFailsCleanlyWhenTheServerFails) {
  Files f;
  FakeLlmServer server([](int, const httplib::Request&, httplib::Response& res) {
    res.set_content(chat_body("this is not JSON"), "application/json");
  });
  const std::string out = (f.dir / "filled.json").string();
  const RunResult r = run(kn("fill " + quote(f.scene) + " --knowledge " + quote(f.kb) + " --out " + quote(out) +
                             " --llm-base-url " + server.base_url() + " --llm-max-attempts 1"));
  EXPECT_EQ(r.exit_code, static_cast<int>(csg::ErrorCode::parse)) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}
#else
TEST(CsgKnowledge, FillSaysTheBuildHasNoLlm) {
  Files f;
  const std::string out = (f.dir / "filled.json").string();
  const RunResult r = run(kn("fill " + quote(f.scene) + " --knowledge " + quote(f.kb) + " --out " + quote(out)));
  EXPECT_EQ(r.exit_code, static_cast<int>(csg::ErrorCode::unsupported)) << r.err;
  EXPECT_NE(r.err.find("CSG_WITH_LLM=OFF"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}
#endif  // CSG_WITH_LLM

TEST(CsgKnowledge, BadInputExitCodes) {
  Files f;
  const std::string k = " --knowledge " + quote(f.kb);
  EXPECT_EQ(run(kn("")).exit_code, 2);       // no subcommand
  EXPECT_EQ(run(kn("pairs")).exit_code, 2);  // no scenes
  EXPECT_EQ(run(kn("pairs " + quote(f.scene) + " --metric far")).exit_code, 2);
  EXPECT_EQ(run(kn("fill " + quote(f.scene) + k)).exit_code, 2);  // no --out
  RunResult r = run(kn("check " + quote((f.dir / "nope.json").string()) + k));
  EXPECT_EQ(r.exit_code, 3) << r.err;  // unreadable scene
  EXPECT_NE(r.err.find("nope.json"), std::string::npos) << r.err;

  const std::string bad_scene = (f.dir / "bad.json").string();
  write_text(bad_scene, R"({"header": {"format": "csg-scene", "version": 1}, "objects": [{"id": 3}]})");
  r = run(kn("pairs " + quote(bad_scene) + k));
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("objects[0]"), std::string::npos) << r.err;

  const std::string bad_kb = (f.dir / "badkb.json").string();
  write_text(
      bad_kb, R"({"format": "csg-knowledge", "version": 1, "categories": {"mug": {"location": 1, "usage": "x"}}})");
  r = run(kn("check " + quote(f.scene) + " --knowledge " + quote(bad_kb)));
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("categories.mug.location"), std::string::npos) << r.err;

  write_text(bad_kb, R"({"format": "csg-knowledge", "version": 7})");
  EXPECT_EQ(run(kn("show mug --knowledge " + quote(bad_kb))).exit_code, 6);
}

}  // namespace
