#include <gtest/gtest.h>

#include <cmath>

#include "../pipeline/pipeline_fixture.hpp"
#include "csg/edge_rule.hpp"
#include "csg/error.hpp"
#include "csg/model/features.hpp"
#include "csg/room_kind.hpp"
#include "csg/text/target.hpp"
#include "csg_test.hpp"

using namespace csg;

namespace {

struct World : test::TinyKnowledge {
  Scene scene = test::tiny_scene();
  SceneGraph graph = build_graph(scene);
};

void expect_row(const Eigen::RowVectorXf& got, Eigen::Index at, const Eigen::VectorXf& want) {
  for (Eigen::Index k = 0; k < want.size(); ++k) EXPECT_NEAR(got[at + k], want[k], 1e-6) << "column " << at + k;
}

}  // namespace

TEST(Features, NodeRowIsCategoryLocationUsage) {
  World w;
  const model::FeatureBuilder fb(w.kb, w.enc);
  ASSERT_EQ(fb.node_width(), 6);
  const auto row = fb.node_feature("CounterTop");
  expect_row(row, 0, w.enc.encode("counter top"));
  expect_row(row, 2, w.enc.encode("kitchen"));
  expect_row(row, 4, w.enc.encode("table top"));
}

TEST(Features, UnknownCategoryFallsBackToItsName) {
  World w;
  const model::FeatureBuilder fb(w.kb, w.enc);
  const auto row = fb.node_feature("CoffeeTable");  // not in the KB
  const auto name = w.enc.encode("coffee table");
  expect_row(row, 0, name);
  expect_row(row, 2, name);
  expect_row(row, 4, name);
  const auto st = fb.stats();
  EXPECT_EQ(st.nodes_fallback, 1u);
}

TEST(Features, SceneEdgesCarryPairTextsAndGeometry) {
  World w;
  // Counter and sofa are 3 m apart, so the only Eq. 1 edge is the nearest-item fallback.
  ASSERT_EQ(w.graph.num_nodes(), 2u);
  ASSERT_EQ(w.graph.num_edges(), 2u);
  const model::FeatureBuilder fb(w.kb, w.enc);
  const model::GraphInput in = fb.build_scene(w.scene, w.graph);
  ASSERT_EQ(in.edge_table.rows(), 1);  // one unordered pair, one row for both directions
  EXPECT_EQ(in.edge_feature[0], in.edge_feature[1]);
  // No pair text for (counter top, sofa): means of the two location / usage encodings.
  const Eigen::VectorXf geo = 0.5f * (w.enc.encode("kitchen") + w.enc.encode("sofa"));
  const Eigen::VectorXf fun = 0.5f * (w.enc.encode("table top") + w.enc.encode("sit"));
  expect_row(in.edge_table.row(0), 0, geo);
  expect_row(in.edge_table.row(0), 2, fun);
  ASSERT_EQ(in.edge_numeric.cols(), 4);
  for (int k = 0; k < 2; ++k) {
    const GraphEdge& e = w.graph.edges()[static_cast<std::size_t>(k)];
    EXPECT_FLOAT_EQ(in.edge_numeric(k, 0), e.distance);
    EXPECT_FLOAT_EQ(in.edge_numeric(k, 1), e.dz);
    EXPECT_EQ(in.edge_numeric(k, 2), 0.0f);
    EXPECT_EQ(in.edge_numeric(k, 3), 0.0f);
  }
  EXPECT_NEAR(in.edge_numeric(0, 0), std::sqrt(3.0 * 3.0 + 0.05 * 0.05), 1e-5);  // centre-3d, by hand: dx 3, dz 0.05
}

