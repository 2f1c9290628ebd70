#include <gtest/gtest.h>

#include "../pipeline/pipeline_fixture.hpp"
#include "csg/error.hpp"
#include "csg/text/target.hpp"
#include "csg_test.hpp"

using namespace csg;

namespace {
using World = test::TinyKnowledge;
}  // namespace

TEST(ResolveTarget, AliasAndRoomHint) {
  World w;
  const TargetQuery q = text::resolve_target("the remote I left in the living room", w.kb, w.enc);
  EXPECT_EQ(q.category, "remote control");
  EXPECT_EQ(q.matched_by, text::MatchKind::alias);
  ASSERT_EQ(q.room_hints.size(), 1u);
  EXPECT_EQ(q.room_hints[0], "living_room");
  EXPECT_EQ(q.location, "in the living room. sofa table");
  EXPECT_EQ(q.usage, "control sofa");
}

TEST(ResolveTarget, SurfaceAfterPrepositionIsAHintNotTheTarget) {
  World w;
  const TargetQuery q = text::resolve_target("my mug on the couch", w.kb, w.enc);
  EXPECT_EQ(q.category, "mug");
  EXPECT_EQ(q.matched_by, text::MatchKind::category);
  EXPECT_EQ(q.location, "on the sofa. kitchen counter top");
  const TargetQuery n = text::resolve_target("next to the countertop, the remote", w.kb, w.enc);
  EXPECT_EQ(n.category, "remote control");
  EXPECT_EQ(n.location, "next to the counter top. sofa table");
}

TEST(ResolveTarget, PluralsAndMultiWordNames) {
  World w;
  EXPECT_EQ(text::resolve_target("mugs", w.kb, w.enc).category, "mug");
  EXPECT_EQ(text::resolve_target("CoffeeMug", w.kb, w.enc).category, "mug");
  EXPECT_EQ(text::resolve_target("remote control", w.kb, w.enc).matched_by, text::MatchKind::category);
}

TEST(ResolveTarget, NearestEmbeddingWhenNoNameMatches) {
  World w;
  // "cup" is no category; its vector (0.9, 0.1) is nearest to "mug" (1, 0) among the category names.
  const TargetQuery q = text::resolve_target("a cup", w.kb, w.enc);
  EXPECT_EQ(q.entry, "mug");
  EXPECT_EQ(q.matched_by, text::MatchKind::embedding);
  // Near, not the same thing: the cup keeps its own name (x_cat, no pair priors of the mug) and
  // borrows the mug's texts after its own.
  EXPECT_EQ(q.relation, text::CategoryRelation::near);
  EXPECT_EQ(q.category, "cup");
  EXPECT_EQ(q.name, "cup");
  EXPECT_FALSE(q.known);
  EXPECT_TRUE(q.described);
}

TEST(ResolveTarget, RejectsEmptyAndHugeRequests) {
  World w;
  EXPECT_EQ(test::catch_error([&] { text::resolve_target("  ", w.kb, w.enc); }).code(), ErrorCode::invalid);
  EXPECT_EQ(
      test::catch_error([&] { text::resolve_target(std::string(2000, 'a'), w.kb, w.enc); }).code(), ErrorCode::limit);
}

TEST(ResolveTarget, UnknownEverywhereKeepsTheWords) {
  text::VectorTable t(2, 10);
  const float v[2] = {1, 0};
  t.add("mug", 1, v);
  const text::SentenceEncoder enc(t);
  text::KnowledgeBase kb;
  kb.add_category({"mug", {}, "mug", "mug"});
  // No word of "zorblax" is in the vocabulary: nothing to match by embedding.
  const TargetQuery q = text::resolve_target("zorblax", kb, enc);
  EXPECT_EQ(q.matched_by, text::MatchKind::unknown);
  EXPECT_FALSE(q.known);
  EXPECT_EQ(q.category, "zorblax");
}
