#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>

#include <unistd.h>

#include "csg/error.hpp"
#include "csg/localizer.hpp"
#include "csg/text/vectors.hpp"
#include "pipeline_fixture.hpp"

using namespace csg;

namespace {

// 0.9 for items of one category, 0.1 elsewhere; counts its calls.
class CountingScorer final : public ItemScorer {
 public:
  explicit CountingScorer(std::string c) : c_(std::move(c)) {}
  std::string name() const override { return "counting"; }
  std::vector<double> score(const Scene&, const SceneGraph& g, const TargetQuery&) const override {
    ++calls;
    std::vector<double> p;
    for (const auto& n : g.nodes()) p.push_back(n.category == c_ ? 0.9 : 0.1);
    return p;
  }
  bool shares_scene_work() const noexcept override { return shares; }
  mutable std::atomic<int> calls{0};
  bool shares = false;

 private:
  std::string c_;
};

TargetQuery remote() {
  TargetQuery t;
  t.request = "remote";
  t.category = "remote control";
  return t;
}

}  // namespace

TEST(Localizer, AgreesWithTheOneShotPipeline) {
  const Scene s = test::tiny_scene();
  auto scorer = std::make_shared<CountingScorer>("Sofa");
  Localizer loc(scorer);
  loc.prepare(s);
  const LocalizeOptions o;
  const PreparedScene ps = PreparedScene::make(s, o);
  for (const Vec2& robot : {Vec2(2.0, 1.5), Vec2(0.6, 0.4), Vec2(3.5, 2.6)}) {
    const LocalizeResult a = loc.localize(remote(), robot);
    const LocalizeResult b = localize(ps, *scorer, remote(), robot, o);
    EXPECT_EQ(to_json(a, loc.scene(), loc.options()).dump(), to_json(b, ps, o).dump());
  }
}

TEST(Localizer, ScoresATargetOncePerSceneState) {
  const Scene s = test::tiny_scene();
  auto scorer = std::make_shared<CountingScorer>("Sofa");
  Localizer loc(scorer);
  loc.prepare(s);
  const std::uint64_t v0 = loc.scene_version();
  loc.localize(remote(), Vec2(2.0, 1.5));
  loc.localize(remote(), Vec2(1.0, 1.0));  // another robot pose: Eq. 5-7 again, not the model
  EXPECT_EQ(scorer->calls, 1);
  TargetQuery mug;
  mug.category = "mug";
  loc.localize(mug, Vec2(1.0, 1.0));
  EXPECT_EQ(scorer->calls, 2);
  // A movable object seen becomes a known movable node; this scorer does not read
  // known nodes, so the likelihoods stay.
  Observations seen;
  seen.objects.push_back(test::make_object("cup7", "Cup", Role::movable, {2.0, 2.0, 0.8}));
  loc.update(seen);
  EXPECT_EQ(loc.scene_version(), v0);
  EXPECT_TRUE(loc.scene().scene->has_object("cup7"));
  EXPECT_TRUE(loc.scene().scene->get_object("cup7").known);
  ASSERT_TRUE(loc.scene().graph.has_node("cup7"));
  EXPECT_EQ(loc.scene().graph.get_node("cup7").type, NodeType::known_movable);
  loc.localize(remote(), Vec2(2.0, 1.5));
  EXPECT_EQ(scorer->calls, 2);
  // A stationary item is a new graph node: the scene state changed, the target is scored again
  // and the new item is ranked.
  const std::size_t before = loc.scene().graph.num_stationary();
  Observations table;
  table.objects.push_back(test::make_object("table9", "Sofa", Role::stationary, {2.0, 0.5, 0.4}));
  table.objects.push_back(table.objects.back());  // seen twice: added once
  loc.update(table);
  EXPECT_GT(loc.scene_version(), v0);
  EXPECT_EQ(loc.scene().graph.num_stationary(), before + 1);
  EXPECT_EQ(loc.scene().graph.num_known(), 1u);
  const LocalizeResult r = loc.localize(remote(), Vec2(2.0, 1.5));
  EXPECT_EQ(scorer->calls, 3);
  EXPECT_EQ(r.items.size(), before + 1);
}

