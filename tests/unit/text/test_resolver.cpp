#include <gtest/gtest.h>

#include <thread>

#include "csg/error.hpp"
#include "csg/text/resolver.hpp"
#include "csg/text/vectors.hpp"
#include "csg_test.hpp"
#include "wordnet_fixture.hpp"

using namespace csg;
using namespace csg::text;

namespace {

CategoryKnowledge cat(std::string key, CategoryRole role, std::vector<std::string> aliases = {}) {
  CategoryKnowledge c;
  c.key = std::move(key);
  c.aliases = std::move(aliases);
  c.location = "where " + c.key + " is";
  c.usage = "what " + c.key + " does";
  c.role = role;
  return c;
}

// The category a name was matched to, whatever its relation to the thing ("" for none).
std::string entry_of(const Resolution& r) { return r.entry ? r.entry->key : ""; }

// The fake WordNet of wordnet_fixture.hpp and a knowledge base over some of its words.
struct World {
  test::TempDir dir;
  std::map<std::string, std::uint32_t> off = test::write_fake_wordnet(dir.path(), test::fake_taxonomy());
  std::shared_ptr<const WordNet> wn = WordNet::open(dir.path().string());
  KnowledgeBase kb;
  World() {
    kb.add_category(cat("pot", CategoryRole::movable, {"cooking pot"}));
    kb.add_category(cat("kettle", CategoryRole::movable));
    kb.add_category(cat("bowl", CategoryRole::both));
    kb.add_category(cat("soup", CategoryRole::movable));
    kb.add_category(cat("cabinet", CategoryRole::stationary));
    kb.add_category(cat("mouse", CategoryRole::movable));
  }
};

}  // namespace

TEST(Resolver, NamesAliasesAndPluralsComeFirst) {
  World w;
  const Resolver r(w.kb, nullptr, w.wn);
  Resolution x = r.resolve("Pots");
  EXPECT_EQ(x.kind, MatchKind::category);
  EXPECT_EQ(x.category, "pot");
  EXPECT_DOUBLE_EQ(x.confidence, 1.0);
  EXPECT_FALSE(x.low_confidence);
  EXPECT_EQ(x.location, "where pot is");
  EXPECT_EQ(x.usage, "what pot does");
  EXPECT_EQ(r.resolve("cooking_pots").kind, MatchKind::alias);
  EXPECT_EQ(r.resolve("mice").category, "mouse");  // WordNet's irregular plural
  // A name is a name whatever its role: the request says what it is.
  EXPECT_EQ(r.resolve("cabinet", ResolveRole::movable).category, "cabinet");
}

TEST(Resolver, WholeCompoundThroughWordNet) {
  World w;
  const Resolver r(w.kb, nullptr, w.wn);
  const Resolution x = r.resolve("pressure cooker");
  EXPECT_EQ(x.kind, MatchKind::wordnet);
  EXPECT_EQ(x.category, "kettle");  // its parent, 10/11, beats the pot, 8/11
  EXPECT_DOUBLE_EQ(x.confidence, 2.0 * 5 / (6 + 5));
  EXPECT_EQ(x.sense, "pressure_cooker.n.01");
  EXPECT_EQ(x.category_sense, "kettle.n.01");
  EXPECT_EQ(x.gloss, "a kettle with a locking lid");
  // Texts: the category's location, the gloss before its usage.
  EXPECT_EQ(x.location, "where kettle is");
  EXPECT_EQ(x.usage, "A kettle with a locking lid. what kettle does");
}

TEST(Resolver, LaterSensesCountWhenTheFirstMatchesNothing) {
  World w;
  const Resolver r(w.kb, nullptr, w.wn);
  // Sense 1 (the cheese dish, food) is 0.75 from soup: below 0.8. Sense 2 (the dish) is 0.8 from
  // the bowl through their common parent "dish".
  const Resolution x = r.resolve("ramekin");
  EXPECT_EQ(x.kind, MatchKind::wordnet);
  EXPECT_EQ(entry_of(x), "bowl");
  // A sibling under "dish": near the bowl, not a kind of it, so the ramekin keeps its own name.
  EXPECT_EQ(x.relation, CategoryRelation::near);
  EXPECT_EQ(x.category, "ramekin");
  EXPECT_FALSE(x.known());
  EXPECT_EQ(x.sense, "ramekin.n.02");
  EXPECT_DOUBLE_EQ(x.confidence, 0.8);
  ResolverOptions strict;
  strict.wordnet_threshold = 0.85;
  EXPECT_EQ(Resolver(w.kb, nullptr, w.wn, strict).resolve("ramekin").kind, MatchKind::unknown);
}

