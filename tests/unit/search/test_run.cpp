// run_scene_episodes: the episodes of a scene for a set of policies, as the hand-written loop
// (episodes, then one Simulator + SearchLoop per policy) that csg-search used to run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "csg/error.hpp"
#include "csg/search/policies.hpp"
#include "csg/search/runner.hpp"
#include "test_support_search.hpp"

using namespace csg;
using namespace csg::search;
using namespace csg::search::testing;

namespace {

Scene table_scene() {
  Scene s = room_scene();
  s.objects.push_back(furniture("table", "DiningTable", 4.0, 1.5, 4.6, 2.5, 0.75));
  Object apple = movable("apple", "Apple", 4.3, 2.0);
  apple.parent = "table";
  apple.relation = Relation::on;
  s.objects.push_back(apple);
  s.reindex();
  return s;
}

}  // namespace

TEST(SearchRun, SameRunsAsTheHandWrittenLoop) {
  const Scene s = table_scene();
  RunOptions o;
  o.per_scene = 3;
  o.seed = 11;
  o.miss_probability = 0.2;
  const SceneRun run = run_scene_episodes(s, {PolicyKind::frontier, PolicyKind::random}, {}, nullptr, o, {}, "t");
  ASSERT_EQ(run.rows.size(), 6u);
  std::vector<std::string> lines;
  std::istringstream in(run.jsonl);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 6u);

  nav::GridOptions gopt;
  gopt.cell_size = o.cell_size;
  const nav::OccupancyGrid grid = nav::OccupancyGrid::from_scene(s, gopt);
  const Visibility vis(s, grid);
  EpisodeOptions eo;
  eo.per_scene = 3;
  const auto episodes = make_episodes(s, vis, eo, 11);
  ASSERT_EQ(episodes.size(), 3u);
  SensorOptions sensor;
  sensor.visibility = o.visibility;
  sensor.miss_probability = o.miss_probability;
  SearchOptions so;
  so.max_steps = o.max_steps;  // one room
  so.sensor = sensor;
  so.sensor.miss_probability = 0.0;
  for (std::size_t k = 0; k < episodes.size(); ++k) {
    const Episode& e = episodes[k];
    TargetQuery q;
    q.category = q.request = e.target;
    for (std::size_t p = 0; p < 2; ++p) {
      const EpisodeRow& row = run.rows[2 * k + p];
      EXPECT_EQ(row.policy, p == 0 ? PolicyKind::frontier : PolicyKind::random);
      FrontierPolicy frontier;
      RandomWalkPolicy random(so.motion);
      Simulator sim(s, grid, e.start, sensor, so.motion, e.seed);
      SearchLoop loop(known_map(s), grid, so);
      const SearchResult want = loop.run(
          sim, sim, p == 0 ? static_cast<Policy&>(frontier) : static_cast<Policy&>(random), q, mix_seed(e.seed, 2));
      EXPECT_EQ(row.success, want.success);
      EXPECT_EQ(row.path, want.path_length);
      EXPECT_EQ(lines[2 * k + p], episode_json(e, p == 0 ? "frontier" : "random", want).dump());
    }
  }
}

// --summarize: the rows read back from --out lines of two halves give the single run's table.
TEST(SearchRun, EpisodeRowsReadBackGiveTheSameSummary) {
  const Scene s = table_scene();
  RunOptions o;
  o.per_scene = 4;
  o.seed = 5;
  const std::vector<PolicyKind> kinds{PolicyKind::frontier, PolicyKind::random};
  const SceneRun run = run_scene_episodes(s, kinds, {}, nullptr, o, {}, "t");
  SearchSummary direct(kinds);
  for (const EpisodeRow& r : run.rows) direct.add(r);

  const auto dir = std::filesystem::temp_directory_path() / ("csg-run-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::istringstream in(run.jsonl);
  std::ofstream a(dir / "a.jsonl"), b(dir / "b.jsonl");
  std::size_t n = 0;
  for (std::string l; std::getline(in, l); ++n) (n % 2 == 0 ? a : b) << l << '\n';
  a.close();
  b.close();
  std::vector<PolicyKind> found;
  const auto rows = read_episode_rows({(dir / "a.jsonl").string(), (dir / "b.jsonl").string()}, found);
  EXPECT_EQ(found, kinds);
  ASSERT_EQ(rows.size(), run.rows.size());
  SearchSummary merged(found);
  for (const EpisodeRow& r : rows) merged.add(r);
  EXPECT_EQ(merged.markdown(), direct.markdown());

  std::ofstream(dir / "bad.jsonl") << "{\"room_type\": \"kitchen\", \"policy\": \"frontier\"}\n";
  try {
    read_episode_rows({(dir / "bad.jsonl").string()}, found);
    FAIL() << "expected csg::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::parse);
    EXPECT_NE(std::string(e.what()).find("bad.jsonl:1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("success"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(SearchRun, RankingPolicyWithoutScorerIsAUsageError) {
  try {
    run_scene_episodes(table_scene(), {PolicyKind::csg_os}, {}, nullptr, {}, {}, "house.json");
    FAIL() << "expected csg::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::usage);
    EXPECT_NE(std::string(e.what()).find("csg-os"), std::string::npos) << e.what();
  }
}
