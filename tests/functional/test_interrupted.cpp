// "Nothing lost": a batch run killed mid-way (SIGKILL, no chance to clean up) leaves every output
// either as it was before or complete — never half-written — because tools write to a temporary
// file in the same folder and rename it.
#include <gtest/gtest.h>

#include <algorithm>

#include "csg/error.hpp"
#include "csg/io/scene_json.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg::test;

// A scene with many items, so that each output takes a moment to write.
std::string big_scene(int n) {
  std::string s = R"({"header": {"format": "csg-scene", "version": 1}, "objects": [)";
  for (int i = 0; i < n; ++i) {
    if (i) s += ",";
    s += R"({"id": "t)" + std::to_string(i) +
         R"(", "category": "DiningTable", "role": "stationary", "box": {"center": [)" + std::to_string(i % 40) + ", " +
         std::to_string(i / 40) + R"(, 0.4], "size": [0.5, 0.5, 0.8]}})";
  }
  return s + "]}";
}

}  // namespace

TEST(Interrupted, KilledBatchLeavesOldOrCompleteOutputs) {
  TempDir tmp;
  const fs::path in = tmp.path() / "in", out = tmp.path() / "out";
  fs::create_directories(in);
  fs::create_directories(out);
  const std::string scene = big_scene(400);
  constexpr int kScenes = 400;
  for (int i = 0; i < kScenes; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "s%03d", i);
    write_text(in / (std::string(name) + ".json"), scene);
    write_text(out / (std::string(name) + ".json"), "OLD\n");
  }
  int interrupted = 0;
  // Kill at several moments; each run starts from the state the previous one left.
  for (const char* after : {"0.05", "0.3", "1.0"}) {
    const RunResult r = run("timeout -s KILL " + std::string(after) + " " + quote(tool("csg-build").string()) + " " +
                            quote(in.string()) + " --threads 2 --summary none -o " + quote(out.string()));
    if (r.exit_code != 0) ++interrupted;
    int old = 0, complete = 0;
    for (int i = 0; i < kScenes; ++i) {
      char name[16];
      std::snprintf(name, sizeof name, "s%03d", i);
      const fs::path f = out / (std::string(name) + ".json");
      ASSERT_TRUE(fs::exists(f)) << f;
      if (read_text(f) == "OLD\n") {
        ++old;
        continue;
      }
      // Anything else must be the whole new scene.
      EXPECT_NO_THROW({
        const csg::Scene s = csg::io::load_scene(f.string());
        EXPECT_EQ(s.objects.size(), 400u) << f;
      }) << f;
      ++complete;
    }
    EXPECT_EQ(old + complete, kScenes);
  }
  // At least the first run must really have been cut off for the test to mean anything.
  EXPECT_GE(interrupted, 1);
}

TEST(Determinism, CsgBuildOutputsDoNotDependOnThreads) {
  TempDir tmp;
  const fs::path in = tmp.path() / "in";
  fs::create_directories(in);
  for (int i = 0; i < 12; ++i) write_text(in / ("s" + std::to_string(i) + ".json"), big_scene(30 + 7 * i));
  std::vector<std::string> outs;
  for (const char* threads : {"1", "2"}) {
    const fs::path out = tmp.path() / (std::string("out") + threads);
    const RunResult r = run(quote(tool("csg-build").string()) + " " + quote(in.string()) + " --threads " + threads +
                            " -o " + quote(out.string()) + " --graph " + quote(out.string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::string all = r.out;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(out)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) all += f.filename().string() + "\n" + read_text(f);
    outs.push_back(all);
  }
  EXPECT_EQ(outs[0], outs[1]);
  EXPECT_NE(outs[0].find("edges"), std::string::npos);
}