TEST(Localizer, CheckedItemsDropToZeroAndTheGoalMoves) {
  const Scene s = test::tiny_scene();
  Localizer loc(std::make_shared<CountingScorer>("Sofa"));
  loc.prepare(s);
  const LocalizeResult first = loc.localize(remote(), Vec2(2.0, 1.5));
  ASSERT_EQ(first.items.front().category, "Sofa");
  const std::string sofa = first.items.front().id;
  Observations o;
  o.checked = {sofa};
  loc.update(o);
  const LocalizeResult second = loc.localize(remote(), Vec2(2.0, 1.5));
  ASSERT_EQ(second.items.size(), first.items.size());
  EXPECT_EQ(second.items.back().id, sofa);
  EXPECT_DOUBLE_EQ(second.items.back().likelihood, 0.0);
  EXPECT_DOUBLE_EQ(second.items.front().likelihood, 0.1);
  // The map now comes from the counter alone (fallback: nothing reaches 0.5): the goal is by it,
  // 3 m from the sofa, where the first goal was.
  ASSERT_TRUE(first.localization.goal() && second.localization.goal());
  EXPECT_LT((first.localization.goal()->point_world - Vec2(3.5, 1.5)).norm(), 1.6);
  EXPECT_LT((second.localization.goal()->point_world - Vec2(0.5, 1.5)).norm(), 1.6);
  // The cached likelihoods themselves are untouched.
  const auto p = loc.likelihoods(remote());
  EXPECT_DOUBLE_EQ(*std::max_element(p.begin(), p.end()), 0.9);
}

TEST(Localizer, ErrorsAreCsgErrors) {
  Localizer loc(std::make_shared<CountingScorer>("Sofa"));
  EXPECT_FALSE(loc.prepared());
  try {
    loc.localize(remote());
    FAIL() << "localize() before prepare() must throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::usage);
  }
  EXPECT_THROW(loc.update({}), Error);
  EXPECT_THROW(loc.resolve("mug"), Error);  // no knowledge
  EXPECT_THROW(Localizer(nullptr), Error);
  loc.prepare(test::tiny_scene());
  Observations bad;
  bad.objects.push_back(test::make_object("", "Table", Role::stationary, {1, 1, 1}));  // an item needs an id
  EXPECT_THROW(loc.update(bad), Error);
  try {
    loc.localize(remote(), Vec2(100.0, 100.0));
    FAIL() << "a robot far outside the map must be refused";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::invalid);
    EXPECT_EQ(e.field(), "robot");
  }
  try {
    (void)LocalizerFiles::in_share("/nonexistent/share");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::io);
    EXPECT_NE(e.file().find("/nonexistent/share/models/csg-tl.csgm"), std::string::npos);
  }
}

TEST(Localizer, ForksShareTheScorerNotTheScene) {
  auto scorer = std::make_shared<CountingScorer>("Sofa");
  Localizer a(scorer);
  a.prepare(test::tiny_scene("A"));
  Localizer b = a.fork();
  EXPECT_FALSE(b.prepared());
  b.prepare(test::tiny_scene("B"));
  EXPECT_EQ(a.scene().scene->id, "A");
  EXPECT_EQ(b.scene().scene->id, "B");
  EXPECT_EQ(&a.scorer(), &b.scorer());
}

