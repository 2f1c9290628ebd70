#include <gtest/gtest.h>

#include <cmath>

#include "csg/error.hpp"
#include "csg/text/encoder.hpp"
#include "csg_test.hpp"

using csg::text::SentenceEncoder;
using csg::text::VectorTable;

namespace {

VectorTable tiny() {
  VectorTable t(2, 4);
  const float the[2] = {1, 0};
  const float mug[2] = {0, 2};
  t.add("the", 0, the);
  t.add("mug", 2, mug);
  return t;
}

SentenceEncoder::Options raw(double a) {
  SentenceEncoder::Options o;
  o.sif_a = a;
  o.normalize = false;
  return o;
}

const std::filesystem::path kShipped = csg::test::source_dir() / "data/vectors/glove-wink-100d-q8.csgv";

}  // namespace

TEST(SentenceEncoder, SifWeightsByHand) {
  const VectorTable t = tiny();
  const SentenceEncoder enc(t, raw(0.1));
  // N = 4, k = 1: H = 1 + 1/2 + 1/3 + 1/4 = 25/12; p(0) = 12/25, p(2) = 1 / (3 * 25/12) = 4/25.
  EXPECT_NEAR(enc.probability(0), 0.48, 1e-12);
  EXPECT_NEAR(enc.probability(2), 0.16, 1e-12);
  EXPECT_NEAR(enc.weight(0), 0.1 / 0.58, 1e-12);
  EXPECT_NEAR(enc.weight(2), 0.1 / 0.26, 1e-12);
  // "The mug!" = (w0 * (1, 0) + w2 * (0, 2)) / 2.
  const auto e = enc.encode_ex("The mug!");
  EXPECT_EQ(e.tokens, 2u);
  EXPECT_EQ(e.known, 2u);
  EXPECT_FALSE(e.fallback);
  EXPECT_NEAR(e.vector[0], 0.1 / 0.58 / 2, 1e-6);
  EXPECT_NEAR(e.vector[1], 0.1 / 0.26, 1e-6);
}

TEST(SentenceEncoder, UnknownWordsAreSkipped) {
  const VectorTable t = tiny();
  const SentenceEncoder enc(t, raw(0.1));
  const auto a = enc.encode_ex("the mug");
  const auto b = enc.encode_ex("the zzz mug qqq");
  EXPECT_EQ(b.tokens, 4u);
  EXPECT_EQ(b.known, 2u);
  EXPECT_EQ(a.vector, b.vector);
}

TEST(SentenceEncoder, AllUnknownFallsBack) {
  const VectorTable t = tiny();
  const SentenceEncoder zero(t);
  const auto z = zero.encode_ex("zzz qqq");
  EXPECT_TRUE(z.fallback);
  EXPECT_EQ(z.known, 0u);
  EXPECT_EQ(z.vector.size(), 2);
  EXPECT_EQ(z.vector.norm(), 0.0f);
  EXPECT_EQ(zero.encode("").norm(), 0.0f);

  SentenceEncoder::Options o;
  o.fallback = csg::text::UnknownFallback::char_ngram_hash;
  const SentenceEncoder hash(t, o);
  const auto h1 = hash.encode_ex("zzz qqq");
  EXPECT_TRUE(h1.fallback);
  EXPECT_NEAR(h1.vector.norm(), 1.0f, 1e-5);
  EXPECT_EQ(hash.encode("zzz qqq"), h1.vector);  // deterministic
  EXPECT_NE(hash.encode("xylo"), h1.vector);
  // Known words take precedence over the fallback.
  EXPECT_FALSE(hash.encode_ex("zzz mug").fallback);
}

TEST(SentenceEncoder, NormalisesToUnitLength) {
  const VectorTable t = tiny();
  const SentenceEncoder enc(t);
  EXPECT_NEAR(enc.encode("the mug").norm(), 1.0f, 1e-6);
  EXPECT_EQ(enc.dim(), 2u);
}

TEST(SentenceEncoder, RejectsBadOptions) {
  const VectorTable t = tiny();
  EXPECT_THROW(SentenceEncoder(t, raw(0.0)), csg::Error);
  EXPECT_THROW(SentenceEncoder(t, raw(std::nan(""))), csg::Error);
  SentenceEncoder::Options o;
  o.zipf_k = -1;
  EXPECT_THROW(SentenceEncoder(t, o), csg::Error);
  const VectorTable empty;
  EXPECT_THROW(SentenceEncoder{empty}, csg::Error);
}