TEST(Resolver, MovableTargetsNeverReachStationaryCategoriesBySimilarity) {
  World w;
  ResolverOptions loose;
  loose.wordnet_threshold = 0.7;
  const Resolver r(w.kb, nullptr, w.wn, loose);
  // "table" is 0.75 from the cabinet (both furniture) and 4/9 from the pot.
  EXPECT_EQ(entry_of(r.resolve("table", ResolveRole::stationary)), "cabinet");
  EXPECT_EQ(entry_of(r.resolve("table", ResolveRole::any)), "cabinet");
  EXPECT_EQ(entry_of(r.resolve("table", ResolveRole::movable)), "");
  // The same holds for a head noun matched by name: a movable "bottom cabinet" is not a cabinet.
  EXPECT_EQ(r.resolve("bottom cabinet", ResolveRole::stationary).kind, MatchKind::head_noun);
  EXPECT_EQ(r.resolve("bottom cabinet", ResolveRole::stationary).category, "cabinet");
  EXPECT_FALSE(r.resolve("bottom cabinet", ResolveRole::movable).known());
  // A stationary item is never mapped to a movable-only category either: the kettle (10/11) is
  // out, and the bowl (both, 8/11) is below the default threshold.
  EXPECT_FALSE(Resolver(w.kb, nullptr, w.wn).resolve("pressure cooker", ResolveRole::stationary).known());
}

TEST(Resolver, HouseholdSensesBeforeOtherThings) {
  World w;
  KnowledgeBase kb;
  kb.add_category(cat("animal", CategoryRole::both));
  kb.add_category(cat("device", CategoryRole::both));
  // "mouse": the rodent (sense 1) is 6/7 from "animal", the device (sense 2) 6/7 from "device";
  // the rodent is left out because the word has an artefact sense.
  const Resolution x = Resolver(kb, nullptr, w.wn).resolve("mouse");
  EXPECT_EQ(x.category, "device");
  EXPECT_EQ(x.sense, "mouse.n.02");
  EXPECT_DOUBLE_EQ(x.confidence, 2.0 * 3 / (4 + 3));
}

TEST(Resolver, HeadNouns) {
  World w;
  const Resolver r(w.kb, nullptr, w.wn);
  Resolution x = r.resolve("red pressure cooker");
  EXPECT_EQ(x.kind, MatchKind::head_noun);
  EXPECT_EQ(x.category, "kettle");
  EXPECT_EQ(x.matched, "pressure cooker");
  EXPECT_DOUBLE_EQ(x.confidence, 0.75 * 2.0 * 5 / 11);
  x = r.resolve("big blue bowls");
  EXPECT_EQ(x.kind, MatchKind::head_noun);
  EXPECT_EQ(x.category, "bowl");
  EXPECT_EQ(x.usage, "what bowl does");  // a named head keeps its category's texts
  // "X of Y" is about X.
  x = r.resolve("bowl of soup");
  EXPECT_EQ(x.category, "bowl");
  EXPECT_EQ(x.matched, "bowl");
  EXPECT_EQ(r.resolve("soup in a pot").category, "pot");  // "in" is no link word: the head is last
}

TEST(Resolver, AbstractionsAreUnknownNotForced) {
  World w;
  const Resolver r(w.kb, nullptr, w.wn);
  const Resolution x = r.resolve("happiness");
  EXPECT_EQ(x.kind, MatchKind::unknown);
  EXPECT_FALSE(x.known());
  EXPECT_EQ(x.category, "happiness");
  EXPECT_EQ(x.gloss, "a state of well-being");
  EXPECT_EQ(x.location, "happiness");
  EXPECT_EQ(x.usage, "A state of well-being.");
  EXPECT_TRUE(x.low_confidence);
  const Resolution z = r.resolve("zorblax");
  EXPECT_EQ(z.kind, MatchKind::unknown);
  EXPECT_EQ(z.usage, "zorblax");  // nothing known: the name stands in (as without WordNet)
}

TEST(Resolver, TooGeneralAncestorIsNoEvidence) {
  World w;
  KnowledgeBase kb;
  for (const char* k : {"pot", "kettle", "ship"}) kb.add_category(cat(k, CategoryRole::movable));
  // "vessel" is 8/9 from each of the three: a tie of three says nothing about which one.
  EXPECT_EQ(Resolver(kb, nullptr, w.wn).resolve("vessel").kind, MatchKind::unknown);
  KnowledgeBase two;
  for (const char* k : {"pot", "kettle"}) two.add_category(cat(k, CategoryRole::movable));
  EXPECT_EQ(entry_of(Resolver(two, nullptr, w.wn).resolve("vessel")), "pot");  // a tie of two: the first
}

