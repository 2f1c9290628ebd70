// Eq. 5-7 against hand-worked examples. Every expected number is derived in the comments.

#include <gtest/gtest.h>

#include <cmath>

#include "csg/error.hpp"
#include "csg/nav/localize.hpp"

using csg::Vec2;
using namespace csg::nav;

namespace {

LocalizeParams params(double r, Hyperparameters hp = Ai2thorPreset{}) {
  LocalizeParams p;
  p.hyper = hp;
  p.radius = r;
  return p;
}

}  // namespace

TEST(NavLocalize, Presets) {
  const Hyperparameters a = Ai2thorPreset{}, p = ProcthorMultiRoomPreset{}, r = RealWorldPreset{};
  EXPECT_EQ(a.w, 0.05);
  EXPECT_EQ(a.alpha, 0.4);
  EXPECT_EQ(a.beta, 0.6);
  EXPECT_EQ(p.w, 0.05);
  EXPECT_EQ(p.alpha, 0.6);
  EXPECT_EQ(p.beta, 0.4);
  EXPECT_EQ(r.w, 0.1);
  EXPECT_EQ(r.alpha, 0.5);
  EXPECT_EQ(r.beta, 0.5);
  ASSERT_TRUE(preset_by_name("procthor_multi_room"));
  EXPECT_EQ(preset_by_name("procthor_multi_room")->alpha, 0.6);
  EXPECT_EQ(preset_by_name("real_world")->w, 0.1);
  EXPECT_FALSE(preset_by_name("ithor?"));
  EXPECT_EQ(LocalizeParams{}.radius, 0.75);
}

// Grid 20 x 20 cells of 0.1 m from (0, 0): cell (i, j) has centre (0.05 + 0.1 i, 0.05 + 0.1 j).
// r = 0.35, w = 0.05. A at (0.55, 0.55) h = 0.8 and B at (1.05, 0.55) h = 0.6 are correlated
// (K = 2, bonus w K = 0.1); C at (1.55, 1.55) h = 0.3 is not.
TEST(NavLocalize, Eq5HandWorked) {
  const OccupancyGrid g(20, 20, 0.1, Vec2::Zero());
  const std::vector<ItemLikelihood> items = {
      {"A", Vec2(0.55, 0.55), 0.8}, {"B", Vec2(1.05, 0.55), 0.6}, {"C", Vec2(1.55, 1.55), 0.3}};
  const LikelihoodMap m = likelihood_map(items, g, params(0.35));
  EXPECT_FALSE(m.fallback);
  ASSERT_EQ(m.used_items.size(), 2u);
  EXPECT_EQ(m.used_items[0], 0u);
  EXPECT_EQ(m.used_items[1], 1u);
  // (0.55, 0.55): M_A = 0.8 * 0.35 = 0.28, B is 0.5 away: M = 0.28 / 2 + 0.1 = 0.24.
  EXPECT_NEAR(m.at(Cell{5, 5}), 0.24, 1e-12);
  // (0.75, 0.55): M_A = 0.8 * 0.15 = 0.12, M_B = 0.6 * 0.05 = 0.03: M = 0.075 + 0.1 = 0.175.
  EXPECT_NEAR(m.at(Cell{7, 5}), 0.175, 1e-12);
  // (0.85, 0.55): M_A = 0.8 * 0.05 = 0.04, M_B = 0.6 * 0.15 = 0.09: M = 0.065 + 0.1 = 0.165.
  EXPECT_NEAR(m.at(Cell{8, 5}), 0.165, 1e-12);
  // (0.55, 0.85): M_A = 0.8 * 0.05 = 0.04, B is 0.58 away: M = 0.02 + 0.1 = 0.12.
  EXPECT_NEAR(m.at(Cell{5, 8}), 0.12, 1e-12);
  // (0.55, 0.95): A is 0.4 away, B 0.64: no item reaches it, so no bonus either: 0.
  EXPECT_EQ(m.at(Cell{5, 9}), 0.0);
  // C's own cell: C is not correlated, nothing else reaches it.
  EXPECT_EQ(m.at(Cell{15, 15}), 0.0);
}

TEST(NavLocalize, Eq5ClampsAtOne) {
  const OccupancyGrid g(20, 20, 0.1, Vec2::Zero());
  // r = 3 covers the 2 m grid; every cell is <= 1.42 m from the item, so h (r - d) >= 1.58.
  const LikelihoodMap m = likelihood_map({{"A", Vec2(1.05, 1.05), 1.0}}, g, params(3.0));
  for (double v : m.values) EXPECT_EQ(v, 1.0);
}