TEST(Features, OnRelationIsSigned) {
  World w;
  // Put a small stationary shelf on the counter so that an "on" edge exists.
  w.scene.objects.push_back(test::make_object("shelf", "Shelf", Role::stationary, {0.5, 1.5, 1.0}, {0.3, 0.3, 0.2}));
  w.scene.objects.back().parent = "counter";
  w.scene.objects.back().relation = Relation::on;
  w.scene.reindex();
  const SceneGraph g = build_graph(w.scene);
  const model::FeatureBuilder fb(w.kb, w.enc);
  const model::GraphInput in = fb.build_scene(w.scene, g);
  int on = 0, supports = 0;
  for (std::size_t k = 0; k < g.num_edges(); ++k) {
    if (g.edges()[k].relation == EdgeRelation::on) {
      EXPECT_EQ(in.edge_numeric(static_cast<Eigen::Index>(k), 2), 1.0f);
      ++on;
    }
    if (g.edges()[k].relation == EdgeRelation::supports) {
      EXPECT_EQ(in.edge_numeric(static_cast<Eigen::Index>(k), 2), -1.0f);
      ++supports;
    }
  }
  EXPECT_EQ(on, 1);
  EXPECT_EQ(supports, 1);
}

TEST(Features, TargetPairsUseTheirTexts) {
  World w;
  const model::FeatureBuilder fb(w.kb, w.enc);
  const TargetQuery mug = text::category_target("Mug", w.kb);
  EXPECT_TRUE(mug.known);
  const model::GraphInput in = fb.build(w.scene, w.graph, mug);
  ASSERT_EQ(in.target_edge_feature.size(), 2u);
  const int counter_row = in.target_edge_feature[0];
  // (mug, counter top) has a pair entry.
  expect_row(in.edge_table.row(counter_row), 0, w.enc.encode("mug top"));
  expect_row(in.edge_table.row(counter_row), 2, w.enc.encode("drink kitchen"));
  // The target row is the mug's KB texts.
  expect_row(in.target_features, 0, w.enc.encode("mug"));
  expect_row(in.target_features, 2, w.enc.encode("kitchen counter top"));
  // build() equals build_scene() + add_target().
  model::GraphInput scene = fb.build_scene(w.scene, w.graph);
  const model::TargetInput t = fb.add_target(w.graph, mug, scene);
  EXPECT_EQ(t.edge_feature, in.target_edge_feature);
  EXPECT_TRUE(scene.edge_table.isApprox(in.edge_table));
  EXPECT_TRUE(t.features.isApprox(in.target_features));
  EXPECT_EQ(in.node_attributes.size(), 0);  // no attributes, no priors by default
  EXPECT_EQ(in.pair_priors.size(), 0);
}

TEST(Features, CategoryOnlyModeHasNoTexts) {
  World w;
  model::FeatureOptions category_only;
  category_only.mode = model::FeatureMode::category_only;
  category_only.numeric = model::EdgeNumeric::none;
  const model::FeatureBuilder fb(w.kb, w.enc, category_only);
  EXPECT_EQ(fb.node_width(), 2);
  EXPECT_EQ(fb.edge_numeric_width(), 0);
  const model::GraphInput in = fb.build(w.scene, w.graph, text::category_target("mug", w.kb));
  // Ordered pairs: (counter, sofa) and (sofa, counter) are two rows.
  ASSERT_EQ(in.edge_table.rows(), 2 + 2);
  const auto& e0 = w.graph.edges()[0];
  const Eigen::RowVectorXf r = in.edge_table.row(in.edge_feature[0]);
  const std::string a = e0.src == 0 ? "counter top" : "sofa", b = e0.dst == 0 ? "counter top" : "sofa";
  expect_row(r, 0, w.enc.encode(a));
  expect_row(r, 2, w.enc.encode(b));
  expect_row(in.target_features, 0, w.enc.encode("mug"));
}

