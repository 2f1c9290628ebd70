// csg-build end to end: summaries, outputs, and malformed inputs rejected with a documented exit
// code, a message naming the file and the field, and no output file left behind.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "csg/io/json.hpp"
#include "csg/io/scene_json.hpp"
#include "csg/model/cpu.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg::test;

std::string build_cmd(const std::string& args) { return quote(tool("csg-build").string()) + " " + args; }

const std::string kGood = R"({"header": {"format": "csg-scene", "version": 1},
  "objects": [
    {"id": "t", "category": "DiningTable", "role": "stationary", "box": {"center": [0, 0, 0.4], "size": [1, 1, 0.8]}},
    {"id": "c", "category": "Chair", "role": "stationary", "box": {"center": [0.8, 0, 0.45], "size": [0.4, 0.4, 0.9]}},
    {"id": "m", "category": "Mug", "role": "movable", "parent": "t", "relation": "on",
     "box": {"center": [0, 0, 0.85], "size": [0.1, 0.1, 0.1]}}]})";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

TEST(CsgBuild, PrintsVersion) {
  const RunResult r = run(build_cmd("--version"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("libcsg"), std::string::npos);
  EXPECT_NE(r.out.find("0."), std::string::npos);
}

// The version names the kernel variant in use; CSG_CPU caps it (csg/model/cpu.hpp): a level the
// CPU lacks falls to the best one below, another architecture's level to baseline, a name that
// is no level is ignored.
TEST(CsgBuild, VersionNamesTheKernelsThatCsgCpuCaps) {
  using csg::model::CpuLevel;
  const auto kernels_of = [](const std::string& env) {
    const RunResult r = run("env " + env + " " + build_cmd("--version"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const auto pos = r.out.find("model kernels: ");
    return pos == std::string::npos ? std::string("(none in: " + r.out + ")")
                                    : r.out.substr(pos + 15, r.out.find_first_of(" \n", pos + 15) - pos - 15);
  };
  std::string best = "baseline";
#if defined(__x86_64__)
  if (csg::model::cpu_supports(CpuLevel::avx2)) best = "avx2";
  if (csg::model::cpu_supports(CpuLevel::avx512)) best = "avx512";
  EXPECT_EQ(kernels_of("CSG_CPU=neon"), "baseline");
  EXPECT_EQ(kernels_of("CSG_CPU=avx2"), csg::model::cpu_supports(CpuLevel::avx2) ? "avx2" : "baseline");
#elif defined(__aarch64__)
  best = "neon";
  EXPECT_EQ(kernels_of("CSG_CPU=avx512"), "baseline");
#endif
  EXPECT_EQ(kernels_of("-u CSG_CPU"), best);
  EXPECT_EQ(kernels_of("CSG_CPU=no-such-isa"), best);
  EXPECT_EQ(kernels_of("CSG_CPU=baseline"), "baseline");
}

TEST(CsgBuild, SummarisesTheExampleScene) {
  const RunResult r = run(build_cmd(quote((source_dir() / "data/scenes/apartment.json").string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("apartment: rooms 4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("movable 20"), std::string::npos) << r.out;
}

TEST(CsgBuild, WritesSceneAndGraph) {
  TempDir tmp;
  write_text(tmp / "in.json", kGood);
  const RunResult r = run(build_cmd(quote((tmp / "in.json").string()) + " -o " + quote((tmp / "out.json").string()) +
                                    " --graph " + quote((tmp / "g.json").string()) + " --summary json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = csg::io::parse_json(r.out, "stdout");
  EXPECT_EQ(summary["stationary"], 2);
  EXPECT_EQ(summary["movable"], 1);
  EXPECT_EQ(summary["edges"], 1);  // table-chair: 0.8 m apart
  const csg::Scene s = csg::io::load_scene((tmp / "out.json").string());
  EXPECT_EQ(s.objects.size(), 3u);
  const auto g = csg::io::read_json_file((tmp / "g.json").string());
  EXPECT_EQ(g["header"]["format"], "csg-graph");
  ASSERT_EQ(g["targets"].size(), 1u);
  // The mug is on the table (receptacle) and 0.96 m from the chair's centre (distance).
  EXPECT_EQ(g["targets"][0]["links"].size(), 2u);
}

// A known movable object (scene field `known`) is a graph node after the stationary items, marked
// by its type; the ground truth still links it to the stationary items only.
TEST(CsgBuild, GraphHasTheKnownMovableObjects) {
  TempDir tmp;
  write_text(tmp / "in.json", replace(kGood, "\"relation\": \"on\",", "\"relation\": \"on\", \"known\": true,"));
  const RunResult r = run(build_cmd(
      quote((tmp / "in.json").string()) + " --graph " + quote((tmp / "g.json").string()) + " --summary none"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto g = csg::io::read_json_file((tmp / "g.json").string());
  ASSERT_EQ(g["nodes"].size(), 3u);
  EXPECT_FALSE(g["nodes"][0].contains("type"));
  EXPECT_EQ(g["nodes"][2]["id"], "m");
  EXPECT_EQ(g["nodes"][2]["type"], "known_movable");
  ASSERT_EQ(g["targets"].size(), 1u);
  for (const auto& l : g["targets"][0]["links"]) EXPECT_LT(l["node"].get<int>(), 2) << l;
  EXPECT_EQ(g["targets"][0]["links"].size(), 2u);
}

struct BadCase {
  const char* name;
  std::string text;
  int exit_code;
  const char* field;    // must appear in the message
  const char* problem;  // must appear in the message
};

TEST(CsgBuild, RejectsMalformedInputsWithoutOutput) {
  const std::vector<BadCase> cases = {{"truncated", kGood.substr(0, kGood.size() / 2), 4, "", "malformed JSON"},
      {"wrong_type", replace(kGood, R"("size": [1, 1, 0.8])", R"("size": "big")"), 4, "objects[0].box.size",
          "expected an array of 3 numbers"},
      {"overflow", replace(kGood, "0.45]", "1e999]"), 5, "", "number out of range"},
      {"negative_size", replace(kGood, "[1, 1, 0.8]", "[1, -1, 0.8]"), 5, "objects[0].box.size", ">= 0"},
      {"duplicate_id", replace(kGood, R"("id": "c")", R"("id": "t")"), 5, "objects[1].id", "duplicate object id"},
      {"missing_parent", replace(kGood, R"("parent": "t")", R"("parent": "shelf")"), 5, "objects[2].parent",
          "does not exist"},
      {"parent_cycle",
          replace(replace(kGood, R"("role": "stationary", "box": {"center": [0, 0, 0.4])",
                      R"("role": "stationary", "parent": "c", "relation": "on", "box": {"center": [0, 0, 0.4])"),
              R"("role": "stationary", "box": {"center": [0.8)",
              R"("role": "stationary", "parent": "t", "relation": "on", "box": {"center": [0.8)"),
          5, ".parent", "cycle"},
      {"other_version", replace(kGood, R"("version": 1)", R"("version": 7)"), 6, "header.version", "not supported"},
      {"not_a_scene", R"({"hello": "world"})", 10, "", "not a known scene format"},
      {"not_utf8", "{\"header\": \"\xc3\x28\"}", 4, "", "UTF-8"}, {"empty", "", 4, "", "empty"}};
  for (const BadCase& c : cases) {
    TempDir tmp;
    const std::string in = (tmp / (std::string(c.name) + ".json")).string();
    write_text(in, c.text);
    const std::string out = (tmp / "out.json").string();
    const RunResult r = run(build_cmd(quote(in) + " -o " + quote(out)));
    EXPECT_EQ(r.exit_code, c.exit_code) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(in), std::string::npos) << c.name << " message lacks the file: " << r.err;
    EXPECT_NE(r.err.find(c.field), std::string::npos) << c.name << " message lacks the field: " << r.err;
    EXPECT_NE(r.err.find(c.problem), std::string::npos) << c.name << " message lacks the problem: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name << " left an output file";
    std::size_t leftovers = 0;
    for (const auto& e : fs::directory_iterator(tmp.path()))
      leftovers += e.path().filename().string() != fs::path(in).filename().string();
    EXPECT_EQ(leftovers, 0u) << c.name << " left a temporary file";
  }
}

TEST(CsgBuild, MissingFileIsAnIoError) {
  const RunResult r = run(build_cmd("/nonexistent/scene.json"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("/nonexistent/scene.json"), std::string::npos);
}

TEST(CsgBuild, BatchKeepsGoodInputsAndFailsAtTheEnd) {
  TempDir tmp;
  fs::create_directory(tmp / "in");
  write_text(tmp / "in" / "a.json", kGood);
  write_text(tmp / "in" / "b.json", kGood.substr(0, 40));
  write_text(tmp / "in" / "c.json", replace(kGood, R"("id": "m")", R"("id": "mug")"));
  const std::string out = (tmp / "out").string();
  const RunResult r = run(build_cmd(quote((tmp / "in").string()) + " -o " + quote(out)));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("1 of 3 inputs failed"), std::string::npos) << r.err;
  // Scenes without an id are named after their files: both good inputs produce their own output.
  EXPECT_TRUE(fs::exists(fs::path(out) / "a.json"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "c.json"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "b.json"));
  // --fail-fast stops at the bad one and returns its own code.
  const RunResult ff = run(build_cmd(quote((tmp / "in").string()) + " --fail-fast --summary none"));
  EXPECT_EQ(ff.exit_code, 4) << ff.err;
}

TEST(CsgBuild, UsageErrorsExitWith2) {
  EXPECT_EQ(run(build_cmd("")).exit_code, 2);
  EXPECT_EQ(run(build_cmd("x.json --metric manhattan")).exit_code, 2);
}

}  // namespace

namespace {

// A ScanNet scan folder (the fixture of tests/data/scannet) with its PLY replaced.
struct ScanCopy {
  TempDir tmp;
  fs::path scan;
  explicit ScanCopy(const std::function<std::string(std::string)>& edit_ply) {
    const fs::path src = source_dir() / "tests/data/scannet/scene0999_00";
    scan = tmp / "scene0999_00";
    fs::create_directory(scan);
    for (const auto& e : fs::directory_iterator(src)) fs::copy_file(e.path(), scan / e.path().filename());
    const fs::path ply = scan / "scene0999_00_vh_clean_2.ply";
    write_text(ply, edit_ply(read_text(ply)));
  }
  std::string cmd(const std::string& extra) const {
    return build_cmd(quote(scan.string()) + " --scannet-labels " +
                     quote((source_dir() / "tests/data/scannet/scannetv2-labels.fixture.tsv").string()) + " " + extra);
  }
};

TEST(CsgBuild, ImportsTheScanNetFixture) {
  ScanCopy s([](std::string ply) { return ply; });
  const RunResult r = run(s.cmd("-o " + quote((s.tmp / "out.json").string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("scene0999_00: rooms 1"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(s.tmp / "out.json"));
}

TEST(CsgBuild, PlyWhoseHeaderLiesIsRejected) {
  // A header claiming 10^12 vertices: refused before any allocation, as a limit.
  ScanCopy huge([](std::string ply) {
    const auto pos = ply.find("element vertex 80");
    ply.replace(pos, 17, "element vertex 1000000000000");
    return ply;
  });
  const std::string out = (huge.tmp / "out.json").string();
  RunResult r = run(huge.cmd("-o " + quote(out)));
  EXPECT_EQ(r.exit_code, 7) << r.err;
  EXPECT_NE(r.err.find("_vh_clean_2.ply"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("vertex"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // A header whose counts exceed the bytes that follow it: a truncated file.
  ScanCopy cut([](std::string ply) { return ply.substr(0, ply.size() - 500); });
  r = run(cut.cmd("-o " + quote((cut.tmp / "out.json").string())));
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("_vh_clean_2.ply"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(cut.tmp / "out.json"));
}

}  // namespace
