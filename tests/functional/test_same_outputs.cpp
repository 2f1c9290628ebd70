// csg-localize and csg-search give, byte for byte, the outputs recorded in tests/data/golden/
// (made with the tools as they were before csg::Localizer and search/runner.hpp took over their
// work). A change that moves a likelihood, a region, a goal or an episode fails here; update the
// golden files only for a change that is meant to change results, and say so in its commit.
#include <gtest/gtest.h>

#include "csg_test.hpp"

namespace {

using namespace csg::test;

std::string golden(const std::string& name) { return read_text(source_dir() / "tests/data/golden" / name); }
std::string apartment() { return quote((source_dir() / "data/scenes/apartment.json").string()); }
std::string model() { return quote((source_dir() / "data/models/csg-tl.csgm").string()); }

}  // namespace

TEST(SameOutputs, LocalizeOneRequest) {
  const RunResult r = run(quote(tool("csg-localize").string()) + " " + apartment() +
                          " -t 'the remote I left in the living room' -q --wordnet none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, golden("localize-apartment.json"));
}

TEST(SameOutputs, LocalizeSeveralTargets) {
  const RunResult r = run(quote(tool("csg-localize").string()) + " " + apartment() +
                          " -t mug -t book -t pillow -q --wordnet none --top 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, golden("localize-apartment-batch.jsonl"));
}

TEST(SameOutputs, SearchEpisodesAndSummary) {
  TempDir dir;
  const RunResult r = run(quote(tool("csg-search").string()) + " " + apartment() +
                          " --policies csg-os,frontier,random --model " + model() +
                          " --episodes-per-scene 3 --quiet --wordnet none --out " + quote((dir / "e.jsonl").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, golden("search-apartment.md"));
  EXPECT_EQ(read_text(dir / "e.jsonl"), golden("search-apartment.jsonl"));
}
