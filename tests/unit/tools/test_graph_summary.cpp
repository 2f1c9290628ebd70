// csg-build's per-scene and total summary: counts of a hand-made scene, sums, and the exact text
// and JSON forms the tool prints.
#include <gtest/gtest.h>

#include "../pipeline/pipeline_fixture.hpp"
#include "common/graph_summary.hpp"
#include "csg/edge_rule.hpp"

using namespace csg;

TEST(GraphSummary, CountsOneScene) {
  const Scene s = test::tiny_scene();
  const SceneGraph g = build_graph(s, EdgeRuleOptions{});
  io::SceneInfo info;
  info.unknown_assets_imported = 3;
  const io::GraphSummary t = io::GraphSummary::of(s, g, info);
  EXPECT_EQ(t.scenes, 1u);
  EXPECT_EQ(t.rooms, 1u);
  EXPECT_EQ(t.stationary, 2u);  // counter, sofa
  EXPECT_EQ(t.movable, 2u);     // mug, remote
  std::size_t undirected = 0;
  for (const GraphEdge& e : g.edges()) undirected += e.src < e.dst ? 1 : 0;
  EXPECT_EQ(t.edges, undirected);
  EXPECT_EQ(t.unknown_imported, 3u);
  EXPECT_EQ(t.unknown_skipped, 0u);
}

TEST(GraphSummary, SumsAndPrintsTheToolsLines) {
  io::GraphSummary a, b;
  a.scenes = 1, a.rooms = 1, a.stationary = 10, a.movable = 4, a.edges = 7, a.distance = 5, a.receptacle = 3,
  a.nearest = 1;
  b.scenes = 1, b.rooms = 3, b.stationary = 20, b.movable = 6, b.edges = 9, b.distance = 8, b.receptacle = 2,
  b.nearest = 0;
  b.unknown_skipped = 2;
  EXPECT_EQ(a.text(), "rooms 1, stationary 10, movable 4, edges 7 (distance 5, receptacle 3, nearest 1)");
  a += b;
  EXPECT_EQ(a.scenes, 2u);
  EXPECT_EQ(a.text(),
      "rooms 4, stationary 30, movable 10, edges 16 (distance 13, receptacle 5, nearest 1), unknown assets 0 "
      "imported, 2 skipped");
  EXPECT_EQ(b.to_json("h", "in.jsonl", 7).dump(),
      R"({"scene":"h","input":"in.jsonl","rooms":3,"stationary":20,"movable":6,"edges":9,)"
      R"("reasons":{"distance":8,"receptacle":2,"nearest":0},"line":7,"unknown_assets":{"imported":0,"skipped":2}})");
  io::GraphSummary c;
  EXPECT_EQ(c.to_json("s", "f.json").dump().find("line"), std::string::npos);
}