TEST(Resolver, PinnedSenses) {
  World w;
  KnowledgeBase kb;
  CategoryKnowledge k = cat("kettle", CategoryRole::movable);
  k.wordnet = std::vector<std::string>{};  // never reached through WordNet
  kb.add_category(k);
  kb.add_category(cat("pot", CategoryRole::movable));
  ResolverOptions loose;
  loose.wordnet_threshold = 0.7;
  const Resolver r(kb, nullptr, w.wn, loose);
  EXPECT_EQ(entry_of(r.resolve("pressure cooker")), "pot");  // 8/11: the kettle would have been nearer
  EXPECT_TRUE(r.category_senses(kb.get_category("kettle")).empty());
  EXPECT_EQ(r.category_senses(kb.get_category("pot")), (std::vector<std::string>{"pot.n.01"}));
  KnowledgeBase bad;
  CategoryKnowledge b = cat("pot", CategoryRole::movable);
  b.wordnet = std::vector<std::string>{"pot.n.07"};
  bad.add_category(b);
  const Resolver rb(bad, nullptr, w.wn);
  EXPECT_EQ(rb.resolve("pot").kind, MatchKind::category);  // names need no WordNet index
  const Error e = test::catch_error([&] { rb.resolve("pressure cooker"); });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "categories.pot.wordnet[0]");
}

TEST(Resolver, EmbeddingStepWithConfidence) {
  VectorTable t(2, 100);
  auto add = [&](const char* word, std::uint32_t rank, float x, float y) {
    const float v[2] = {x, y};
    t.add(word, rank, v);
  };
  add("mug", 1, 1, 0);
  add("cup", 2, 0.9f, 0.1f);
  add("sofa", 3, 0, 1);
  add("tumbler", 4, 0.6f, 0.8f);
  const SentenceEncoder enc(t);
  KnowledgeBase kb;
  kb.add_category(cat("mug", CategoryRole::movable));
  kb.add_category(cat("sofa", CategoryRole::stationary));
  ResolverOptions half;
  half.embedding_min = 0.5;
  const Resolver r(kb, &enc, nullptr, half);
  Resolution x = r.resolve("cup");
  EXPECT_EQ(x.kind, MatchKind::embedding);
  EXPECT_EQ(entry_of(x), "mug");
  EXPECT_EQ(x.relation, CategoryRelation::near);  // near by its vector: the cup keeps its own name
  EXPECT_EQ(x.category, "cup");
  EXPECT_TRUE(x.described);
  EXPECT_NEAR(x.confidence, 0.9 / std::sqrt(0.82), 1e-6);
  EXPECT_FALSE(x.low_confidence);  // the mug is also the nearest of all names
  // (0.6, 0.8) is 0.6 from the mug, 0.8 from the sofa: a movable target gets the mug, at 0.6, and
  // since the sofa it cannot have is nearer, as a guess.
  x = r.resolve("tumbler", ResolveRole::movable);
  EXPECT_EQ(entry_of(x), "mug");
  EXPECT_NEAR(x.confidence, 0.6, 1e-6);
  EXPECT_TRUE(x.low_confidence);
  EXPECT_EQ(entry_of(r.resolve("tumbler", ResolveRole::any)), "sofa");
  ResolverOptions o;
  o.embedding_min = 0.2;
  o.low_confidence = 0.7;
  EXPECT_TRUE(Resolver(kb, &enc, nullptr, o).resolve("tumbler", ResolveRole::movable).low_confidence);
  o.use_embedding = false;
  EXPECT_FALSE(Resolver(kb, &enc, nullptr, o).resolve("cup").known());
}

TEST(Resolver, WithoutWordNetOnlyNamesAndHeads) {
  World w;
  const Resolver r(w.kb);
  EXPECT_EQ(r.resolve("pressure cooker").kind, MatchKind::unknown);
  EXPECT_EQ(r.resolve("bottom cabinet", ResolveRole::any).category, "cabinet");
  EXPECT_TRUE(r.category_senses(w.kb.get_category("pot")).empty());
  ResolverOptions off;
  off.use_wordnet = false;
  EXPECT_EQ(Resolver(w.kb, nullptr, w.wn, off).wordnet(), nullptr);
}

TEST(Resolver, SameAnswersFromManyThreads) {
  World w;
  const Resolver r(w.kb, nullptr, w.wn);
  const std::vector<std::string> names = {"pressure cooker", "ramekin", "red pressure cooker", "mice", "happiness"};
  std::vector<std::vector<std::string>> got(4);
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < got.size(); ++t)
    pool.emplace_back([&, t] {
      for (const auto& n : names) got[t].push_back(entry_of(r.resolve(n)));
    });
  for (auto& th : pool) th.join();
  const std::vector<std::string> want = {"kettle", "bowl", "kettle", "mouse", ""};
  for (const auto& g : got) EXPECT_EQ(g, want);
}

TEST(MatchKind, NamesRoundTrip) {
  for (MatchKind k : {MatchKind::category, MatchKind::alias, MatchKind::wordnet, MatchKind::head_noun,
           MatchKind::embedding, MatchKind::llm, MatchKind::unknown}) {
    MatchKind back = MatchKind::category;
    ASSERT_TRUE(parse_match_kind(to_string(k), back));
    EXPECT_EQ(back, k);
  }
  MatchKind x;
  EXPECT_FALSE(parse_match_kind("phrase", x));
}
