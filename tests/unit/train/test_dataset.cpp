#include <gtest/gtest.h>

#include "../pipeline/pipeline_fixture.hpp"
#include "csg/error.hpp"
#include "csg/train/dataset.hpp"
#include "csg/train/training_run.hpp"

using namespace csg;

namespace {
using World = test::TinyKnowledge;
}  // namespace

TEST(Examples, OnePerMovableObjectLabelledByEq1) {
  World w;
  const model::FeatureBuilder fb(w.kb, w.enc);
  const Scene s = test::tiny_scene();
  const auto ex = train::make_examples({s}, fb);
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
  const model::FeatureBuilder fb(w.kb, w.enc);
  const Scene base = test::tiny_scene("FloorPlan1");
  Scene moved = test::tiny_scene("FloorPlan1/ep0/start");
  // The episode moves the mug to the sofa; the remote stays: only the mug is a new placement.
  Object* mug = moved.find_object("mug");
  mug->box.center = Vec3(3.4, 1.2, 0.85);
  mug->position = mug->box.center;
  mug->parent = "sofa";
  const auto ex = train::make_examples({base, moved}, fb);
  ASSERT_EQ(ex.size(), 3u);
  EXPECT_EQ(ex[2].name, "FloorPlan1/ep0/start/mug");
  EXPECT_EQ(ex[2].labels, (std::vector<float>{0, 1}));
  train::ExampleOptions all;
  all.deduplicate = false;
  EXPECT_EQ(train::make_examples({base, moved}, fb, all).size(), 4u);
}

TEST(Examples, SameForAnyThreadCount) {
  World w;
  const model::FeatureBuilder fb(w.kb, w.enc);
  std::vector<Scene> scenes;
  for (int i = 1; i <= 7; ++i) scenes.push_back(test::tiny_scene("FloorPlan" + std::to_string(i)));
  train::ExampleOptions one, three;
  three.threads = 3;
  const auto a = train::make_examples(scenes, fb, one), b = train::make_examples(scenes, fb, three);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].labels, b[i].labels);
    EXPECT_TRUE(a[i].input.node_features == b[i].input.node_features);
    EXPECT_TRUE(a[i].input.edge_table == b[i].input.edge_table);
  }
}

TEST(TrainingSources, NamedOnceInTheOrderFirstNamed) {
  train::TrainingSpec spec;
  train::source(spec, "ithor").weight = 2.0f;
  train::source(spec, "procthor");
  EXPECT_EQ(train::source(spec, "ithor").weight, 2.0f);
  ASSERT_EQ(spec.sources.size(), 2u);
  EXPECT_EQ(spec.sources[0].name, "ithor");
  EXPECT_EQ(spec.sources[1].name, "procthor");
}

TEST(TrainingSources, IthorRoomsFollowTheStandardSplit) {
  std::vector<Scene> scenes;
  for (const char* id : {"FloorPlan1", "FloorPlan221", "FloorPlan330", "house_4", "FloorPlan415/ep0/start"})
    scenes.push_back(test::tiny_scene(id));
  train::TrainingSource all;
  EXPECT_EQ(train::add_split_scenes(all, scenes), 4u);  // x30 is a test room
  ASSERT_EQ(all.train.size(), 3u);
  EXPECT_EQ(all.train[0].id, "FloorPlan1");
  EXPECT_EQ(all.train[1].id, "house_4");
  EXPECT_EQ(all.train[2].id, "FloorPlan415/ep0/start");
  ASSERT_EQ(all.val.size(), 1u);
  EXPECT_EQ(all.val[0].id, "FloorPlan221");
  // Placements: only those of training rooms, and no scene that is not iTHOR's.
  train::TrainingSource placements;
  EXPECT_EQ(train::add_split_scenes(placements, scenes, /*train_only=*/true), 2u);
  EXPECT_EQ(placements.val.size(), 0u);
  EXPECT_EQ(placements.train[1].id, "FloorPlan415/ep0/start");
}

// Placement labels: the target's acceptable items, one graph per (base scene, category).
TEST(Examples, PlacementLabelsFromTheAcceptableSet) {
  World w;
  const model::FeatureBuilder fb(w.kb, w.enc);
  Scene s = test::tiny_scene("house/ep1");
  s.find_object("mug")->acceptable = {"sofa"};  // where a tidy home keeps it, not where it lies
  Scene again = test::tiny_scene("house/ep2");
  again.find_object("mug")->acceptable = {"sofa", "counter"};
  train::ExampleOptions o;
  o.labels = train::Labels::placement;
  const auto ex = train::make_examples({s, again}, fb, o);
  // The remote has no acceptable set; the second episode's mug is the same (house, category).
  ASSERT_EQ(ex.size(), 1u);
  EXPECT_EQ(ex[0].name, "house/ep1/mug");
  EXPECT_EQ(ex[0].category, "mug");
  EXPECT_EQ(ex[0].labels, (std::vector<float>{0, 1}));  // counter, sofa
  o.deduplicate = false;
  const auto both = train::make_examples({s, again}, fb, o);
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[1].labels, (std::vector<float>{1, 1}));
}

