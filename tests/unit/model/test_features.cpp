#include <gtest/gtest.h>

#include <cmath>

#include "../pipeline/pipeline_fixture.hpp"
#include "csg/edge_rule.hpp"
#include "csg/error.hpp"
#include "csg/model/features.hpp"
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
