#include <gtest/gtest.h>

#include <sstream>

#include "csg/error.hpp"
#include "csg/search/policies.hpp"
#include "csg/search/runner.hpp"
#include "test_support_search.hpp"

using namespace csg;
using namespace csg::search;
using namespace csg::search::testing;

TEST(SearchRunner, PolicyNamesRoundTrip) {
  ASSERT_EQ(all_policy_kinds().size(), 5u);
  for (const PolicyKind k : all_policy_kinds()) EXPECT_EQ(parse_policy_kind(to_string(k)), k);
  EXPECT_EQ(parse_policy_kind("CSG-OS"), std::nullopt);
  const std::vector<PolicyKind> l = parse_policy_list(" csg-os ,, random,frontier");
  EXPECT_EQ(l, (std::vector<PolicyKind>{PolicyKind::csg_os, PolicyKind::random, PolicyKind::frontier}));
  try {
    parse_policy_list("frontier,bogus");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::usage);
    EXPECT_EQ(e.field(), "--policies");
    EXPECT_NE(e.problem().find("'bogus'"), std::string::npos);
  }
  EXPECT_THROW(parse_policy_list(" , "), Error);
  EXPECT_TRUE(uses_scorer(PolicyKind::statistical));
  EXPECT_FALSE(uses_scorer(PolicyKind::frontier));
}

TEST(SearchRunner, FactoryMakesEachKind) {
  const PolicyScorers none;
  EXPECT_EQ(make_policy(PolicyKind::frontier, none, {})->name(), "frontier");
  EXPECT_EQ(make_policy(PolicyKind::random, none, {})->name(), "random");
  try {
    make_policy(PolicyKind::csg_os_nocs, none, {});
    FAIL() << "a ranking policy without its scorer";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::usage);
  }
}

// Hand-worked: SPL terms S·ℓ/max(p, ℓ).
TEST(SearchRunner, SummaryTableAndJson) {
  SearchSummary s({PolicyKind::csg_os, PolicyKind::frontier});
  EXPECT_TRUE(s.room_types().empty());
  s.add({"bedroom", PolicyKind::csg_os, true, 2.0, 4.0});     // 0.5
  s.add({"bedroom", PolicyKind::frontier, false, 2.0, 9.0});  // 0
  s.add({"kitchen", PolicyKind::csg_os, true, 3.0, 3.0});     // 1
  s.add({"kitchen", PolicyKind::frontier, true, 3.0, 6.0});   // 0.5
  s.add({"garage", PolicyKind::csg_os, false, 1.0, 1.0});     // 0
  s.add({"garage", PolicyKind::frontier, true, 1.0, 4.0});    // 0.25
  EXPECT_EQ(s.room_types(), (std::vector<std::string>{"kitchen", "bedroom", "garage", "all"}));
  const std::string want =
      "| room type | episodes | csg-os SR % | csg-os SPL % | frontier SR % | frontier SPL % |\n"
      "|---|---:|---:|---:|---:|---:|\n"
      "| kitchen | 1 | 100.0 | 100.0 | 100.0 | 50.0 |\n"
      "| bedroom | 1 | 100.0 | 50.0 | 0.0 | 0.0 |\n"
      "| garage | 1 | 0.0 | 0.0 | 100.0 | 25.0 |\n"
      "| all | 3 | 66.7 | 50.0 | 66.7 | 25.0 |\n";
  EXPECT_EQ(s.markdown(), want);
  const auto j = s.to_json();
  EXPECT_EQ(j["format"], "csg-search-summary");
  EXPECT_EQ(j["rows"].size(), 4u);
  EXPECT_EQ(j["rows"][3]["room_type"], "all");
  EXPECT_EQ(j["rows"][3]["policies"]["frontier"]["successes"], 2);
  EXPECT_DOUBLE_EQ(j["rows"][3]["policies"]["csg-os"]["spl"].get<double>(), 0.5);
  EXPECT_EQ(s.metrics("attic", PolicyKind::csg_os).episodes, 0u);
}

TEST(SearchRunner, SceneEpisodesMatchARunByHand) {
  Scene truth = room_scene();
  truth.objects.push_back(furniture("table", "DiningTable", 2.5, 1.5, 3.5, 2.5, 0.75));
  truth.objects.push_back(movable("apple", "Apple", 3.0, 2.0, 0.8));
  truth.objects.push_back(movable("mug", "Mug", 0.8, 3.2, 0.3));
  truth.reindex();
  RunOptions o;
  o.per_scene = 3;
  o.seed = 7;
  const std::vector<PolicyKind> kinds = {PolicyKind::frontier, PolicyKind::random};
  DrawRequest draw;
  draw.scene = true;
  draw.episode = 1;
  draw.policy = PolicyKind::random;
  const SceneRun run = run_scene_episodes(truth, kinds, {}, nullptr, o, draw);
  ASSERT_GT(run.episodes, 0u);
  EXPECT_EQ(run.rows.size(), run.episodes * kinds.size());
  EXPECT_EQ(run.svg.empty(), run.episodes < 2);
  // The first line is episode 0 with the frontier policy, run here step by step.
  const nav::OccupancyGrid grid = nav::OccupancyGrid::from_scene(truth, nav::GridOptions{});
  const Visibility vis(truth, grid);
  EpisodeOptions eo;
  eo.per_scene = 3;
  const Episode e = make_episodes(truth, vis, eo, 7).front();
  SensorOptions sensor;
  SearchOptions so;
  so.sensor = sensor;
  so.sensor.miss_probability = 0.0;
  FrontierPolicy frontier;
  Simulator sim(truth, grid, e.start, sensor, so.motion, e.seed);
  SearchLoop loop(known_map(truth), grid, so);
  TargetQuery q;
  q.category = q.request = e.target;
  const SearchResult r = loop.run(sim, sim, frontier, q, mix_seed(e.seed, 2));
  std::istringstream lines(run.jsonl);
  std::string first;
  std::getline(lines, first);
  EXPECT_EQ(first, episode_json(e, "frontier", r).dump());
  EXPECT_EQ(run.rows.front().success, r.success);
  // The same inputs give the same lines.
  EXPECT_EQ(run_scene_episodes(truth, kinds, {}, nullptr, o, draw).jsonl, run.jsonl);
}