// The shipped model through load(share): the same answer as the one-shot pipeline.
TEST(Localizer, LoadsTheShippedModel) {
  const std::string share = std::string(CSG_SOURCE_DIR) + "/data";
  if (!std::filesystem::exists(share + "/models/csg-tl.csgm")) GTEST_SKIP() << "no shipped model";
  LocalizerFiles files = LocalizerFiles::in_share(share);
  files.wordnet.clear();  // the test must not depend on an installed WordNet
  Localizer loc = Localizer::load(files);
  Scene s = test::tiny_scene();
  loc.prepare(s);
  const TargetQuery q = loc.resolve("mug");
  EXPECT_EQ(q.category, "mug");
  const LocalizeResult r = loc.localize("mug", Vec2(2.0, 1.5));
  const LocalizeResult ref = localize(loc.scene(), loc.scorer(), q, Vec2(2.0, 1.5), loc.options());
  ASSERT_EQ(r.items.size(), ref.items.size());
  for (std::size_t i = 0; i < r.items.size(); ++i) {
    EXPECT_EQ(r.items[i].id, ref.items[i].id);
    EXPECT_EQ(r.items[i].likelihood, ref.items[i].likelihood);  // bit for bit: the same model pass
  }
  EXPECT_EQ(loc.scorer_calls(), 1u);
}

// The shipped (both_ways) model scores many targets of one scene in groups through
// forward_many(): every group boundary must give what one score() per target gives.
TEST(Localizer, ManyTargetsOfTheShippedModelEqualOneAtATime) {
  const std::string share = std::string(CSG_SOURCE_DIR) + "/data";
  if (!std::filesystem::exists(share + "/models/csg-tl.csgm")) GTEST_SKIP() << "no shipped model";
  LocalizerFiles files = LocalizerFiles::in_share(share);
  files.wordnet.clear();
  Localizer loc = Localizer::load(files);
  Scene s = test::tiny_scene();
  loc.prepare(s);
  std::vector<TargetQuery> targets;
  for (const char* r : {"mug", "book", "remote", "towel", "pillow", "cup", "laptop", "keys", "plate", "vase", "apple",
           "phone", "pen", "bowl", "candle", "lamp", "newspaper", "bottle", "spoon", "watch"})
    targets.push_back(loc.resolve(r));
  const ItemScorer& scorer = loc.scorer();
  const auto many = scorer.score_many(*loc.scene().scene, loc.scene().graph, targets);
  ASSERT_EQ(many.size(), targets.size());
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const auto one = scorer.score(*loc.scene().scene, loc.scene().graph, targets[t]);
    ASSERT_EQ(many[t].size(), one.size()) << t;
    for (std::size_t i = 0; i < one.size(); ++i)
      EXPECT_NEAR(many[t][i], one[i], 1e-6 * std::max(1.0, std::abs(one[i]))) << targets[t].category << " item " << i;
  }
}

// score_targets() fills the cache for the targets it has not scored, once each, in one
// score_many() call; the later likelihoods() and localize() read it.
TEST(Localizer, ScoreTargetsScoresEachNewTargetOnce) {
  auto scorer = std::make_shared<CountingScorer>("Sofa");
  scorer->shares = true;
  Localizer loc(scorer);
  loc.prepare(test::tiny_scene());
  TargetQuery mug = remote();
  mug.request = mug.category = "mug";
  TargetQuery book = remote();
  book.request = book.category = "book";
  (void)loc.likelihoods(remote());  // already scored: not again
  const std::vector<TargetQuery> all = {remote(), mug, book, mug};
  loc.score_targets(all);
  EXPECT_EQ(scorer->calls.load(), 3);  // remote alone, then mug and book (mug once)
  EXPECT_EQ(loc.scorer_calls(), 3u);
  (void)loc.localize(mug, Vec2(2.0, 1.5));
  (void)loc.likelihoods(book);
  EXPECT_EQ(scorer->calls.load(), 3);
  // One new target: left to localize(), which scores it alone.
  TargetQuery pen = remote();
  pen.request = pen.category = "pen";
  loc.score_targets(std::vector<TargetQuery>{mug, pen});
  EXPECT_EQ(scorer->calls.load(), 3);
  (void)loc.likelihoods(pen);
  EXPECT_EQ(scorer->calls.load(), 4);
  // A scorer that shares no per-scene work is left to score each target when asked.
  auto plain = std::make_shared<CountingScorer>("Sofa");
  Localizer other(plain);
  other.prepare(test::tiny_scene());
  other.score_targets(all);
  EXPECT_EQ(plain->calls.load(), 0);
  EXPECT_EQ(other.scorer_calls(), 0u);
}

