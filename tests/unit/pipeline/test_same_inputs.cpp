// csg-eval builds a target with category_target(category), csg-localize with
// resolve_target(request): for the same (scene, target) both must give the model the same input,
// whatever the name and whichever resolver steps it takes.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "../text/wordnet_fixture.hpp"
#include "csg/edge_rule.hpp"
#include "csg/io/load.hpp"
#include "csg/model/features.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/text/target.hpp"
#include "csg_test.hpp"
#include "pipeline_fixture.hpp"

using namespace csg;

namespace {

void expect_same_input(const model::GraphInput& a, const model::GraphInput& b, const std::string& what) {
  EXPECT_EQ(a.node_features, b.node_features) << what;
  EXPECT_EQ(a.edge_table, b.edge_table) << what;
  EXPECT_EQ(a.edge_feature, b.edge_feature) << what;
  EXPECT_EQ(a.edge_numeric, b.edge_numeric) << what;
  EXPECT_EQ(a.target_features, b.target_features) << what;
  EXPECT_EQ(a.target_edge_feature, b.target_edge_feature) << what;
}

void expect_same_query(const TargetQuery& eval_q, const TargetQuery& loc_q, const std::string& what) {
  EXPECT_EQ(eval_q.category, loc_q.category) << what;
  EXPECT_EQ(eval_q.location, loc_q.location) << what;
  EXPECT_EQ(eval_q.usage, loc_q.usage) << what;
  EXPECT_EQ(eval_q.matched_by, loc_q.matched_by) << what;
  EXPECT_EQ(eval_q.known, loc_q.known) << what;
}

}  // namespace

TEST(SameInputs, TinyWorldEveryResolverStep) {
  test::TinyKnowledge w;
  w.kb.add_category({"kettle", {}, "stove", "boil water"});
  test::TempDir dir;
  test::write_fake_wordnet(dir.path(), test::fake_taxonomy());
  const text::Resolver resolver(w.kb, &w.enc, text::WordNet::open(dir.path().string()));
  const Scene scene = test::tiny_scene();
  const SceneGraph graph = build_graph(scene);
  const model::FeatureBuilder fb(w.kb, w.enc);
  // A name, an alias, a plural, a WordNet collocation, a head noun, an embedding match and an
  // unknown name (one of each kind the resolver has).
  const std::vector<std::pair<std::string, text::MatchKind>> names = {{"Mug", text::MatchKind::category},
      {"coffee mug", text::MatchKind::alias}, {"mugs", text::MatchKind::category},
      {"pressure cooker", text::MatchKind::wordnet}, {"red pressure cooker", text::MatchKind::head_noun},
      {"cup", text::MatchKind::embedding}, {"zorblax", text::MatchKind::unknown}};
  for (const auto& [name, kind] : names) {
    const TargetQuery eval_q = text::category_target(name, resolver);
    const TargetQuery loc_q = text::resolve_target(name, resolver);
    EXPECT_EQ(loc_q.matched_by, kind) << name;
    expect_same_query(eval_q, loc_q, name);
    expect_same_input(fb.build(scene, graph, eval_q), fb.build(scene, graph, loc_q), name);
  }
}

TEST(SameInputs, KnownCategoriesKeepTheirKnowledgeBaseTexts) {
  // What training and the shipped weights saw: the entry's own texts, unchanged by the resolver.
  test::TinyKnowledge w;
  for (const auto& c : w.kb.categories()) {
    for (const std::string& name : std::vector<std::string>{c.key}) {
      const TargetQuery q = text::category_target(name, w.kb);
      EXPECT_EQ(q.category, c.key);
      EXPECT_EQ(q.location, c.location);
      EXPECT_EQ(q.usage, c.usage);
      EXPECT_TRUE(q.room_hints.empty());
    }
  }
}

TEST(SameInputs, ShippedKnowledgeOnRealScenes) {
  CSG_REQUIRE_DATA("ithor/rooms");
  const auto src = test::source_dir();
  const auto wn_dir = text::locate_wordnet();
  const auto kn = text::KnowledgeBundle::load((src / "data/vectors/glove-wink-100d-q8.csgv").string(),
      {(src / "data/knowledge/categories.json").string(), (src / "data/knowledge/pairs.json").string()}, {},
      wn_dir.value_or(""));
  model::FeatureOptions fo;
  fo.text_scale = 10.0f;
  const model::FeatureBuilder fb(kn->kb, *kn->encoder, fo);
  // The test rooms of every room type, and every movable category in them; plus the names of the
  // resolution test set, none of which the knowledge base has.
  std::vector<std::string> names;
  std::set<std::string> seen;
  std::vector<Scene> scenes;
  for (int fp : {26, 226, 326, 426}) {
    auto s =
        io::load_scenes((test::data_dir() / ("ithor/rooms/FloorPlan" + std::to_string(fp) + "_physics.json")).string());
    for (const auto& o : s.front().objects)
      if (o.role == Role::movable && seen.insert(o.category).second) names.push_back(o.category);
    scenes.push_back(std::move(s.front()));
  }
  std::istringstream set(test::read_text(src / "tests/data/resolution/household-names.tsv"));
  std::string line;
  for (int n = 0; std::getline(set, line) && n < 60;)
    if (!line.empty() && line[0] != '#') names.push_back(line.substr(0, line.find('\t'))), ++n;
  std::size_t fallbacks = 0;
  for (const Scene& scene : scenes) {
    const SceneGraph graph = build_graph(scene);
    for (const std::string& name : names) {
      const TargetQuery eval_q = text::category_target(name, *kn->resolver);
      const TargetQuery loc_q = text::resolve_target(name, *kn->resolver);
      expect_same_query(eval_q, loc_q, name);
      expect_same_input(fb.build(scene, graph, eval_q), fb.build(scene, graph, loc_q), scene.id + " / " + name);
      if (!kn->kb.has_category(name)) ++fallbacks;
    }
  }
  EXPECT_GT(fallbacks, 0u);  // the comparison covered names outside the knowledge base too
  // Every iTHOR target category is an entry: its texts are the entry's, as in training.
  for (const auto& scene : scenes)
    for (const auto& o : scene.objects) {
      if (o.role != Role::movable) continue;
      const TargetQuery q = text::category_target(o.category, *kn->resolver);
      const auto* c = kn->kb.find_category(o.category);
      ASSERT_NE(c, nullptr) << o.category;
      EXPECT_EQ(q.location, c->location) << o.category;
      EXPECT_EQ(q.usage, c->usage) << o.category;
    }
}
