// run_scene_episodes: the episodes of a scene for a set of policies, as the hand-written loop
// (episodes, then one Simulator + SearchLoop per policy) that csg-search used to run.
#include <gtest/gtest.h>

#include "csg/error.hpp"
#include "csg/search/policies.hpp"
#include "csg/search/run.hpp"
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
  SceneSearchOptions o;
  o.per_scene = 3;
  o.seed = 11;
  o.miss_probability = 0.2;
  std::size_t seen = 0;
  const auto runs = run_scene_episodes(s, {{"frontier", nullptr}, {"random", nullptr}}, o, nullptr, "t",
                                       [&](const EpisodeRun&, const nav::OccupancyGrid&) { ++seen; });
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(seen, 6u);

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
      const EpisodeRun& r = runs[2 * k + p];
      EXPECT_EQ(r.policy, p == 0 ? "frontier" : "random");
      EXPECT_EQ(r.episode.start, e.start);
      EXPECT_EQ(r.episode.seed, e.seed);
      FrontierPolicy frontier;
      RandomWalkPolicy random(so.motion);
      Simulator sim(s, grid, e.start, sensor, so.motion, e.seed);
      SearchLoop loop(known_map(s), grid, so);
      const SearchResult want =
          loop.run(sim, sim, p == 0 ? static_cast<Policy&>(frontier) : static_cast<Policy&>(random), q, mix_seed(e.seed, 2));
      EXPECT_EQ(r.result.success, want.success);
      EXPECT_EQ(r.result.steps, want.steps);
      EXPECT_EQ(r.result.path_length, want.path_length);
      EXPECT_EQ(episode_json(r.episode, r.policy, r.result).dump(), episode_json(e, r.policy, want).dump());
    }
  }
}

TEST(SearchRun, RankingPolicyWithoutScorerIsAUsageError) {
  try {
    run_scene_episodes(table_scene(), {{"csg-os", nullptr}}, {}, nullptr, "house.json");
    FAIL() << "expected csg::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::usage);
    EXPECT_EQ(e.file(), "house.json");
    EXPECT_NE(std::string(e.what()).find("csg-os"), std::string::npos);
  }
}