class ShippedEncoder : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (std::filesystem::exists(kShipped)) table_ = new VectorTable(VectorTable::load(kShipped.string()));
  }
  static void TearDownTestSuite() {
    delete table_;
    table_ = nullptr;
  }
  void SetUp() override {
    if (!table_) GTEST_SKIP() << kShipped << " not found; run scripts/make-vectors.sh";
  }
  static float sim(const SentenceEncoder& e, const char* a, const char* b) {
    return csg::text::cosine(e.encode(a), e.encode(b));
  }
  static VectorTable* table_;
};
VectorTable* ShippedEncoder::table_ = nullptr;

TEST_F(ShippedEncoder, HandCheckedSimilarities) {
  const SentenceEncoder e(*table_);
  EXPECT_GT(sim(e, "mug", "coffee"), sim(e, "mug", "sofa"));
  EXPECT_GT(sim(e, "cup", "glass"), sim(e, "cup", "sofa"));
  EXPECT_GT(sim(e, "couch", "sofa"), sim(e, "couch", "mug"));
  EXPECT_GT(sim(e, "CounterTop", "kitchen"), sim(e, "CounterTop", "bedroom"));
  EXPECT_GT(sim(e, "toilet", "bathroom"), sim(e, "toilet", "kitchen"));
  EXPECT_GT(sim(e, "pillow", "bed"), sim(e, "pillow", "stove"));
  EXPECT_GT(sim(e, "Knife", "Fork"), sim(e, "Knife", "Pillow"));
  EXPECT_GT(sim(e, "TVStand", "television"), sim(e, "TVStand", "bathtub"));
  EXPECT_GT(sim(e, "A handled cup for drinking hot coffee or tea.", "Mug"),
      sim(e, "A handled cup for drinking hot coffee or tea.", "Sofa"));
  EXPECT_GT(sim(e, "Kitchens on countertops near the sink.", "kitchen"),
      sim(e, "Kitchens on countertops near the sink.", "bedroom"));
}

// Documented in docs/vectors-format.md: in these vectors (float32 straight from the package:
// cos(mug, cup) = 0.185, cos(mug, sofa) = 0.275, computed from the JSON with a separate script)
// "mug" is *not* nearer to "cup" than to "sofa" ("cup" is mostly the sports trophy in news text,
// "mug" also the mug shot). The knowledge texts, not the bare name, carry that similarity.
TEST_F(ShippedEncoder, MugCupIsNotCloserThanMugSofaAtWordLevel) {
  const SentenceEncoder e(*table_);
  EXPECT_LT(sim(e, "mug", "cup"), sim(e, "mug", "sofa"));
  const char* mug = "mug: a handled cup for drinking hot coffee or tea";
  const char* cup = "cup: a small open container for drinking coffee, tea or water";
  const char* sofa = "sofa: a long upholstered seat for several people in the living room";
  EXPECT_GT(sim(e, mug, cup), sim(e, mug, sofa));
}

TEST_F(ShippedEncoder, DeterministicAndCaseInsensitive) {
  const SentenceEncoder e(*table_);
  const auto a = e.encode("The mug sits under the coffee machine.");
  const auto b = e.encode("The mug sits under the coffee machine.");
  EXPECT_EQ(a, b);
  EXPECT_EQ(e.encode("PaperTowelRoll"), e.encode("paper towel roll"));
  EXPECT_EQ(e.encode("CounterTop"), e.encode("counter_top"));
  EXPECT_NEAR(a.norm(), 1.0f, 1e-5);
  EXPECT_EQ(a.size(), 100);
}

TEST_F(ShippedEncoder, FrequentWordsWeighLess) {
  const SentenceEncoder e(*table_);
  ASSERT_TRUE(table_->rank("the").has_value());
  ASSERT_TRUE(table_->rank("mug").has_value());
  EXPECT_LT(e.weight(*table_->rank("the")), 0.1);
  EXPECT_GT(e.weight(*table_->rank("mug")), 0.9);
  // So "the mug" is nearer to "mug" than to "the".
  EXPECT_GT(sim(e, "the mug", "mug"), sim(e, "the mug", "the"));
}