// Both shipped CSG-TL models: what score_targets() caches is what each target scored alone gives
// (to float rounding: the cacheable model prepares the scene once); the default both_ways model
// shares no scene work, so it scores each target alone (bit for bit as before).
TEST(Localizer, ScoreTargetsOfTheShippedModelsEqualOneAtATime) {
  const std::string share = std::string(CSG_SOURCE_DIR) + "/data";
  for (const char* model : {"csg-tl.csgm", "csg-tl-cacheable.csgm"}) {
    if (!std::filesystem::exists(share + "/models/" + model)) GTEST_SKIP() << "no shipped model " << model;
    LocalizerFiles files = LocalizerFiles::in_share(share);
    files.model = share + "/models/" + model;
    files.wordnet.clear();
    Localizer many = Localizer::load(files);
    Localizer one = many.fork();
    Scene s = test::tiny_scene();
    many.prepare(s);
    one.prepare(s);
    std::vector<TargetQuery> targets;
    for (const char* r : {"mug", "book", "remote", "towel", "pillow", "cup", "laptop", "keys", "plate", "vase"})
      targets.push_back(many.resolve(r));
    const bool cacheable = std::string(model) == "csg-tl-cacheable.csgm";
    EXPECT_EQ(many.scorer().shares_scene_work(), cacheable) << model;
    many.score_targets(targets);
    EXPECT_EQ(many.scorer_calls(), cacheable ? targets.size() : 0u) << model;
    for (const TargetQuery& t : targets) {
      const std::vector<double> a(one.likelihoods(t).begin(), one.likelihoods(t).end());
      const auto b = many.likelihoods(t);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_NEAR(b[i], a[i], 1e-6 * std::max(1.0, std::abs(a[i]))) << model << " " << t.category << " item " << i;
        if (!cacheable) EXPECT_EQ(b[i], a[i]) << model << " " << t.category << " item " << i;
      }
    }
    EXPECT_EQ(many.scorer_calls(), targets.size()) << model;  // once each either way
  }
}

// Vectors of the right width and words that are not the file the model was trained with (here
// the shipped file re-stored as float32: same words, slightly different values) are refused by
// the digest the weights file records, naming the field.
TEST(Localizer, RefusesVectorsOtherThanTheModelsOwn) {
  const std::string share = std::string(CSG_SOURCE_DIR) + "/data";
  if (!std::filesystem::exists(share + "/models/csg-tl.csgm")) GTEST_SKIP() << "no shipped model";
  LocalizerFiles files = LocalizerFiles::in_share(share);
  files.wordnet.clear();
  const text::VectorTable shipped = text::VectorTable::load(files.vectors);
  EXPECT_EQ(shipped.digest(), text::VectorTable::read_info(files.vectors).digest);
  const std::string other =
      (std::filesystem::temp_directory_path() / ("csg-other-vectors-" + std::to_string(::getpid()) + ".csgv")).string();
  shipped.save(other, text::Quantization::float32);
  EXPECT_NE(text::VectorTable::read_info(other).digest, shipped.digest());
  files.vectors = other;
  try {
    (void)Localizer::load(files);
    ADD_FAILURE() << "other vectors were accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::invalid);
    EXPECT_EQ(e.field(), "vectors_digest");
    EXPECT_NE(std::string(e.what()).find("glove-wink-100d-q8.csgv"), std::string::npos) << e.what();
  }
  std::filesystem::remove(other);
}