TEST(Features, OptionsRoundTripAndRejectUnknownValues) {
  model::FeatureOptions o;
  o.mode = model::FeatureMode::category_only;
  o.numeric = model::EdgeNumeric::none;
  o.attributes = model::NodeAttributes::map;
  o.attribute_mean.assign(model::kMapAttributes, 0.5f);
  o.attribute_scale.assign(model::kMapAttributes, 2.0f);
  model::CooccurrenceTable t;
  t.add("mug", "counter top", true);
  o.priors = std::make_shared<const model::PriorTables>(std::vector<model::PriorTables::Table>{{"ithor", t}}, 3.0);
  EXPECT_EQ(model::FeatureOptions::from_json(o.to_json(), "f").to_json(), o.to_json());
  nlohmann::json bad = o.to_json();
  bad["mode"] = "telepathy";
  const Error e = test::catch_error([&] { model::FeatureOptions::from_json(bad, "model.csgm"); });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.file(), "model.csgm");
  EXPECT_EQ(e.field(), "features.mode");
}

TEST(Features, MapAttributesFromTheBoxes) {
  World w;
  model::FeatureOptions o;
  o.attributes = model::NodeAttributes::map;
  const model::FeatureBuilder raw(w.kb, w.enc, o);
  EXPECT_EQ(raw.model_config().node_attributes, model::kMapAttributes);
  const model::GraphInput in = raw.build_scene(w.scene, w.graph);
  ASSERT_EQ(in.node_attributes.rows(), 2);
  // The counter: centre (0.5, 1.5, 0.45), size (0.6, 2.0, 0.9), in the kitchen.
  const std::vector<float> want = {
      std::log(0.6f), std::log(2.0f), std::log(0.9f), 0.9f, 0.0f, std::log(1.2f), 0.0f, 1.0f, 0.0f, 0.0f, 0.0f};
  const Eigen::Index counter = w.graph.node_index("counter");
  for (int k = 0; k < model::kMapAttributes; ++k)
    EXPECT_NEAR(in.node_attributes(counter, k), want[static_cast<std::size_t>(k)], 1e-5) << k;
  // Standardised with the training statistics: (a - mean) / scale.
  const auto [mean, scale] = model::FeatureBuilder::attribute_statistics({w.scene});
  EXPECT_NEAR(mean[0], (std::log(0.6f) + std::log(w.scene.get_object("sofa").box.size.x())) / 2, 1e-5);
  o.attribute_mean = mean;
  o.attribute_scale = scale;
  const model::FeatureBuilder std_fb(w.kb, w.enc, o);
  const model::GraphInput s2 = std_fb.build_scene(w.scene, w.graph);
  for (int k = 0; k < model::kMapAttributes; ++k)
    EXPECT_NEAR(s2.node_attributes(counter, k),
        (want[static_cast<std::size_t>(k)] - mean[static_cast<std::size_t>(k)]) / scale[static_cast<std::size_t>(k)],
        1e-4);
}