TEST(NavLocalize, Eq5FallbackTopK) {
  const OccupancyGrid g(20, 20, 0.1, Vec2::Zero());
  // No item reaches 0.5: S = the top 3 = {item 1 (0.4), item 0 (0.3), item 2 (0.2)}, K = 3.
  const std::vector<ItemLikelihood> items = {{"a", Vec2(0.35, 0.35), 0.3}, {"b", Vec2(1.05, 1.05), 0.4},
      {"c", Vec2(1.65, 0.35), 0.2}, {"d", Vec2(0.35, 1.65), 0.1}};
  const LikelihoodMap m = likelihood_map(items, g, params(0.35));
  EXPECT_TRUE(m.fallback);
  ASSERT_EQ(m.used_items.size(), 3u);
  EXPECT_EQ(m.used_items[0], 1u);
  EXPECT_EQ(m.used_items[1], 0u);
  EXPECT_EQ(m.used_items[2], 2u);
  // At b: 0.4 * 0.35 / 3 + 0.05 * 3 = 0.0466667 + 0.15.
  EXPECT_NEAR(m.at(Cell{10, 10}), 0.4 * 0.35 / 3.0 + 0.15, 1e-12);
  // At d (not in S, others > 1 m away): 0.
  EXPECT_EQ(m.at(Cell{3, 16}), 0.0);
  // All-zero likelihoods give an all-zero map, not an error.
  const LikelihoodMap z = likelihood_map({{"a", Vec2(0.35, 0.35), 0.0}}, g, params(0.35));
  for (double v : z.values) EXPECT_EQ(v, 0.0);
}

// Grid 8 x 4 cells of 0.25 m from (0, 0) (a 2 m x 1 m map), r = 0.25: squares of 2 x 2 cells.
// A at the centre of cell (1,1) = (0.375, 0.375), h = 1; B at the centre of cell (6,0) =
// (1.625, 0.125), h = 0.5. K = 2, bonus 0.1. Neighbouring cells are exactly r away, so each item
// reaches only its own cell: M(1,1) = 1 * 0.25 / 2 + 0.1 = 0.225, M(6,0) = 0.5 * 0.25 / 2 + 0.1
// = 0.1625; W of square (0,0) = 0.225, W of square (3,0) = 0.1625, all others 0 (no candidates).
// Robot at (1.1, 0.6): cell (4,2).
// Square (0,0) centre (0.25, 0.25) is a cell corner: ties go to the lower row, lower column:
// (0,0). D = (4,2) -> (0,0): 2 diagonals + 2 straight = 0.25 (2 sqrt2 + 2) = 1.2071.
// Square (3,0) centre (1.75, 0.25): point (6,0). D = 2 diagonals = 0.5 sqrt2 = 0.7071.
// Eq. 7 with max W = 0.225, max D = 1.2071, W_B / max W = 0.7222, D_B / max D = 2 - sqrt2:
//   AI2-THOR (0.4, 0.6):   C_A = 0.6, C_B = 0.4 * 0.27778 + 0.6 * 0.58579 = 0.46258 -> B.
//   ProcTHOR (0.6, 0.4):   C_A = 0.4, C_B = 0.6 * 0.27778 + 0.4 * 0.58579 = 0.40098 -> A.
TEST(NavLocalize, Eq6Eq7HandWorked) {
  const OccupancyGrid g(8, 4, 0.25, Vec2::Zero());
  const std::vector<ItemLikelihood> items = {{"A", Vec2(0.375, 0.375), 1.0}, {"B", Vec2(1.625, 0.125), 0.5}};
  const double s2 = std::sqrt(2.0);
  const double dA = 0.25 * (2 * s2 + 2), dB = 0.5 * s2;
  const double wrel = 1.0 - 0.1625 / 0.225, drel = dB / dA;

  const Localization loc = localize_regions(items, g, Vec2(1.1, 0.6), params(0.25, Ai2thorPreset{}));
  ASSERT_TRUE(loc.robot_cell);
  EXPECT_EQ(*loc.robot_cell, (Cell{4, 2}));
  EXPECT_EQ(loc.dropped_unreachable, 0u);
  ASSERT_EQ(loc.regions.size(), 2u);
  const Region& b = loc.regions[0];
  const Region& a = loc.regions[1];
  EXPECT_EQ(b.point, (Cell{6, 0}));
  EXPECT_EQ(a.point, (Cell{0, 0}));
  EXPECT_EQ(a.first, (Cell{0, 0}));
  EXPECT_EQ(a.last, (Cell{1, 1}));
  EXPECT_NEAR(a.center.x(), 0.25, 1e-12);
  EXPECT_NEAR(b.center.x(), 1.75, 1e-12);
  EXPECT_NEAR(a.weight, 0.225, 1e-12);
  EXPECT_NEAR(b.weight, 0.1625, 1e-12);
  EXPECT_NEAR(a.distance, dA, 1e-12);
  EXPECT_NEAR(b.distance, dB, 1e-12);
  EXPECT_NEAR(a.cost, 0.6, 1e-12);
  EXPECT_NEAR(b.cost, 0.4 * wrel + 0.6 * drel, 1e-12);
  EXPECT_NEAR(b.cost, 0.462583, 1e-6);
  EXPECT_EQ(a.weight_rank, 1u);
  EXPECT_EQ(b.weight_rank, 2u);
  ASSERT_TRUE(loc.goal());
  EXPECT_EQ(loc.goal()->point, (Cell{6, 0}));
  // The sweep is reusable for driving there.
  const auto path = loc.distances.path_to(loc.goal()->point);
  ASSERT_TRUE(path);
  EXPECT_NEAR(path->length, dB, 1e-12);

  const Localization loc2 = localize_regions(items, g, Vec2(1.1, 0.6), params(0.25, ProcthorMultiRoomPreset{}));
  ASSERT_EQ(loc2.regions.size(), 2u);
  EXPECT_EQ(loc2.goal()->point, (Cell{0, 0}));
  EXPECT_NEAR(loc2.regions[0].cost, 0.4, 1e-12);
  EXPECT_NEAR(loc2.regions[1].cost, 0.6 * wrel + 0.4 * drel, 1e-12);
}

