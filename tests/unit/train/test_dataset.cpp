#include <gtest/gtest.h>

#include "csg/pipeline/dataset.hpp"
#include "pipeline_fixture.hpp"

using namespace csg;

TEST(Splits, StandardIthorRule) {
  EXPECT_EQ(ithor_split("FloorPlan1"), Split::train);
  EXPECT_EQ(ithor_split("FloorPlan20"), Split::train);
  EXPECT_EQ(ithor_split("FloorPlan21"), Split::val);
  EXPECT_EQ(ithor_split("FloorPlan225"), Split::val);
  EXPECT_EQ(ithor_split("FloorPlan226"), Split::test);
  EXPECT_EQ(ithor_split("FloorPlan430"), Split::test);
  EXPECT_EQ(ithor_split("FloorPlan312/ep4/target"), Split::train);
  EXPECT_EQ(ithor_split("FloorPlan31"), std::nullopt);
  EXPECT_EQ(ithor_split("FloorPlan1x"), std::nullopt);
  EXPECT_EQ(ithor_split("house_3"), std::nullopt);
  EXPECT_EQ(ithor_room_type("FloorPlan7"), "kitchen");
  EXPECT_EQ(ithor_room_type("FloorPlan207"), "living_room");
  EXPECT_EQ(ithor_room_type("FloorPlan307/ep0/start"), "bedroom");
  EXPECT_EQ(ithor_room_type("FloorPlan407"), "bathroom");
  EXPECT_EQ(ithor_room_type("scene0000_00"), "");
}

namespace {
using World = test::TinyKnowledge;
}  // namespace

TEST(Examples, OnePerMovableObjectLabelledByEq1) {
  World w;
  const FeatureBuilder fb(w.kb, w.enc);
  const Scene s = test::tiny_scene();
  const auto ex = make_examples({s}, fb);
  ASSERT_EQ(ex.size(), 2u);
  EXPECT_EQ(ex[0].name, "FloorPlan1/mug");
  EXPECT_EQ(ex[1].name, "FloorPlan1/remote");
  // By hand: the mug rests on the counter (node 0), 3 m from the sofa; the remote on the sofa.
  EXPECT_EQ(ex[0].labels, (std::vector<float>{1, 0}));
  EXPECT_EQ(ex[1].labels, (std::vector<float>{0, 1}));
  EXPECT_EQ(ex[0].input.num_nodes(), 2);
}

TEST(Examples, RepeatedPlacementsAreUsedOnce) {
  World w;
  const FeatureBuilder fb(w.kb, w.enc);
  const Scene base = test::tiny_scene("FloorPlan1");
  Scene moved = test::tiny_scene("FloorPlan1/ep0/start");
  // The episode moves the mug to the sofa; the remote stays: only the mug is a new placement.
  Object* mug = moved.find_object("mug");
  mug->box.center = Vec3(3.4, 1.2, 0.85);
  mug->position = mug->box.center;
  mug->parent = "sofa";
  const auto ex = make_examples({base, moved}, fb);
  ASSERT_EQ(ex.size(), 3u);
  EXPECT_EQ(ex[2].name, "FloorPlan1/ep0/start/mug");
  EXPECT_EQ(ex[2].labels, (std::vector<float>{0, 1}));
  ExampleOptions all;
  all.deduplicate = false;
  EXPECT_EQ(make_examples({base, moved}, fb, all).size(), 4u);
}

TEST(Examples, SameForAnyThreadCount) {
  World w;
  const FeatureBuilder fb(w.kb, w.enc);
  std::vector<Scene> scenes;
  for (int i = 1; i <= 7; ++i) scenes.push_back(test::tiny_scene("FloorPlan" + std::to_string(i)));
  ExampleOptions one, three;
  three.threads = 3;
  const auto a = make_examples(scenes, fb, one), b = make_examples(scenes, fb, three);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].labels, b[i].labels);
    EXPECT_TRUE(a[i].input.node_features == b[i].input.node_features);
    EXPECT_TRUE(a[i].input.edge_table == b[i].input.edge_table);
  }
}
