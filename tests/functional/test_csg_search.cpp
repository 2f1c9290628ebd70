// csg-search end to end on the shipped example apartment and a tiny kitchen: the JSON lines, the
// summary table, the SVG, identical results on any number of threads, a csg-os run with a
// random-init model (plumbing only), and bad options rejected with exit code 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "csg/io/json.hpp"
#include "csg/model/weights_file.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg::test;

std::string search_cmd(const std::string& args) { return quote(tool("csg-search").string()) + " --quiet " + args; }

std::string apartment() { return quote((source_dir() / "data/scenes/apartment.json").string()); }

// A 5 m × 4 m kitchen: a table with a mug on it, a counter with a knife.
std::string kitchen() {
  return R"({"header": {"format": "csg-scene", "version": 1}, "scene": {"id": "tiny-kitchen"},
  "rooms": [{"id": "k", "type": "kitchen", "polygon": [[0, 0], [5, 0], [5, 4], [0, 4]]}],
  "objects": [
    {"id": "t", "category": "DiningTable", "role": "stationary", "room": "k", "box": {"center": [3.5, 2, 0.4], "size": [1, 1, 0.8]}},
    {"id": "k1", "category": "CounterTop", "role": "stationary", "room": "k", "box": {"center": [0.5, 3.5, 0.45], "size": [1, 0.6, 0.9]}},
    {"id": "m", "category": "Mug", "role": "movable", "room": "k", "parent": "t", "relation": "on",
     "box": {"center": [3.5, 2.1, 0.85], "size": [0.1, 0.1, 0.1]}},
    {"id": "n", "category": "Knife", "role": "movable", "room": "k", "parent": "k1", "relation": "on",
     "box": {"center": [0.5, 3.5, 0.92], "size": [0.3, 0.05, 0.02]}}]})";
}

std::vector<csg::io::json> lines_of(const fs::path& p) {
  std::vector<csg::io::json> out;
  std::istringstream in(read_text(p));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(csg::io::parse_json(line, p.string()));
  return out;
}

}  // namespace

