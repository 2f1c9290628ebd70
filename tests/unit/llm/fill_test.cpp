// What `csg-knowledge fill` asks for: the categories the pair counts name and the knowledge base
// lacks, and the most frequent pairs without texts (keys through aliases), worked by hand.
#include <gtest/gtest.h>

#include "csg/llm/fill.hpp"

using namespace csg;

TEST(LlmFill, PlansTheMissingCategoriesAndTopPairs) {
  text::KnowledgeBase kb;
  kb.add_category({"mug", {"coffee mug"}, "on the counter", "drink"});
  kb.add_category({"counter top", {}, "kitchen", "put things"});
  kb.add_pair({"counter top", "mug", "mug on counter", "coffee"});
  std::vector<text::PairCount> counted(4);
  counted[0].a = "coffee mug", counted[0].b = "counter top";  // has texts (through the alias)
  counted[1].a = "chair", counted[1].b = "mug";
  counted[2].a = "chair", counted[2].b = "table";
  counted[3].a = "lamp", counted[3].b = "table";  // beyond --top 3: its pair is not asked
  const llm::FillPlan plan = llm::plan_fill(kb, counted, 3);
  // "coffee mug" resolves to an entry, so it is not a missing category.
  EXPECT_EQ(plan.categories, (std::vector<std::string>{"chair", "table", "lamp"}));
  ASSERT_EQ(plan.pairs.size(), 2u);
  EXPECT_EQ(plan.pairs[0], (std::pair<std::string, std::string>{"chair", "mug"}));
  EXPECT_EQ(plan.pairs[1], (std::pair<std::string, std::string>{"chair", "table"}));
  EXPECT_EQ(plan.to_text(),
      "category\tchair\ncategory\ttable\ncategory\tlamp\npair\tchair\tmug\npair\tchair\ttable\n"
      "# would ask 3 categories and 2 pairs\n");
  EXPECT_TRUE(llm::plan_fill(kb, counted, 0).pairs.empty());
}