TEST(NavLocalize, UnreachableCandidatesAreDropped) {
  OccupancyGrid g(8, 4, 0.25, Vec2::Zero());
  for (int y = 0; y < 4; ++y) g.set_free(Cell{5, y}, false);  // a wall at x in [1.25, 1.5]
  const std::vector<ItemLikelihood> items = {{"A", Vec2(0.375, 0.375), 1.0}, {"B", Vec2(1.625, 0.125), 0.5}};
  // B's square centre (1.75, 0.25) is 0.637 m from the nearest reachable cell (4,0): more than
  // 2r = 0.5, so it is dropped; A alone: C = 0.4 * 0 + 0.6 * 1 = 0.6.
  const Localization loc = localize_regions(items, g, Vec2(1.1, 0.6), params(0.25));
  EXPECT_EQ(loc.dropped_unreachable, 1u);
  ASSERT_EQ(loc.regions.size(), 1u);
  EXPECT_EQ(loc.regions[0].point, (Cell{0, 0}));
  EXPECT_NEAR(loc.regions[0].cost, 0.6, 1e-12);

  // Nothing free: no robot cell, no goal.
  OccupancyGrid blocked(4, 4, 0.25, Vec2::Zero());
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) blocked.set_free(Cell{x, y}, false);
  const Localization none = localize_regions(items, blocked, Vec2(0.5, 0.5), params(0.25));
  EXPECT_FALSE(none.robot_cell);
  EXPECT_FALSE(none.goal());
}

TEST(NavLocalize, NoWeightMeansNearestSquare) {
  const OccupancyGrid g(8, 4, 0.25, Vec2::Zero());
  // No items: all 8 squares are candidates; W / max W is taken as 0, so every weight term is
  // alpha and the robot's own square wins: its centre (1.25, 0.75) snaps (ties: lower row,
  // lower column) to (4,2), the robot's cell, at D = 0: C = 0.4.
  const Localization loc = localize_regions({}, g, Vec2(1.1, 0.6), params(0.25));
  ASSERT_EQ(loc.regions.size(), 8u);
  EXPECT_EQ(loc.goal()->point, (Cell{4, 2}));
  EXPECT_NEAR(loc.goal()->cost, 0.4, 1e-12);
  for (const Region& r : loc.regions) EXPECT_GE(r.cost, 0.4 - 1e-12);
}

TEST(NavLocalize, BadInputIsAnError) {
  const OccupancyGrid g(8, 4, 0.25, Vec2::Zero());
  try {
    (void)likelihood_map({{"A", Vec2(0, 0), 0.5}, {"B", Vec2(0, 0), std::nan("")}}, g, params(0.25));
    FAIL();
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), csg::ErrorCode::invalid);
    EXPECT_EQ(e.field(), "items[1].likelihood");
  }
  EXPECT_THROW((void)likelihood_map({{"A", Vec2(0, 0), 1.5}}, g, params(0.25)), csg::Error);
  try {
    (void)likelihood_map({{"A", Vec2(INFINITY, 0), 0.5}}, g, params(0.25));
    FAIL();
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.field(), "items[0].position");
  }
  EXPECT_THROW((void)likelihood_map({}, g, params(0.0)), csg::Error);
  EXPECT_THROW((void)localize_regions({}, g, Vec2(std::nan(""), 0), params(0.25)), csg::Error);
}

TEST(NavLocalize, Eq7CostWorkedByHand) {
  // alpha 0.6, beta 0.4; W = 2 of max 8, D = 3 of max 12: 0.6 * (1 - 0.25) + 0.4 * 0.25 = 0.55.
  EXPECT_NEAR(csg::nav::navigation_cost(2.0, 3.0, 8.0, 12.0, 0.6, 0.4), 0.55, 1e-12);
  // The best square by weight and distance costs 0; zero maxima make the terms alpha and 0.
  EXPECT_DOUBLE_EQ(csg::nav::navigation_cost(8.0, 0.0, 8.0, 12.0, 0.6, 0.4), 0.0);
  EXPECT_DOUBLE_EQ(csg::nav::navigation_cost(0.0, 5.0, 0.0, 0.0, 0.6, 0.4), 0.6);
}