TEST(Features, PairPriorsAreSmoothedLogOddsWithOwnCountsLeftOut) {
  World w;
  // A table: mug linked to the counter top 3 of 4 times, to the sofa 0 of 4; overall 3 of 8.
  model::CooccurrenceTable t;
  for (int k = 0; k < 4; ++k) t.add("mug", "counter top", k < 3), t.add("mug", "sofa", false);
  model::FeatureOptions o;
  o.priors = std::make_shared<const model::PriorTables>(std::vector<model::PriorTables::Table>{{"train", t}}, 2.0);
  const model::FeatureBuilder fb(w.kb, w.enc, o);
  EXPECT_EQ(fb.prior_width(), 3);
  const TargetQuery mug = text::category_target("Mug", w.kb);
  model::GraphInput in = fb.build(w.scene, w.graph, mug);
  ASSERT_EQ(in.pair_priors.rows(), 2);
  // By hand: p_all = 3/8; p_mug = (3 + 2·3/8) / (8 + 2) = 0.375; p = (3 + 2·0.375) / (4 + 2) = 0.625.
  const Eigen::Index counter = w.graph.node_index("counter"), sofa = w.graph.node_index("sofa");
  EXPECT_NEAR(in.pair_priors(counter, 0), std::log(0.625 / 0.375), 1e-5);
  EXPECT_NEAR(in.pair_priors(counter, 1), std::log(5.0), 1e-6);
  EXPECT_EQ(in.pair_priors(counter, 2), 1.0f);
  // sofa: p = (0 + 2·0.375) / 6 = 0.125.
  EXPECT_NEAR(in.pair_priors(sofa, 0), std::log(0.125 / 0.875), 1e-5);
  // Leaving out one's own counts (1 link of 1 trial on the counter, 1 trial on the sofa):
  // p_all = 2/6, p_mug = (2 + 2/3) / 8 = 1/3, p = (2 + 2/3) / (3 + 2) = 8/15.
  model::CooccurrenceTable own;
  own.add("mug", "counter top", true), own.add("mug", "sofa", false);
  const model::CooccurrenceTable* ex[1] = {&own};
  model::GraphInput scene = fb.build_scene(w.scene, w.graph);
  const model::TargetInput ti = fb.add_target(w.graph, mug, scene, ex);
  EXPECT_NEAR(ti.pair_priors(counter, 0), std::log((8.0 / 15) / (7.0 / 15)), 1e-5);
  EXPECT_NEAR(ti.pair_priors(counter, 1), std::log(4.0), 1e-6);
  // An unseen target gets the overall rate and "not seen".
  TargetQuery other;
  other.category = "telescope";
  const model::GraphInput u = fb.build(w.scene, w.graph, other);
  EXPECT_NEAR(u.pair_priors(counter, 0), std::log(0.375 / 0.625), 1e-5);
  EXPECT_EQ(u.pair_priors(counter, 1), 0.0f);
  EXPECT_EQ(u.pair_priors(counter, 2), 0.0f);
}