// Held-out categories make no graph and no prior count; a kept one does. The blurred target is
// stored for category dropout.
TEST(Examples, HeldOutCategoriesAndBlurredTargets) {
  World w;
  const model::FeatureBuilder keys(w.kb, w.enc);
  const Scene s = test::tiny_scene();
  auto keep = [](std::string_view k) { return k != "mug"; };
  train::ExampleOptions o;
  o.keep_target = keep;
  o.blurred = true;
  const auto ex = train::make_examples({s}, keys, o);
  ASSERT_EQ(ex.size(), 1u);
  EXPECT_EQ(ex[0].category, "remote control");
  ASSERT_TRUE(ex[0].blurred.has_value());
  EXPECT_EQ(ex[0].blurred->features.head(2).squaredNorm(), 0.0f);
  train::PriorCounter held(keys, {}, keep), all(keys);
  held.add("t", {s});
  all.add("t", {s});
  const auto h = held.tables(), a = all.tables();
  EXPECT_EQ(h.tables()[0].counts.find_target("mug"), nullptr);
  EXPECT_NE(a.tables()[0].counts.find_target("mug"), nullptr);
  EXPECT_NE(h.tables()[0].counts.find_target("remote control"), nullptr);
}

// Known context (docs/method.md §1.1): a graph's known nodes follow its stationary items, the
// labels stay on the items, the target and what rests on it are never known, and the draw is
// the same for any thread count.
TEST(Examples, KnownContextGraphs) {
  World w;
  model::FeatureOptions fo;
  fo.known_nodes = true;
  const model::FeatureBuilder fb(w.kb, w.enc, fo);
  std::vector<Scene> scenes;
  for (int i = 1; i <= 40; ++i) {
    Scene s = test::tiny_scene("FloorPlan" + std::to_string(i));
    // Two more movables on the counter; the first of them holds the second.
    s.objects.push_back(test::make_object("bowl", "Bowl", Role::movable, {0.5, 1.0, 0.95}, {0.2, 0.2, 0.1}));
    s.objects.back().parent = "counter";
    s.objects.back().relation = Relation::on;
    s.objects.push_back(test::make_object("apple", "Apple", Role::movable, {0.5, 1.0, 1.0}, {0.1, 0.1, 0.1}));
    s.objects.back().parent = "bowl";
    s.objects.back().relation = Relation::in;
    s.reindex();
    scenes.push_back(std::move(s));
  }
  train::ExampleOptions o;
  o.known_context = true;
  o.known_none = 0.25;
  const auto ex = train::make_examples(scenes, fb, o);
  ASSERT_EQ(ex.size(), 160u);
  const train::ExampleOptions plain;
  const auto without = train::make_examples(scenes, fb, plain);
  std::size_t none = 0;
  for (std::size_t k = 0; k < ex.size(); ++k) {
    const auto& in = ex[k].input;
    EXPECT_EQ(in.num_scored(), 2) << ex[k].name;
    EXPECT_EQ(ex[k].labels, without[k].labels) << ex[k].name;
    const int known = in.num_nodes() - 2;
    // Four movables: the target and at most three others; the bowl's apple is never known with it.
    EXPECT_LE(known, ex[k].name.ends_with("/bowl") ? 2 : 3) << ex[k].name;
    for (int i = 0; i < in.num_nodes(); ++i)
      EXPECT_EQ(in.node_attributes(i, 0), i < 2 ? 0.0f : 1.0f) << ex[k].name << " node " << i;
    if (known == 0) ++none;
  }
  // A quarter with none known by the draw, plus those whose uniform fraction rounds to zero.
  EXPECT_GE(none, 20u);
  EXPECT_LE(none, 100u);
  EXPECT_LT(none, ex.size());
  o.threads = 3;
  const auto again = train::make_examples(scenes, fb, o);
  ASSERT_EQ(again.size(), ex.size());
  for (std::size_t k = 0; k < ex.size(); ++k) EXPECT_TRUE(again[k].input.node_features == ex[k].input.node_features);
  // Known context needs the node-type input.
  EXPECT_THROW(train::make_examples(scenes, model::FeatureBuilder(w.kb, w.enc), o), Error);
}