TEST(CsgSearch, EpisodesTableAndSvg) {
  TempDir tmp;
  const fs::path out = tmp / "episodes.jsonl", svg = tmp / "traj.svg", md = tmp / "summary.md";
  const RunResult r =
      run(search_cmd("--policies frontier,random --episodes-per-scene 3 --seed 4 --out " + quote(out.string()) +
                     " --svg " + quote(svg.string()) + " --summary " + quote(md.string()) + " " + apartment()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(out);
  ASSERT_EQ(lines.size(), 6u);  // 3 episodes × 2 policies
  for (const auto& j : lines) {
    for (const char* key : {"scene", "target", "policy", "success", "steps", "path_length", "shortest_path_length"})
      EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["room_type"], "house");  // the apartment has four rooms
    EXPECT_LE(j["steps"].get<int>(), 500);
    EXPECT_GT(j["shortest_path_length"].get<double>(), 0.0);
    if (!j["success"].get<bool>()) {
      EXPECT_EQ(j["spl"].get<double>(), 0.0);
    }
  }
  // Both policies ran the same episodes.
  EXPECT_EQ(lines[0]["target"], lines[1]["target"]);
  EXPECT_EQ(lines[0]["start"], lines[1]["start"]);
  EXPECT_NE(r.out.find("| room type | episodes | frontier SR % | frontier SPL % | random SR % | random SPL % |"),
      std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| house | 3 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| all | 3 |"), std::string::npos) << r.out;
  EXPECT_EQ(read_text(md), r.out);
  const std::string s = read_text(svg);
  EXPECT_NE(s.find("<svg"), std::string::npos);
  EXPECT_NE(s.find("<polyline"), std::string::npos);
}

TEST(CsgSearch, SameResultsOnAnyNumberOfThreads) {
  TempDir tmp;
  write_text(tmp / "kitchen.json", kitchen());
  const std::string inputs = quote((tmp / "kitchen.json").string()) + " " + apartment();
  const fs::path a = tmp / "a.jsonl", b = tmp / "b.jsonl";
  const std::string common = "--policies frontier,random --episodes-per-scene 2 --miss-prob 0.2 ";
  const RunResult r1 = run(search_cmd(common + "--threads 1 --out " + quote(a.string()) + " " + inputs));
  const RunResult r2 = run(search_cmd(common + "--threads 2 --out " + quote(b.string()) + " " + inputs));
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(read_text(a), read_text(b));
  EXPECT_EQ(r1.out, r2.out);
  EXPECT_EQ(lines_of(a).size(), 8u);
  EXPECT_NE(r1.out.find("| kitchen | 2 |"), std::string::npos) << r1.out;
}

TEST(CsgSearch, CsgOsRunsWithARandomModel) {
  const fs::path vectors = source_dir() / "data/vectors/glove-wink-100d-q8.csgv";
  const fs::path cats = source_dir() / "data/knowledge/categories.json",
                 pairs = source_dir() / "data/knowledge/pairs.json";
  if (!fs::exists(vectors) || !fs::exists(cats) || !fs::exists(pairs))
    GTEST_SKIP() << "shipped vectors / knowledge missing";
  TempDir tmp;
  const auto kb = csg::text::KnowledgeBundle::load(vectors.string(), {cats.string(), pairs.string()});
  const csg::model::FeatureOptions fo;
  const csg::model::FeatureBuilder fb(kb->kb, *kb->encoder, fo);
  csg::model::Model m(fb.model_config());
  m.init_random(3);
  const fs::path weights = tmp / "random.csgm";
  csg::model::save_model(weights.string(), m, fo.to_json(), {});
  write_text(tmp / "kitchen.json", kitchen());
  const fs::path out = tmp / "e.jsonl";
  const RunResult r = run(search_cmd("--policies csg-os,frontier --episodes-per-scene 2 --model " +
                                     quote(weights.string()) + " --vectors " + quote(vectors.string()) +
                                     " --knowledge " + quote(cats.string()) + " " + quote(pairs.string()) + " --out " +
                                     quote(out.string()) + " " + quote((tmp / "kitchen.json").string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(out);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0]["policy"], "csg-os");
  EXPECT_EQ(lines[1]["policy"], "frontier");
}

TEST(CsgSearch, BadOptionsAreUsageErrors) {
  RunResult r = run(search_cmd("--policies teleport " + apartment()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--policies"), std::string::npos) << r.err;
  // A policy twice would double its column and its episodes; a seed out of range or negative
  // became 2^64 - 1; a shard of -18446744073709551615/2 wrapped to 1/2.
  r = run(search_cmd("--policies frontier,frontier " + apartment()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("given twice"), std::string::npos) << r.err;
  for (const char* seed : {"-1", "18446744073709551616", "99999999999999999999999", "1e30", "+3", "0x10"}) {
    r = run(search_cmd("--policies frontier --seed " + std::string(seed) + " " + apartment()));
    EXPECT_EQ(r.exit_code, 2) << seed;
    EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
  }
  r = run(search_cmd("--policies frontier --seed 18446744073709551615 --episodes-per-scene 1 " + apartment()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = run(search_cmd("--policies frontier --shard -18446744073709551615/2 " + apartment()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  r = run(search_cmd("--policies frontier --episodes-per-scene 0 " + apartment()));
  EXPECT_EQ(r.exit_code, 2);
  TempDir tmp;
  write_text(tmp / "broken.json", "{\"header\": ");
  r = run(search_cmd("--policies frontier " + quote((tmp / "broken.json").string())));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("broken.json"), std::string::npos) << r.err;
}

namespace {

// csg-search with no option beyond the scene runs its default policies with the shipped model,
// no-commonsense model and prior, as csg-localize uses the shipped model (it failed with "the
// csg-os policy needs --model").
TEST(CsgSearch, WorksWithNoOptionBeyondTheScene) {
  const RunResult r = run(search_cmd("--episodes-per-scene 1 " + apartment()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* p : {"csg-os SR %", "csg-os-nocs SR %", "statistical SR %", "frontier SR %", "random SR %"})
    EXPECT_NE(r.out.find(p), std::string::npos) << p << "\n" << r.out;
}

// The summary's total row is "all": a scene whose room type is "all" made two such rows, and a
// room type with an ESC or a newline reached the terminal raw.
TEST(CsgSearch, RoomTypeAllIsRefusedAndControlCharactersNeverReachTheTable) {
  TempDir tmp;
  std::string all = kitchen();
  all.replace(all.find(R"("type": "kitchen")"), 17, R"("type": "all")");
  write_text(tmp / "all.json", all);
  RunResult r = run(search_cmd("--policies frontier --episodes-per-scene 1 " + quote((tmp / "all.json").string())));
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_NE(r.err.find("rooms[0].type"), std::string::npos) << r.err;
  std::string esc = kitchen();
  esc.replace(esc.find(R"("type": "kitchen")"), 17, R"("type": "kit\u001b[31mchen\nfake | row")");
  write_text(tmp / "esc.json", esc);
  r = run(search_cmd("--policies frontier --episodes-per-scene 1 " + quote((tmp / "esc.json").string()) +
                     " --summary " + quote((tmp / "sum.md").string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("kit\\x1b[31mchen\\x0afake_\\|_row"), std::string::npos) << r.out;
  EXPECT_EQ(read_text(tmp / "sum.md"), r.out);
  // An episode file whose room type is "all" cannot be summarized either.
  write_text(tmp / "eps.jsonl",
      R"({"room_type": "all", "policy": "frontier", "success": true, "shortest_path_length": 1, "path_length": 2})"
      "\n");
  r = run(search_cmd("--summarize " + quote((tmp / "eps.jsonl").string())));
  EXPECT_EQ(r.exit_code, 5) << r.err;
}

}  // namespace