// The knowledge-match features (docs/method.md §2.4), worked by hand: the mug's lists name the
// counter top first (weight 1) and the kitchen cabinet second (1/2), the kitchen first and the
// dining room second.
TEST(Features, KnowledgeMatchFromTheTargetsLists) {
  World w;
  text::CategoryKnowledge cab{"cabinet", {}, "rooms", "storage"};
  text::CategoryKnowledge kcab{"kitchen cabinet", {}, "kitchen", "storage"};
  kcab.kind_of = "cabinet";
  text::CategoryKnowledge bcab{"bottom cabinet", {}, "kitchen", "storage"};
  bcab.kind_of = "cabinet";
  w.kb.add_category(cab);
  w.kb.add_category(kcab);
  w.kb.add_category(bcab);
  text::CategoryKnowledge mug = w.kb.get_category("mug");
  mug.rooms = {"kitchen", "dining_room"};
  mug.receptacles = {"counter top", "kitchen cabinet"};
  w.kb.add_category(mug, text::MergePolicy::override);
  w.kb.validate();
  model::FeatureOptions o;
  o.knowledge = model::KnowledgeMatch::lists;
  const model::FeatureBuilder fb(w.kb, w.enc, o);
  EXPECT_EQ(fb.knowledge_width(), model::kKnowledgeMatchFeatures);
  EXPECT_EQ(fb.model_config().pair_priors, model::kKnowledgeMatchFeatures);
  EXPECT_EQ(fb.model_config().knowledge_features, model::kKnowledgeMatchFeatures);
  const TargetQuery q = text::category_target("mug", w.kb);
  ASSERT_EQ(q.receptacles.size(), 2u);
  EXPECT_FLOAT_EQ(q.receptacles[1].weight, 0.5f);
  using F = std::array<float, model::kKnowledgeMatchFeatures>;
  auto near = [](const F& got, const F& want) {
    for (std::size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(got[k], want[k], 1e-6) << "column " << k;
  };
  // Named first, in the named room: exact 1, name similarity 1 (the same name), room 1, joint 1.
  near(fb.knowledge_match(q, "CounterTop", "kitchen"), F{1, 0, 0, 1, 1, 1});
  // Named second, in the second room. Name similarity: the larger of 1/2 · cos(kitchen cabinet,
  // kitchen cabinet) = 1/2 and 1 · cos(counter top, kitchen cabinet), by the tiny vectors.
  const float cos_ct_kc = w.enc.encode("counter top").dot(w.enc.encode("kitchen cabinet"));
  ASSERT_GT(cos_ct_kc, 0.5f);
  near(fb.knowledge_match(q, "kitchen cabinet", "dining_room"), F{0.5f, 0, 0, cos_ct_kc, 0.5f, 0.25f});
  // A bottom cabinet and the named kitchen cabinet are both cabinets: related at the second weight;
  // the tiny vectors know neither "bottom" nor "cabinet", so the name similarity is 0; another room.
  near(fb.knowledge_match(q, "bottom cabinet", "bathroom"), F{0, 0, 0.5f, 0, 0, 0});
  near(fb.knowledge_match(q, "cabinet", ""), F{0, 0, 0.5f, 0, 0, 0});
  // The item is a kind of a named receptacle.
  TargetQuery t;
  t.category = "thing";
  t.receptacles = {{"cabinet", 1.0f}};
  near(fb.knowledge_match(t, "bottom cabinet", "kitchen"), F{0, 1, 0, 0, 0, 0});
  // No lists, nothing: every feature 0.
  t.receptacles.clear();
  near(fb.knowledge_match(t, "CounterTop", "kitchen"), F{0, 0, 0, 0, 0, 0});

  // In a model input: the last K pair columns of each item, the item's room from the scene.
  const model::GraphInput in = fb.build(w.scene, w.graph, q);
  ASSERT_EQ(in.pair_priors.cols(), model::kKnowledgeMatchFeatures);
  ASSERT_EQ(in.node_room_kinds.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const F want = fb.knowledge_match(q, w.graph.nodes()[i].category, "kitchen");
    for (int k = 0; k < model::kKnowledgeMatchFeatures; ++k)
      EXPECT_FLOAT_EQ(in.pair_priors(static_cast<Eigen::Index>(i), k), want[static_cast<std::size_t>(k)]);
  }
  EXPECT_FLOAT_EQ(in.pair_priors(0, 0), 1.0f);  // the counter
  EXPECT_FLOAT_EQ(in.pair_priors(1, 0), 0.0f);  // the sofa
}

// Category dropout's target (docs/method.md §4.4): no x_cat, the priors of a category the tables
// never saw; the texts and the knowledge-match columns stay.
TEST(Features, BlurredTargetHasNoCategory) {
  World w;
  model::CooccurrenceTable counts;
  counts.add_scene(w.scene);
  model::FeatureOptions o;
  o.knowledge = model::KnowledgeMatch::lists;
  o.priors = std::make_shared<const model::PriorTables>(std::vector<model::PriorTables::Table>{{"t", counts}});
  const model::FeatureBuilder fb(w.kb, w.enc, o);
  model::GraphInput scene = fb.build_scene(w.scene, w.graph);
  const TargetQuery mug = text::category_target("mug", w.kb);
  const model::TargetInput t = fb.add_target(w.graph, mug, scene);
  const model::TargetInput b = fb.blur(t, w.graph, mug);
  const int d = static_cast<int>(w.enc.dim());
  for (int c = 0; c < d; ++c) EXPECT_EQ(b.features[c], 0.0f);
  for (int c = d; c < t.features.size(); ++c) EXPECT_EQ(b.features[c], t.features[c]);
  const int P = fb.prior_width();
  ASSERT_EQ(P, 3);
  std::vector<float> unseen(3);
  o.priors->features("never seen", "counter top", unseen);
  for (Eigen::Index i = 0; i < b.pair_priors.rows(); ++i) {
    for (int c = 0; c < P; ++c) EXPECT_FLOAT_EQ(b.pair_priors(i, c), unseen[static_cast<std::size_t>(c)]);
    for (int c = P; c < b.pair_priors.cols(); ++c) EXPECT_EQ(b.pair_priors(i, c), t.pair_priors(i, c));
  }
  EXPECT_NE(t.pair_priors(0, 0), b.pair_priors(0, 0));  // the mug was seen on the counter
}

// map_rooms: the seven geometric attributes, then the room kind one-hot.
TEST(Features, RoomKindAttributes) {
  World w;
  const auto a = model::FeatureBuilder::raw_attributes(w.scene, w.scene.objects[0], model::NodeAttributes::map_rooms);
  ASSERT_EQ(a.size(), static_cast<std::size_t>(model::attribute_count(model::NodeAttributes::map_rooms)));
  const auto m = model::FeatureBuilder::raw_attributes(w.scene, w.scene.objects[0]);
  for (std::size_t k = 0; k < 7; ++k) EXPECT_EQ(a[k], m[k]);
  for (std::size_t k = 7; k < a.size(); ++k)
    EXPECT_EQ(a[k], k == 7 + static_cast<std::size_t>(room_kind_index("kitchen")) ? 1.0f : 0.0f);
  Scene s = w.scene;
  s.rooms[0].type = "Laundry room";
  const auto u = model::FeatureBuilder::raw_attributes(s, s.objects[0], model::NodeAttributes::map_rooms);
  EXPECT_EQ(u[7 + static_cast<std::size_t>(room_kind_index("utility_room"))], 1.0f);
}

// The prior tables' back-off (docs/method.md §2.3): a category the tables never saw takes the counts
// of the first broader category they saw, marked "seen" 0.5.
TEST(Features, PriorsBackOffToTheBroaderCategory) {
  World w;
  model::CooccurrenceTable counts;
  counts.add_scene(w.scene);
  const model::PriorTables tables({{"t", counts}});
  std::vector<float> own(3), unseen(3), backed(3);
  tables.features("mug", "counter top", own);
  tables.features("travel mug", "counter top", unseen);
  const std::vector<std::string> chain{"travel mug", "mug"};
  tables.features(chain, "counter top", backed);
  EXPECT_EQ(own[2], 1.0f);
  EXPECT_EQ(unseen[2], 0.0f);
  EXPECT_EQ(unseen[1], 0.0f);
  EXPECT_EQ(backed[0], own[0]);  // the mug's log-odds
  EXPECT_EQ(backed[1], own[1]);  // and trials
  EXPECT_EQ(backed[2], 0.5f);    // seen through a broader category
  const std::vector<std::string> none{"travel mug", "thermos"};
  tables.features(none, "counter top", backed);
  EXPECT_EQ(backed, unseen);

  // Through the feature builder: a kind of mug the tables never saw gets the mug's priors.
  text::CategoryKnowledge tm{"travel mug", {}, "kitchen counter top", "drink coffee"};
  tm.kind_of = "mug";
  w.kb.add_category(tm);
  model::FeatureOptions o;
  o.priors = std::make_shared<const model::PriorTables>(tables);
  const model::FeatureBuilder fb(w.kb, w.enc, o);
  const model::GraphInput in = fb.build(w.scene, w.graph, text::category_target("travel mug", w.kb));
  EXPECT_EQ(in.pair_priors(0, 0), own[0]);
  EXPECT_EQ(in.pair_priors(0, 2), 0.5f);
  // Blurred, the mug itself backs off to nothing broader: the unseen features.
  model::GraphInput scene = fb.build_scene(w.scene, w.graph);
  const TargetQuery mug = text::category_target("mug", w.kb);
  const model::TargetInput b = fb.blur(fb.add_target(w.graph, mug, scene), w.graph, mug);
  EXPECT_EQ(b.pair_priors(0, 2), 0.0f);
  EXPECT_EQ(b.pair_priors(0, 0), unseen[0]);
}

// Known movable objects as nodes (docs/method.md §1.1): the node-type column, the scored count,
// and the context features, worked by hand from the tiny world's 2-d word vectors.
TEST(Features, KnownNodesCarryTheirTypeAndContext) {
  World w;
  // A known cup on the counter; a known remote and a known second mug on the sofa.
  w.scene.objects.push_back(test::make_object("cup", "Cup", Role::movable, {0.5, 1.2, 0.95}, {0.1, 0.1, 0.1}));
  w.scene.objects.back().parent = "counter";
  w.scene.objects.back().relation = Relation::on;
  w.scene.objects.push_back(test::make_object("mug2", "Mug", Role::movable, {3.5, 1.2, 0.85}, {0.1, 0.1, 0.1}));
  w.scene.objects.back().parent = "sofa";
  w.scene.objects.back().relation = Relation::on;
  w.scene.reindex();
  mark_known(w.scene, {"cup", "mug2", "remote"});
  const SceneGraph g = build_graph_with_known(w.scene);
  ASSERT_EQ(g.num_stationary(), 2u);
  ASSERT_EQ(g.num_known(), 3u);

  // Without the node-type input a graph with known nodes is refused.
  EXPECT_THROW(model::FeatureBuilder(w.kb, w.enc).build_scene(w.scene, g), Error);

  model::FeatureOptions o;
  o.attributes = model::NodeAttributes::map;
  o.known_nodes = true;
  const model::FeatureBuilder fb(w.kb, w.enc, o);
  EXPECT_EQ(fb.attribute_width(), model::kMapAttributes + 1);
  EXPECT_EQ(fb.context_width(), model::kContextFeatures);
  EXPECT_EQ(fb.model_config().knowledge_features, model::kContextFeatures);
  const TargetQuery mug = text::category_target("Mug", w.kb);
  model::GraphInput in = fb.build(w.scene, g, mug);
  EXPECT_EQ(in.num_nodes(), 5);
  EXPECT_EQ(in.num_scored(), 2);
  for (Eigen::Index i = 0; i < 5; ++i)
    EXPECT_EQ(in.node_attributes(i, model::kMapAttributes), i < 2 ? 0.0f : 1.0f) << "node " << i;
  ASSERT_EQ(in.pair_priors.cols(), model::kContextFeatures);

  // By hand: one-word names encode to their unit vectors; mug (1, 0), cup (0.9, 0.1).
  const float cos_mug_cup = 0.9f / std::sqrt(0.82f);
  const Eigen::Index counter = g.node_index("counter"), sofa = g.node_index("sofa");
  EXPECT_NEAR(in.pair_priors(counter, 0), cos_mug_cup, 1e-5);  // the cup
  EXPECT_EQ(in.pair_priors(counter, 1), 0.0f);                 // no mug on the counter
  EXPECT_NEAR(in.pair_priors(counter, 2), std::log(2.0f), 1e-6);
  EXPECT_NEAR(in.pair_priors(sofa, 0), 1.0f, 1e-5);  // the second mug; the remote points away (cos < 0)
  EXPECT_EQ(in.pair_priors(sofa, 1), 1.0f);
  EXPECT_NEAR(in.pair_priors(sofa, 2), std::log(3.0f), 1e-6);
  for (Eigen::Index i = 2; i < 5; ++i)
    for (int c = 0; c < model::kContextFeatures; ++c) EXPECT_EQ(in.pair_priors(i, c), 0.0f) << i << "," << c;

  // Options round trip; the flag is absent when off (older files read as before).
  const auto j = fb.options().to_json();
  EXPECT_TRUE(j.at("known_nodes").get<bool>());
  EXPECT_TRUE(model::FeatureOptions::from_json(nlohmann::json::parse(j.dump()), "f").known_nodes);
  EXPECT_FALSE(model::FeatureOptions{}.to_json().contains("known_nodes"));
  nlohmann::json bad = nlohmann::json::parse(j.dump());
  bad["known_nodes"] = "yes";
  EXPECT_THROW(model::FeatureOptions::from_json(bad, "f"), Error);
}
