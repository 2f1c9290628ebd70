// csg-build (and csg-localize) on the formats beyond single JSON documents: JSON Lines of ProcTHOR
// houses (one bad house fails only itself), assets missing from the database, Spark-DSG graphs
// in and out, and the public procthor_more / spark_dsg data (skipped without it).
#include <gtest/gtest.h>
#include <zlib.h>

#include <functional>
#include <sstream>

#include "csg/io/json.hpp"
#include "csg/io/lines.hpp"
#include "csg/io/procthor.hpp"
#include "csg/io/scene_json.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg::test;
using csg::io::json;

std::string build_cmd(const std::string& args) { return quote(tool("csg-build").string()) + " " + args; }

const fs::path kJsonl = source_dir() / "tests/data/jsonl";
const fs::path kSpark = source_dir() / "tests/data/spark_dsg/office_dsg.json";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

TEST(CsgBuildJsonLines, ABadHouseFailsOnlyItself) {
  TempDir tmp;
  const std::string in = (kJsonl / "houses.jsonl").string();
  const RunResult r = run(build_cmd(quote(in) + " -o " + quote((tmp / "out").string()) + " --summary json"));
  EXPECT_EQ(r.exit_code, 1) << r.err;  // a batch in which one input failed
  EXPECT_NE(r.err.find(in + ":3: objects[0].position.x: expected a number, got a string"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 of 3 inputs failed"), std::string::npos) << r.err;
  const auto summaries = lines_of(r.out);
  ASSERT_EQ(summaries.size(), 2u) << r.out;
  const json a = json::parse(summaries[0]), b = json::parse(summaries[1]);
  EXPECT_EQ(a["scene"], "houses:1");
  EXPECT_EQ(a["line"], 1);
  EXPECT_FALSE(a.contains("unknown_assets"));
  EXPECT_EQ(b["scene"], "house-own-id");
  EXPECT_EQ(b["unknown_assets"]["imported"], 2);
  EXPECT_EQ(b["unknown_assets"]["skipped"], 0);
  EXPECT_TRUE(fs::exists(tmp / "out" / "houses_1.json"));
  EXPECT_TRUE(fs::exists(tmp / "out" / "house-own-id.json"));
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(tmp / "out")) files += e.is_regular_file();
  EXPECT_EQ(files, 2u);
  // The flag is written into the scene and read back.
  const csg::Scene s = csg::io::load_scene((tmp / "out" / "house-own-id.json").string());
  EXPECT_TRUE(s.get_object("ObjaLighter|1").asset_unknown);
  EXPECT_FALSE(s.get_object("Dresser|1").asset_unknown);

  // --fail-fast stops at the bad line with its own code.
  const RunResult ff = run(build_cmd(quote(in) + " --fail-fast --summary none"));
  EXPECT_EQ(ff.exit_code, 4) << ff.err;
  // One scene per line cannot go to one .json file.
  const RunResult one = run(build_cmd(quote(in) + " -o " + quote((tmp / "one.json").string())));
  EXPECT_EQ(one.exit_code, 2) << one.err;
  EXPECT_FALSE(fs::exists(tmp / "one.json"));
}

TEST(CsgBuildJsonLines, UnknownAssetOptionAndTextSummary) {
  TempDir tmp;
  // Only the good lines, gzip-compressed, in a folder with its asset database.
  const auto all = lines_of(read_text(kJsonl / "houses.jsonl"));
  ASSERT_EQ(all.size(), 3u);
  const std::string good = all[0] + "\n" + all[2] + "\n";
  gzFile f = gzopen((tmp / "train.jsonl.gz").c_str(), "wb");
  ASSERT_NE(f, nullptr);
  gzwrite(f, good.data(), static_cast<unsigned>(good.size()));
  gzclose(f);
  const std::string db = " --asset-db " + quote((kJsonl / "asset-database.json").string());
  const std::string in = quote((tmp / "train.jsonl.gz").string());
  RunResult r = run(build_cmd(in + db));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("train:1: rooms 1,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("house-own-id: rooms 1, stationary 2, movable 1,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", unknown assets 2 imported, 0 skipped\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("total: 2 scenes"), std::string::npos) << r.out;
  r = run(build_cmd(in + db + " --unknown-assets skip"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("house-own-id: rooms 1, stationary 1, movable 0,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", unknown assets 0 imported, 2 skipped\n"), std::string::npos) << r.out;
  r = run(build_cmd(in + db + " --unknown-assets error"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("train.jsonl.gz:2: objects[0].children[0].assetId: unknown assetId"), std::string::npos)
      << r.err;
  EXPECT_EQ(run(build_cmd(in + db + " --unknown-assets maybe")).exit_code, 2);
  // A folder expands to its JSON Lines files.
  r = run(build_cmd(quote(tmp.path().string()) + db + " --summary none"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CsgBuildSparkDsg, ReadsAndWritesSparkDsg) {
  TempDir tmp;
  const RunResult a = run(build_cmd(quote(kSpark.string()) + " -o " + quote((tmp / "direct.json").string())));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.out.find("office_dsg: rooms 2, stationary 6, movable 2,"), std::string::npos) << a.out;
  // --to spark-dsg, then read back: the same csg-scene file.
  const RunResult w = run(
      build_cmd(quote(kSpark.string()) + " --to spark-dsg -o " + quote((tmp / "dsg").string()) + " --summary none"));
  ASSERT_EQ(w.exit_code, 0) << w.err;
  const fs::path written = tmp / "dsg" / "office_dsg.json";
  ASSERT_TRUE(fs::exists(written));
  EXPECT_TRUE(csg::io::read_json_file(written.string()).contains("SPARK_DSG_header"));
  const RunResult b =
      run(build_cmd(quote(written.string()) + " --format spark-dsg -o " + quote((tmp / "again.json").string())));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(read_text(tmp / "direct.json"), read_text(tmp / "again.json"));
  // A label file that names the objects otherwise wins over the graph's own label space.
  write_text(tmp / "labels.csv", "label,name\n1,desk\n");
  const RunResult l = run(build_cmd(quote(kSpark.string()) + " --labels " + quote((tmp / "labels.csv").string()) +
                                    " -o " + quote((tmp / "relabelled.json").string())));
  ASSERT_EQ(l.exit_code, 0) << l.err;
  EXPECT_EQ(csg::io::load_scene((tmp / "relabelled.json").string()).get_object("table_1").category, "desk");
}

// ---- public data ------------------------------------------------------------------------------------

TEST(CsgBuildData, EveryProcthorMoreFileRefusesNoHouse) {
  CSG_REQUIRE_DATA("procthor_more");
  const auto db = csg::io::AssetDatabase::load((data_dir() / "procthor/asset-database.json").string());
  for (const char* rel :
      {"roseh-ai2-tiny/tiny-train.jsonl.gz", "roseh-ai2-tiny/tiny-val.jsonl.gz", "roseh-ai2-tiny/tiny-test.jsonl.gz",
          "roseh-ai2-objaverse-tiny/train.jsonl.gz", "roseh-ai2-objaverse-tiny/val.jsonl.gz",
          "roseh-ai2-objaverse-tiny/test.jsonl.gz", "ram81-1k/train.jsonl.gz", "ram81-1k/val.jsonl.gz"}) {
    SCOPED_TRACE(rel);
    const fs::path f = data_dir() / "procthor_more" / rel;
    // Independent: houses and unknown assetIds of the raw lines.
    std::size_t houses = 0, unknown = 0;
    csg::io::LineReader in(f.string());
    std::string line;
    while (in.next(line)) {
      if (line.empty()) continue;
      ++houses;
      std::function<void(const json&)> walk = [&](const json& o) {
        unknown += !db.has(o.at("assetId").get<std::string>());
        if (o.contains("children"))
          for (const json& c : o["children"]) walk(c);
      };
      const json house = json::parse(line);
      for (const json& o : house.at("objects")) walk(o);
    }
    // No --asset-db: the one of the public data layout (procthor/ beside procthor_more/) is found.
    const RunResult r = run(build_cmd(quote(f.string()) + " --summary json"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    const auto summaries = lines_of(r.out);
    EXPECT_EQ(summaries.size(), houses);
    std::size_t imported = 0;
    for (const auto& s : summaries) {
      const json j = json::parse(s);
      if (j.contains("unknown_assets")) imported += j["unknown_assets"]["imported"].get<std::size_t>();
    }
    EXPECT_EQ(imported, unknown);
  }
}

TEST(CsgLocalizeData, AnswersOnTheSparkDsgExamples) {
  CSG_REQUIRE_DATA("spark_dsg/apartment_dsg.json");
  const fs::path dir = data_dir() / "spark_dsg";
  const std::string labels = (dir / "label_spaces/uhumans2_apartment_label_space.yaml").string();
  for (const char* name : {"apartment_dsg.json", "apartment_igx_dsg.json"}) {
    SCOPED_TRACE(name);
    const RunResult r = run(quote(tool("csg-localize").string()) + " " + quote((dir / name).string()) + " --labels " +
                            quote(labels) + " -t book --top 3 -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json j = json::parse(r.out);
    ASSERT_TRUE(j.contains("items")) << r.out;
    ASSERT_FALSE(j["items"].empty());
    // The ranked items carry the label space's names, not label numbers.
    for (const json& it : j["items"])
      EXPECT_EQ(it["category"].get<std::string>().rfind("label_", 0), std::string::npos) << it;
    EXPECT_FALSE(j["goal"].is_null()) << r.out;
  }
}

}  // namespace

namespace {

const fs::path kHousekeep = source_dir() / "tests/data/housekeep/val_Tiny_0_int.json";

// csg-build reads a Housekeep episode file (plain or gzip-compressed) and writes one csg-scene
// per episode, which reads back with its acceptable items.
TEST(CsgBuildHousekeep, OneSceneFilePerEpisode) {
  TempDir tmp;
  const fs::path gz = tmp / "val_Tiny_0_int.json.gz";
  ASSERT_EQ(run("gzip -c " + quote(kHousekeep.string()) + " > " + quote(gz.string())).exit_code, 0);
  for (const fs::path& in : {kHousekeep, gz}) {
    const fs::path out = tmp / ("out-" + in.extension().string().substr(1));
    const RunResult r = run(build_cmd(quote(in.string()) + " -o " + quote(out.string()) + " --summary json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto summaries = lines_of(r.out);
    ASSERT_EQ(summaries.size(), 2u) << r.out;
    EXPECT_EQ(json::parse(summaries[0])["scene"], "Tiny_0/ep0");
    EXPECT_EQ(json::parse(summaries[1])["scene"], "Tiny_0/ep7");
    const csg::Scene s = csg::io::load_scene((out / "Tiny_0_ep0.json").string());
    EXPECT_EQ(s.source, "housekeep");
    EXPECT_EQ(s.get_object("mug_1").acceptable,
        (std::vector<std::string>{"kitchen_0-counter_2_0", "kitchen_0-bottom_cabinet_7_0"}));
    EXPECT_TRUE(fs::exists(out / "Tiny_0_ep7.json"));
  }
  // One episode of the file: --episodes 0 (episodes 0..0).
  const RunResult one = run(build_cmd(quote(kHousekeep.string()) + " --episodes 0 --summary json"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(lines_of(one.out).size(), 1u) << one.out;
}

TEST(CsgBuildHousekeep, PublicValFile) {
  CSG_REQUIRE_DATA("housekeep/episodes/val_Ihlen_1_int.json.gz");
  TempDir tmp;
  const fs::path in = data_dir() / "housekeep/episodes/val_Ihlen_1_int.json.gz";
  const RunResult r = run(build_cmd(quote(in.string()) + " -o " + quote((tmp / "out").string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("total: 200 scenes, rooms 1600, stationary 16848, movable 1694"), std::string::npos) << r.out;
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(tmp / "out")) files += e.is_regular_file();
  EXPECT_EQ(files, 200u);
}

}  // namespace
