// csg-knowledge's reports as library functions: the pair table, a pair entry and its fallback,
// a category entry and a name that is none, worked out by hand on a two-entry knowledge base.
#include <gtest/gtest.h>

#include "common/knowledge_report.hpp"

using namespace csg;

namespace {

text::KnowledgeBase two_entries() {
  text::KnowledgeBase kb;
  kb.add_category({"mug", {"coffee mug"}, "on the counter", "drink"});
  kb.add_category({"counter top", {}, "kitchen", "put things"});
  kb.add_pair({"counter top", "mug", "mug on counter", "coffee"});
  return kb;
}

}  // namespace

TEST(KnowledgeReport, PairsTableMarksThePairsWithTexts) {
  const text::KnowledgeBase kb = two_entries();
  std::vector<text::PairCount> counted(2);
  counted[0].a = "counter top", counted[0].b = "mug", counted[0].count = 5, counted[0].stationary = 1,
  counted[0].target = 4;
  counted[1].a = "chair", counted[1].b = "table", counted[1].count = 2, counted[1].stationary = 2,
  counted[1].target = 0;
  EXPECT_EQ(text::pairs_report(counted, 3, 0, &kb, false),
      "# rank\tcount\tstationary\ttarget\tin_kb\ta\tb\n"
      "1\t5\t1\t4\tyes\tcounter top\tmug\n"
      "2\t2\t2\t0\tno\tchair\ttable\n"
      "# scenes 3, distinct pairs 2, top 2 with pair texts: 1 / 2\n");
  EXPECT_EQ(text::pairs_report(counted, 3, 1, nullptr, false),
      "# rank\tcount\tstationary\ttarget\ta\tb\n1\t5\t1\t4\tcounter top\tmug\n# scenes 3, distinct pairs 2\n");
  const auto j = io::json::parse(text::pairs_report(counted, 3, 1, &kb, true));
  EXPECT_EQ(j["top"], 1);
  EXPECT_EQ(j["covered"], 1);
  EXPECT_EQ(j["pairs"][0]["in_kb"], true);
}

TEST(KnowledgeReport, PairEntryAndItsFallback) {
  const text::KnowledgeBase kb = two_entries();
  const auto [j, out] = text::describe_pair("coffee mug", "counter top", kb);  // an alias reaches the entry
  EXPECT_EQ(j["fallback"], false);
  EXPECT_EQ(out, "pair: counter top | mug\ngeometric: mug on counter\nfunctional: coffee\n");
  const auto [fj, fout] = text::describe_pair("mug", "sofa", kb);
  EXPECT_EQ(fj["fallback"], true);
  EXPECT_EQ(fout,
      "pair: mug | sofa (fallback: no pair texts)\ngeometric: mean of the x_loc encodings of 'mug' and 'sofa'\n"
      "functional: mean of the x_usage encodings of 'mug' and 'sofa'\n"
      "note: 'sofa' is not in the knowledge base either (its texts are its name)\n");
}

TEST(KnowledgeReport, CategoryEntryAndANameThatIsNone) {
  const text::KnowledgeBase kb = two_entries();
  const text::Resolver resolver(kb);
  const auto [j, out] = text::describe_category("Coffee Mug", resolver, text::ResolveRole::any, false);
  EXPECT_EQ(j["category"], "mug");
  EXPECT_EQ(j["fallback"], false);
  EXPECT_EQ(out.rfind("category: mug\naliases: coffee mug\nrole: ", 0), 0u) << out;
  EXPECT_NE(out.find("location: on the counter\nusage: drink\n"), std::string::npos) << out;
  const auto [nj, nout] = text::describe_category("zzyzx", resolver, text::ResolveRole::any, false);
  EXPECT_EQ(nj["fallback"], true);
  EXPECT_EQ(nj["resolves_to"]["matched_by"], "unknown");
  EXPECT_EQ(nout.rfind("category: zzyzx (not in the knowledge base)\nresolves to: (none) (unknown)\n", 0), 0u) << nout;
  EXPECT_NE(nout.find("note: no WordNet database"), std::string::npos);
}

TEST(KnowledgeReport, SceneNamesKeepTheRolesTheyOccurIn) {
  Scene a, b;
  Object m;
  m.category = "Mug", m.role = Role::movable;
  Object t;
  t.category = "Table", t.role = Role::stationary;
  Object book_s, book_m;
  book_s.category = "Book", book_s.role = Role::stationary;
  book_m.category = "Book", book_m.role = Role::movable;
  a.objects = {m, t, book_s};
  b.objects = {book_m};
  text::SceneNames x, y;
  x.add(a);
  y.add(b);
  x.merge(y);
  const auto names = x.names();  // sorted by raw name
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(names[0].raw, "Book");
  EXPECT_EQ(names[0].role, text::ResolveRole::any);
  EXPECT_EQ(names[1].raw, "Mug");
  EXPECT_EQ(names[1].role, text::ResolveRole::movable);
  EXPECT_EQ(names[2].role, text::ResolveRole::stationary);
}
