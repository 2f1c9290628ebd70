#include <gtest/gtest.h>

#include "csg/pipeline/localize.hpp"
#include "csg/viz/localization.hpp"
#include "pipeline_fixture.hpp"

using namespace csg;

namespace {

// Scores 0.9 for items of one category and 0.1 elsewhere: the goal must lie by that item.
class CategoryScorer final : public ItemScorer {
 public:
  explicit CategoryScorer(std::string c) : c_(std::move(c)) {}
  std::string name() const override { return "category"; }
  std::vector<double> score(const Scene&, const SceneGraph& g, const TargetQuery&) const override {
    std::vector<double> p;
    for (const auto& n : g.nodes()) p.push_back(n.category == c_ ? 0.9 : 0.1);
    return p;
  }

 private:
  std::string c_;
};

}  // namespace

TEST(Localize, GoalIsBesideTheLikelyItem) {
  const Scene s = test::tiny_scene();
  LocalizeOptions o;
  const PreparedScene ps = PreparedScene::make(s, o);
  TargetQuery t;
  t.category = "remote control";
  for (const std::string cat : {"Sofa", "CounterTop"}) {
    const LocalizeResult r = localize(ps, CategoryScorer(cat), t, Vec2(2.0, 1.5), o);
    ASSERT_TRUE(r.localization.goal());
    const Vec2 g = r.localization.goal()->point_world;
    const Vec2 item = cat == "Sofa" ? Vec2(3.5, 1.5) : Vec2(0.5, 1.5);
    // Within r = 0.75 plus half the item's depth plus a snapping margin of the item.
    EXPECT_LT((g - item).norm(), 1.6) << cat;
    EXPECT_EQ(r.items.front().category, cat);
    EXPECT_DOUBLE_EQ(r.items.front().likelihood, 0.9);
    EXPECT_TRUE(r.robot_given);
  }
}

TEST(Localize, JsonAndSvgNameTheTarget) {
  const Scene s = test::tiny_scene();
  LocalizeOptions o;
  const PreparedScene ps = PreparedScene::make(s, o);
  TargetQuery t;
  t.request = "remote";
  t.category = "remote control";
  const LocalizeResult r = localize(ps, CategoryScorer("Sofa"), t, std::nullopt, o);
  EXPECT_FALSE(r.robot_given);  // the tiny scene has no robot pose: middle of the free space
  const auto j = to_json(r, ps, o);
  EXPECT_EQ(j["format"], "csg-localization");
  EXPECT_EQ(j["target"]["category"], "remote control");
  EXPECT_EQ(j["items"].size(), 2u);
  EXPECT_FALSE(j["goal"].is_null());
  const std::string svg = viz::localization_svg(r, ps);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("#ff00ff"), std::string::npos);  // the top-1 point
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

TEST(Localize, RoomHintsDownWeightItemsOutsideTheNamedRooms) {
  Scene s = test::tiny_scene();
  s.rooms = {{"k", "kitchen", {{0, 0}, {2, 0}, {2, 3}, {0, 3}}}, {"l", "LivingRoom", {{2, 0}, {4, 0}, {4, 3}, {2, 3}}}};
  s.reindex();
  LocalizeOptions o;
  const PreparedScene ps = PreparedScene::make(s, o);
  TargetQuery t;
  t.category = "remote control";
  t.room_hints = {"living_room"};
  const LocalizeResult r = localize(ps, CategoryScorer("CounterTop"), t, Vec2(2.0, 1.5), o);
  // The counter (kitchen) keeps 0.9 × 0.25, the sofa (living room) its 0.1.
  ASSERT_EQ(r.items.size(), 2u);
  EXPECT_EQ(r.items[0].category, "CounterTop");
  EXPECT_DOUBLE_EQ(r.items[0].likelihood, 0.9 * 0.25);
  EXPECT_DOUBLE_EQ(r.items[1].likelihood, 0.1);
  // A hint naming no room of the scene changes nothing; nor does factor 1.
  t.room_hints = {"garage"};
  EXPECT_DOUBLE_EQ(localize(ps, CategoryScorer("CounterTop"), t, Vec2(2.0, 1.5), o).items[0].likelihood, 0.9);
  t.room_hints = {"living_room"};
  o.room_hint_factor = 1.0;
  EXPECT_DOUBLE_EQ(localize(ps, CategoryScorer("CounterTop"), t, Vec2(2.0, 1.5), o).items[0].likelihood, 0.9);
}
