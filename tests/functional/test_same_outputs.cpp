// csg-localize and csg-search give the outputs recorded in tests/data/golden/ (made with the tools
// as they were before csg::Localizer and search/runner.hpp took over their work): the same JSON
// tree, strings, integers, orders and rankings; real numbers within 1e-6 relative, because the
// run-time-dispatched float kernels (AVX2 / AVX-512 FMA, csg/model/cpu.hpp) round differently
// from the Eigen products the files were made with. The search outputs, whose numbers are rounded
// (lengths to 0.1 mm, SPL to 1e-6), are compared byte for byte. A change that moves a likelihood,
// a region, a goal or an episode fails here; update the golden files only for a change that is
// meant to change results, and say so in its commit.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "csg_test.hpp"

namespace {

using namespace csg::test;

std::string golden(const std::string& name) { return read_text(source_dir() / "tests/data/golden" / name); }
std::string apartment() { return quote((source_dir() / "data/scenes/apartment.json").string()); }
std::string model() { return quote((source_dir() / "data/models/csg-tl.csgm").string()); }

// Every difference between `got` and `want` at `path`, numbers compared to `rel` relative.
void json_near(const nlohmann::json& got, const nlohmann::json& want, double rel, const std::string& path) {
  if (got.is_number_float() || want.is_number_float()) {
    ASSERT_TRUE(got.is_number() && want.is_number()) << path << ": " << got << " vs " << want;
    const double g = got.get<double>(), w = want.get<double>();
    EXPECT_LE(std::abs(g - w), rel * std::max(1.0, std::abs(w))) << path << ": " << g << " vs " << w;
    return;
  }
  ASSERT_EQ(got.type(), want.type()) << path << ": " << got << " vs " << want;
  if (got.is_object()) {
    ASSERT_EQ(got.size(), want.size()) << path;
    for (auto it = want.begin(); it != want.end(); ++it) {
      ASSERT_TRUE(got.contains(it.key())) << path << "." << it.key() << " missing";
      json_near(got[it.key()], it.value(), rel, path + "." + it.key());
    }
  } else if (got.is_array()) {
    ASSERT_EQ(got.size(), want.size()) << path;
    for (std::size_t i = 0; i < got.size(); ++i) json_near(got[i], want[i], rel, path + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(got, want) << path;
  }
}

// One JSON document or JSON Lines, each line compared as above.
void expect_json_lines_near(const std::string& got, const std::string& want) {
  std::istringstream g(got), w(want);
  std::string gl, wl;
  std::size_t n = 0;
  if (!got.empty() && got.front() == '{' && got.find("\n}") != std::string::npos) {  // one pretty document
    json_near(nlohmann::json::parse(got), nlohmann::json::parse(want), 1e-6, "$");
    return;
  }
  while (std::getline(w, wl)) {
    ASSERT_TRUE(static_cast<bool>(std::getline(g, gl))) << "line " << n + 1 << " missing";
    json_near(nlohmann::json::parse(gl), nlohmann::json::parse(wl), 1e-6, "line " + std::to_string(++n));
  }
  EXPECT_FALSE(static_cast<bool>(std::getline(g, gl))) << "extra line: " << gl;
}

}  // namespace

TEST(SameOutputs, LocalizeOneRequest) {
  const RunResult r = run(quote(tool("csg-localize").string()) + " " + apartment() +
                          " -t 'the remote I left in the living room' -q --wordnet none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_json_lines_near(r.out, golden("localize-apartment.json"));
}

TEST(SameOutputs, LocalizeSeveralTargets) {
  const RunResult r = run(
      quote(tool("csg-localize").string()) + " " + apartment() + " -t mug -t book -t pillow -q --wordnet none --top 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_json_lines_near(r.out, golden("localize-apartment-batch.jsonl"));
}

TEST(SameOutputs, SearchEpisodesAndSummary) {
  TempDir dir;
  const RunResult r =
      run(quote(tool("csg-search").string()) + " " + apartment() + " --policies csg-os,frontier,random --model " +
          model() + " --episodes-per-scene 3 --quiet --wordnet none --out " + quote((dir / "e.jsonl").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, golden("search-apartment.md"));
  EXPECT_EQ(read_text(dir / "e.jsonl"), golden("search-apartment.jsonl"));
}
